"""Candidate integrators for the engine, measured on one problem (the record in docs/decisions.md).

Problem: the Stribeck-polynomial belt oscillator on its limit cycle, 2000 s at 1 kHz output,
rtol = 1e-8, atol = 1e-10. Candidates: SciPy RK45 with a plain-Python right-hand side (the
baseline), SciPy RK45 and DOP853 with the numba-compiled right-hand side, CyRK's numba
``nbsolve_ivp`` (RK45) when CyRK is installed (it is not a tractionosc dependency), and the
tractionosc DP5 loop compiled with the model. Medians of 5.
"""

from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

sys.path.insert(0, str(Path(__file__).resolve().parent))
from engine import belt_case  # noqa: E402

from tractionosc.simulate import RunSettings, run  # noqa: E402

T_END, RTOL, ATOL = 2000.0, 1e-8, 1e-10


def med(fn, n=5):
    times = []
    out = None
    for _ in range(n):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), out


def main() -> None:
    _, model, y0, p = belt_case()
    t_eval = np.arange(0, int(T_END * 1000) + 1) / 1000.0
    comp = model.compile("smooth")
    f_py = model.numpy_rhs()
    dy = np.empty(2)

    def f_nb(t, y):
        comp.rhs(t, y, p, dy)
        return dy.copy()

    rows = []
    rows.append(("SciPy RK45, plain-Python RHS", *med(lambda: solve_ivp(lambda t, y: f_py(t, y, p), (0, T_END), y0,
                                                                         rtol=RTOL, atol=ATOL, t_eval=t_eval), 3)))
    rows.append(("SciPy RK45, numba RHS", *med(lambda: solve_ivp(f_nb, (0, T_END), y0, rtol=RTOL, atol=ATOL,
                                                                  t_eval=t_eval), 3)))
    rows.append(("SciPy DOP853, numba RHS", *med(lambda: solve_ivp(f_nb, (0, T_END), y0, method="DOP853", rtol=RTOL,
                                                                    atol=ATOL, t_eval=t_eval), 3)))
    try:
        import numba
        from CyRK import nbsolve_ivp

        rhs = comp.rhs

        @numba.njit
        def diffeq(t, y):
            out = np.empty(2)
            rhs(t, y, p, out)
            return out

        nbsolve_ivp(diffeq, (0.0, 1.0), y0, rtol=RTOL, atol=ATOL, t_eval=t_eval[:1001])
        rows.append(("CyRK nbsolve_ivp RK45 (numba)", *med(lambda: nbsolve_ivp(diffeq, (0.0, T_END), y0, rtol=RTOL,
                                                                                atol=ATOL, t_eval=t_eval))))
    except ImportError:
        print("CyRK not installed: skipped")
    settings = RunSettings(t_end=T_END, sample_rate=1000.0, rtol=RTOL, atol=ATOL, solver="dopri5")
    run(model, y0, p, settings)
    rows.append(("tractionosc dopri5 (numba loop, events, dense output)", *med(lambda: run(model, y0, p, settings))))
    base = rows[0][1]
    for name, seconds, _ in rows:
        print(f"{name:<56} {seconds * 1e3:9.1f} ms   {base / seconds:7.1f}x")


if __name__ == "__main__":
    main()
