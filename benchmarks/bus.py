"""Bus twin benchmark (issues 5 and 10): compiled twin vs real time, cold start, and the uncompiled RHS.

* **warm**: ``straight-accel-dry`` and ``turn-accel-ice`` run in this process after a warm-up run;
  wall time per simulated second (median of ``--repeat`` runs; the run includes sampling at 200 Hz
  and the computation of the §9.1 outputs is *not* included: it is timed separately).
* **cold start**: a fresh interpreter with empty tractionosc and numba caches (the first run after an
  install) builds the twin, compiles it and simulates ``straight-accel-dry``; its wall time.
* **uncompiled baseline**: the same right-hand side (plant and controllers as :mod:`tractionosc.bus.compiled`
  composes them) as plain Python
  (``NUMBA_DISABLE_JIT=1``) under ``scipy.integrate.solve_ivp(method="RK45")`` — the same
  Dormand–Prince pair, same rtol/atol and max step — over the first ``--baseline-seconds`` of each
  scenario, in a subprocess; its wall time per simulated second.

* **floors**: what the target would cost, measured in this run — the four tyres' Magic Formula kernels alone
  (relaxation lengths, slip stiffness, combined forces at the loads and slips of the run 5 s in; the forces of
  the four wheels in one call as the plant makes it, and wheel by wheel for the ratio) times the
  run's right-hand-side evaluations; and the evaluations the same run takes on a flat road (the ISO 8608
  profile's slope, white up to 5 cycle/m, is what the error control resolves on the wheels' vertical and
  longitudinal compliances).

* **tyre files** (issue 26): ``straight-accel-dry`` with the preset's PAC2002 file and with the shipped MF 6.2
  example (``bus_mf62.tir``), each with the tyre's moments off and on (``mechanisms.tyre_moments``), in
  interleaved rounds; each case's speed and its time relative to the PAC2002 run's.

* **every strategy on** (issue 25): each scenario again with every suppression strategy on (:data:`EVERY_STRATEGY`:
  the control unit ticking at 1 kHz, the drivability filter's states); its speed and its time against the run
  without them.

Targets (issue 10, item 7): ≥ 500× faster than real time after warm-up on one core for
``straight-accel-dry``, cold start < 30 s; (issue 5) ≥ 50× faster than the uncompiled baseline; (issue 26) the
same ≥ 500× with an MF 6.2 file; (issue 25) ≥ 100× with every strategy on. The last lines print the ratios.

Run: ``python benchmarks/bus.py [--repeat N] [--baseline-seconds S] [--quick]``; ``--quick`` (the README's tour):
one timed run per scenario, the cold start, the baseline and the ratios, without the mechanisms-off line and the
tyre-file table (each compiles another twin: about two minutes more on an empty cache).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import textwrap
import time

import numpy as np

SCENARIOS = ("straight-accel-dry", "turn-accel-ice")
#: Every suppression strategy on at once (issue 25's cost target: the control unit keeps the twin >= 100x real time):
#: active damping with the inertia decoupling, the drivability filter, the PI slip controller, the regeneration limiter.
EVERY_STRATEGY = {"active_damping.enabled": True, "active_damping.inertia_compensation": True,
                  "drivability_filter.enabled": True, "traction_control.enabled": True,
                  "regen_limiter.enabled": True}
#: The twin before issue 24's mechanisms (the preset has them all on; its target, >= 500x real time on one core for
#: straight-accel-dry, is the default's line): how much they cost.
from tractionosc.params.schema import MECHANISMS_OFF

_COLD = """
import time, json
t0 = time.perf_counter()
from tractionosc.bus.twin import BusTwin
twin = BusTwin.from_scenario("straight-accel-dry")
ds = twin.run()
print(json.dumps({"wall": time.perf_counter() - t0, "t_final": ds.attrs["t_final"]}))
"""

_BASELINE = """
import json, sys, time
import numpy as np
from scipy.integrate import solve_ivp
from tractionosc.bus.twin import BusTwin
sid, span = sys.argv[1], float(sys.argv[2])
twin = BusTwin.from_scenario(sid)
rhs = twin.compiled().rhs
p = twin.p
n = twin.y0.size
def f(t, y):
    dy = np.empty(n)
    rhs(t, y, p, dy)
    return dy
rtol = twin.scenario.rtol
t0 = time.perf_counter()
sol = solve_ivp(f, (0.0, span), twin.y0, method="RK45", rtol=rtol, atol=rtol * 1e-2, max_step=twin.scenario.max_step,
                t_eval=np.arange(0.0, span + 1e-9, 1.0 / twin.scenario.sample_rate))
wall = time.perf_counter() - t0
print(json.dumps({"wall": wall, "span": span, "nfev": int(sol.nfev), "status": int(sol.status),
                  "y_end": sol.y[:, -1].tolist()}))
