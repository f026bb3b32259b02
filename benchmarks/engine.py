"""Engine benchmark: compiled engine vs SciPy solve_ivp with a plain-Python right-hand side.

Cases (each sampled at 1 kHz over a long simulated time, rtol = 1e-8, atol = 1e-10 for both):

* the Stribeck-polynomial belt oscillator on its limit cycle (v_b = 1.5 m/s, V21 = 1, V22 = 2);
* the paper's 8-state traction model, eq. (11) corrected, in full sliding.

The baseline is ``scipy.integrate.solve_ivp(method="RK45")`` (the same Dormand–Prince pair) on the
plain-Python right-hand side generated from the same SymPy definition (``lambdify``, ``math``
module), with ``t_eval`` at the sample times. Both are compared with a reference from SciPy's
DOP853 at rtol = 1e-13 on the compiled right-hand side. Then a 16-case sweep is timed with 1 and 2
worker processes. Times are medians of ``--repeat`` runs measured in this process; the last line
prints the ratios.

Run: ``python benchmarks/engine.py [--quick]``
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from tractionosc.laws import make_law  # noqa: E402
from tractionosc.models import belt_oscillator, drive_model  # noqa: E402
from tractionosc.simulate import RunSettings, run  # noqa: E402
from tractionosc.sweeps import run_sweep  # noqa: E402
from tractionosc.sweeps.sweep_file import SweepPlan  # noqa: E402

RTOL, ATOL = 1e-8, 1e-10


def median_time(fn, repeat):
    times, result = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), result


def belt_case():
    law = make_law("stribeck-poly", {"k": 3.0, "V21": 1.0, "V22": 2.0})
    model = belt_oscillator(law, mass=1.0, stiffness=1.0, damping=0.0, belt_speed=1.5)
    p = model.parameter_vector()
    # settle onto the limit cycle first (not timed)
    n, t, y, _, _ = run(model, np.array([1.6, 0.0]), p, RunSettings(t_end=300.0, sample_rate=10, rtol=1e-12, atol=1e-14))
    return "belt oscillator (Stribeck, limit cycle)", model, y[n - 1].copy(), p


def traction_case():
    law = make_law("stribeck-poly", {"k": 40000.0, "V21": 0.5, "V22": 0.9})
    model = drive_model(law, mode="traction", sprung_mass=4000.0, wheel_mass=400.0, stiffness=1.0e6, damping=2000.0,
                        wheel_inertia=30.0, rotor_inertia=70.0, shaft_stiffness=1.2e5, shaft_damping=50.0,
                        radius=0.47, motor_torque=3000.0)
    y0 = model.initial_vector({"V1": 5.0, "V2": 5.0, "omega_k": 5.6 / 0.47, "omega_m": 5.6 / 0.47})
    return "traction model, eq. (11), 8 states", model, y0, model.parameter_vector()


def compare(name, model, y0, p, t_end, repeat):
    settings = RunSettings(t_end=t_end, sample_rate=1000.0, rtol=RTOL, atol=ATOL, solver="dopri5")
    run(model, y0, p, RunSettings(t_end=0.01, sample_rate=1000.0, solver="dopri5"))  # compile (not timed)
    t_ours, (n, t_s, y_s, record, _) = median_time(lambda: run(model, y0, p, settings), repeat)
    y_ours = y_s[:n]
    t_eval = t_s[:n]
    f = model.numpy_rhs()
    t_sp, sol = median_time(lambda: solve_ivp(lambda t, y: f(t, y, p), (0.0, t_end), y0, method="RK45", rtol=RTOL,
                                              atol=ATOL, t_eval=t_eval), max(1, repeat // 2))
    comp = model.compile("smooth")
    dy = np.empty(len(y0))

    def fc(t, y):
        comp.rhs(t, y, p, dy)
        return dy.copy()

    ref = solve_ivp(fc, (0.0, t_end), y0, method="DOP853", rtol=1e-13, atol=1e-15, t_eval=t_eval)
    scale = np.maximum(np.max(np.abs(ref.y), axis=1), 1e-12)
    err_ours = float(np.max(np.abs(y_ours.T - ref.y) / scale[:, None]))
    err_sp = float(np.max(np.abs(sol.y - ref.y) / scale[:, None]))
    ratio = t_sp / t_ours
    print(f"{name}: {t_end:g} s simulated, {n} samples")
    print(f"  tractionosc dopri5 : {t_ours * 1e3:9.1f} ms  ({record.stats[1]} steps)  max rel. error {err_ours:.2e}")
    print(f"  SciPy RK45, Python : {t_sp * 1e3:9.1f} ms  ({sol.t.size and len(sol.t)} samples) max rel. error {err_sp:.2e}")
    print(f"  speed ratio {ratio:.0f}x, error ratio ours/SciPy {err_ours / err_sp:.2f}")
    return ratio, err_ours, err_sp


def sweep_scaling(repeat, cases=16, t_end=30000.0):
    base = {"model": {"type": "belt-oscillator", "mass": 1.0, "stiffness": 1.0, "damping": 0.0, "belt_speed": 1.5},
            "friction": {"law": "stribeck-poly", "k": 3.0, "V21": 1.0, "V22": 2.0},
            "initial": {"x": 1.6}, "run": {"t_end": t_end, "sample_rate": 10.0}}
    speeds = np.linspace(1.05, 1.95, cases)
    plan = SweepPlan(source="benchmark", base=base, base_path="benchmark", cases=[{"model.belt_speed": float(v)}
                                                                                  for v in speeds],
                     workers=2, save_runs=False, settle=0.5)
    out = Path(tempfile.mkdtemp()) / "sweep.nc"
    run_sweep(plan, out, workers=1)  # warm-up
    t1, _ = median_time(lambda: run_sweep(plan, out, workers=1), repeat)
    t2, _ = median_time(lambda: run_sweep(plan, out, workers=2), repeat)
    import xarray as xr

    with xr.open_dataset(out) as ds:
        amplitude = ds["v_ptp"].values
    print(f"sweep: {cases} cases x {t_end:g} s: 1 worker {t1:.2f} s, 2 workers {t2:.2f} s, speed-up {t1 / t2:.2f}x "
          f"(v peak-to-peak from {amplitude.min():.3f} to {amplitude.max():.3f} m/s)")
    return t1 / t2


def outputs_case(repeat, samples=1_000_000):
    """Model outputs over ``samples`` samples of the traction model: the compiled loop of the generated module
    (``outputs_range``, what the results writer calls) against the former Python loop calling the compiled
    per-sample function; seconds per million samples."""
    name, model, y0, p = traction_case()
    compiled = model.compile("smooth")
    n_out = len(model.outputs)
    t = np.linspace(0.0, 1.0, samples)
    y = np.tile(y0, (samples, 1))
    out = np.empty((samples, n_out))
    compiled.outputs_range(t[:2], y[:2], p, out, 0, 2)  # compile before timing

    def python_loop():
        buf = np.empty(n_out)
        for k in range(samples):
            compiled.outputs(t[k], y[k], p, buf)
            out[k] = buf

    loop_t, _ = median_time(lambda: compiled.outputs_range(t, y, p, out, 0, samples), repeat)
    py_t, _ = median_time(python_loop, max(1, repeat // 2))
    scale = 1e6 / samples
    print(f"outputs of the {name}: compiled loop {loop_t * scale:.3f} s per million samples, per-sample Python "
          f"loop {py_t * scale:.2f} s ({n_out} outputs)")
    return py_t / loop_t


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="shorter runs (a smoke test, not the figures)")
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    belt_t, trac_t, sweep_t = (200.0, 5.0, 3000.0) if args.quick else (2000.0, 20.0, 30000.0)
    r_belt, *_ = compare(*belt_case(), belt_t, args.repeat)
    r_trac, *_ = compare(*traction_case(), trac_t, args.repeat)
    r_sweep = sweep_scaling(args.repeat, t_end=sweep_t)
    r_out = outputs_case(args.repeat, samples=200_000 if args.quick else 1_000_000)
    print(f"RATIOS belt {r_belt:.0f}x, traction {r_trac:.0f}x faster than SciPy (target >= 50x); "
          f"sweep 2 workers {r_sweep:.2f}x faster than 1 (target >= 1.8x); outputs compiled loop {r_out:.0f}x "
          f"faster than the per-sample Python loop")


if __name__ == "__main__":
    main()