"""


def _python(code: str, *args: str, env: dict | None = None) -> dict:
    out = subprocess.run([sys.executable, "-c", textwrap.dedent(code), *args], capture_output=True, text=True,
                         env={**os.environ, **(env or {})}, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def warm(sid: str, repeat: int, overrides: dict | None = None):
    from tractionosc.bus.twin import BusTwin

    twin = BusTwin.from_scenario(sid, overrides=overrides)
    twin.integrate()  # warm-up: compilation or cache load
    times = []
    for _ in range(repeat):
        t, y, stats, status, wall = twin.integrate()
        times.append(wall)
    twin.outputs(t[:2], y[:2])  # compile the output function before timing it
    t0 = time.perf_counter()
    twin.outputs(t, y)
    outputs_wall = time.perf_counter() - t0
    return statistics.median(times) / twin.scenario.t_end, twin, y, stats, outputs_wall / twin.scenario.t_end


def floors(sid: str) -> dict:
    """The tyre kernels' share of an evaluation, and the run's evaluations without the road (see module docstring)."""
    import numba

    from tractionosc.bus.layout import P
    from tractionosc.bus.twin import BusTwin
    from tractionosc.laws.pacejka.mf_kernel import LANE_WORK, mf_combined, mf_combined4, mf_relax, mf_stiffness

    twin = BusTwin.from_scenario(sid)
    t, y, stats, *_ = twin.integrate()
    k = int(np.searchsorted(t, 5.0))
    at = twin.dataset(t[k:k + 1], y[k:k + 1], stats, 0, 0.0).isel(time=0)  # the outputs of that one sample
    loads = at["fz"].values / twin.p[P.N_TIRES:P.N_TIRES + 4]
    kappa, alpha = at["slip"].values, at["slip_angle"].values
    coeffs = twin.p[int(twin.p[P.MF_OFF]):].copy()

    @numba.njit
    def tyres(c, fz, kappa, alpha, n, four):  # four: the forces of the four wheels in one call, as the plant does
        inp = np.zeros(4)
        res = np.empty(2)
        lanes = np.zeros(16)
        out = np.empty(8)
        work = np.zeros(LANE_WORK)
        acc = 0.0
        for _ in range(n):
            for w in range(4):
                inp[0], inp[1], inp[3] = 0.0, 0.0, fz[w]
                mf_relax(inp, c, res)
                acc += res[0]
                mf_stiffness(inp, c, res)
                acc += res[0]
                if four:
                    lanes[w], lanes[4 + w], lanes[12 + w] = kappa[w], alpha[w], fz[w]
                else:
                    inp[0], inp[1] = kappa[w], alpha[w]
                    mf_combined(inp, c, res)
                    acc += res[0] + res[1]
            if four:
                mf_combined4(lanes, c, out, work)
                acc += out[0] + out[4]
        return acc

    def per_evaluation(four: bool) -> float:
        tyres(coeffs, loads, kappa, alpha, 10, four)
        return min(_timed(lambda: tyres(coeffs, loads, kappa, alpha, 100_000, four)) for _ in range(5)) / 100_000

    per_eval, per_eval4 = per_evaluation(False), per_evaluation(True)
    road = twin.p.copy()
    off, n = int(road[P.ROAD_OFF]), int(road[P.ROAD_N])
    road[off:off + 4 * n] = 0.0
    twin.p = road
    _, _, flat, *_ = twin.integrate()
    return {"tyre_seconds": per_eval, "tyre4_seconds": per_eval4, "nfev": int(stats[0]), "flat_nfev": int(flat[0]), "t_end": twin.scenario.t_end}


#: issue 26: the preset with the shipped MF 6.2 example file, its moments off and on, beside its PAC2002 file
TYRE_CASES = {"PAC2002": {}, "PAC2002, moments on": {"mechanisms.tyre_moments": True},
              "MF 6.2": {"tire.tir_file": "bus_mf62.tir"},
              "MF 6.2, moments on": {"tire.tir_file": "bus_mf62.tir", "mechanisms.tyre_moments": True}}


def tyre_files(repeat: int) -> dict[str, tuple[float, int]]:
    """``straight-accel-dry`` with each tyre of :data:`TYRE_CASES`, run in interleaved rounds (so that the
    machine's drift falls on all alike): wall time per simulated second (median) and RHS evaluations."""
    from tractionosc.bus.twin import BusTwin

    twins = {label: BusTwin.from_scenario("straight-accel-dry", overrides=ov) for label, ov in TYRE_CASES.items()}
    nfev = {label: int(twin.integrate()[2][0]) for label, twin in twins.items()}  # warm-up: compile or load
    times: dict[str, list[float]] = {label: [] for label in twins}
    for _ in range(repeat):
        for label, twin in twins.items():
            times[label].append(twin.integrate()[4] / twin.scenario.t_end)
    return {label: (statistics.median(times[label]), nfev[label]) for label in twins}


def _timed(f) -> float:
    t0 = time.perf_counter()
    f()
    return time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--baseline-seconds", type=float, default=1.0)
    ap.add_argument("--quick", action="store_true",
                    help="one timed run each; no mechanisms-off line, no tyre-file table (they compile more twins)")
    args = ap.parse_args()
    if args.quick:
        args.repeat = 1

    print("cold start (fresh interpreter, empty caches) ...", flush=True)
    with tempfile.TemporaryDirectory() as cache, tempfile.TemporaryDirectory() as numba_cache:
        cold = _python(_COLD, env={"TRACTIONOSC_CACHE": cache, "NUMBA_CACHE_DIR": numba_cache})
    print(f"  straight-accel-dry: {cold['wall']:.1f} s for {cold['t_final']:.0f} s simulated, compilation included")

    rows = []
    for sid in SCENARIOS:
        per_s, twin, y, stats, out_per_s = warm(sid, args.repeat)
        base = _python(_BASELINE, sid, str(args.baseline_seconds), env={"NUMBA_DISABLE_JIT": "1"})
        base_per_s = base["wall"] / base["span"]
        # same trajectory? compare the compiled state at the baseline's end time
        t_c, y_c, *_ = twin.integrate(t_end=args.baseline_seconds)
        diff = np.abs(np.array(base["y_end"]) - y_c[-1])
        scale = np.maximum(np.abs(y_c[-1]), 1.0)
        rows.append((sid, per_s, out_per_s, base_per_s, stats, float((diff / scale).max())))
        print(f"  {sid}: compiled {per_s * 1e3:.2f} ms per simulated s ({stats[1]} steps, {stats[0]} RHS "
              f"evaluations per run of {twin.scenario.t_end:g} s), outputs {out_per_s * 1e3:.2f} ms/s; "
              f"uncompiled SciPy {base_per_s:.2f} s per simulated s ({base['nfev']} RHS evaluations over "
              f"{base['span']:g} s); max relative state difference at {base['span']:g} s: {rows[-1][5]:.1e}")

    print()
    print("ratios:")
    for sid, per_s, out_per_s, base_per_s, stats, _ in rows:
        target = 500 if sid == "straight-accel-dry" else 100
        print(f"  {sid}: {1.0 / per_s:.0f}x faster than real time (target >= {target}), "
              f"{base_per_s / per_s:.0f}x faster than the uncompiled baseline (target >= 50)")
    for sid, per_s, *_ in rows:
        on_per_s, _, _, on_stats, _ = warm(sid, args.repeat, EVERY_STRATEGY)
        print(f"  {sid} with every suppression strategy on: {1.0 / on_per_s:.0f}x faster than real time (target "
              f">= 100), {on_per_s / per_s:.2f}x the time without ({on_stats[1]} steps)")
    print(f"  cold start {cold['wall']:.1f} s (target < 30 s)")
    if not args.quick:
        mechanisms_and_tyres(args.repeat, rows[0][1])
    floors_line()


def mechanisms_and_tyres(repeat: int, default_per_s: float) -> None:
    """The preset without issue 24's mechanisms, and the tyre-file table (issue 26)."""
    off_per_s, _, _, off_stats, _ = warm("straight-accel-dry", repeat, MECHANISMS_OFF)
    print(f"  straight-accel-dry with issue 24's mechanisms off: {1.0 / off_per_s:.0f}x faster than real time "
          f"({off_stats[0]} RHS evaluations; the preset with them on runs at {off_per_s / default_per_s:.2f} of "
          f"that speed)")
    rounds = tyre_files(repeat)
    base = rounds["PAC2002"]
    print("  straight-accel-dry by tyre file (interleaved rounds, medians; issue 26's target: >= 500x with MF 6.2):")
    for label, (per_s, nfev) in rounds.items():
        print(f"    {label}: {1.0 / per_s:.0f}x faster than real time, {per_s / base[0]:.2f}x the PAC2002 run's time "
              f"({nfev} RHS evaluations)")


def floors_line() -> None:
    from tractionosc.vecmath import BACKEND

    f = floors("straight-accel-dry")
    tyre_run = f["tyre4_seconds"] * f["nfev"]
    print(f"floors (straight-accel-dry): the four tyres' Magic Formula alone {f['tyre4_seconds'] * 1e6:.2f} us per "
          f"evaluation as the twin calls it (four wheels at a time, vector math {BACKEND}; "
          f"{f['tyre_seconds'] * 1e6:.2f} us wheel by wheel, {f['tyre_seconds'] / f['tyre4_seconds']:.2f}x) "
          f"x {f['nfev']} evaluations = {tyre_run * 1e3:.1f} ms per run, at most {f['t_end'] / tyre_run:.0f}x real "
          f"time with nothing else computed; on a flat road the run takes {f['flat_nfev']} evaluations "
          f"({f['nfev'] / f['flat_nfev']:.2f}x fewer)")


if __name__ == "__main__":
    main()
