"""FMU export: agreement with ``tractionosc simulate`` and cost, per model, and what the exact switch costs.

For each example run file: export (seconds: SymPy → C → gcc), then FMPy in Model Exchange (its CVode,
relative tolerance 1e-11) and Co-Simulation (the FMU's own Dormand–Prince, 1e-11), each against the engine
run of the same file: the largest |FMU − engine| over the run relative to the state's largest magnitude,
and the wall time (medians of ``--repeat``) beside the engine's in the same process.

Then the stick-slip switch: the Coulomb belt oscillator exported with ``stick_slip = "exact"`` (state events)
and ``"regularised"`` (tanh law, ε = 1e-4 m/s, no events): FMPy's time for each interface, the number of
events, and the regularised run's distance from the exact one.

Run: ``python benchmarks/fmu.py [--repeat 3]`` (needs ``pip install -e '.[test]'`` and a C compiler).
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np
from fmpy import simulate_fmu

from tractionosc.fmu import export_fmu
from tractionosc.simulate.config import load_simulation
from tractionosc.simulate.engine import simulate

EX = Path(__file__).resolve().parents[1] / "examples"
FILES = ("belt-coulomb.toml", "belt-stribeck.toml", "brusselator.toml", "traction-stribeck.toml",
         "braking-complex.toml")
RTOL = 1e-11


def median_time(fn, repeat: int):
    times, out = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), out


def relative_error(res, ds, names) -> float:
    t = ds["time"].values
    keep = t <= float(res["time"][-1]) + 1e-12
    return max(float(np.max(np.abs(np.interp(t[keep], res["time"], res[n]) - ds[n].values[keep]))
                     / max(np.max(np.abs(ds[n].values[keep])), 1e-300)) for n in names)


def fmpy_run(fmu: Path, kind: str, cfg, names):
    return simulate_fmu(str(fmu), fmi_type=kind, stop_time=cfg.settings.t_end,
                        output_interval=1.0 / cfg.settings.sample_rate, relative_tolerance=RTOL, output=list(names))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        print("| run file | export [s] | ME error | CS error | engine [s] | FMPy ME [s] | FMPy CS [s] |")
        print("|---|---|---|---|---|---|---|")
        for name in FILES:
            fmu = Path(tmp) / f"{Path(name).stem}.fmu"
            t_export, _ = median_time(lambda: export_fmu(EX / name, fmu), 1)
            cfg = load_simulation(EX / name)
            states = cfg.model.state_names
            t_engine, ds = median_time(lambda: simulate(cfg.model, cfg.initial, cfg.settings), args.repeat)
            t_me, me = median_time(lambda: fmpy_run(fmu, "ModelExchange", cfg, states), args.repeat)
            t_cs, cs = median_time(lambda: fmpy_run(fmu, "CoSimulation", cfg, states), args.repeat)
            print(f"| `{name}` | {t_export:.2f} | {relative_error(me, ds, states):.1e} | "
                  f"{relative_error(cs, ds, states):.1e} | {t_engine:.3f} | {t_me:.3f} | {t_cs:.3f} |")
        base = (EX / "belt-coulomb.toml").read_text()
        regular = Path(tmp) / "belt-regularised.toml"
        regular.write_text(base.replace('solver = "auto"', 'solver = "auto"\nstick_slip = "regularised"'))
        exact_fmu, reg_fmu = Path(tmp) / "exact.fmu", Path(tmp) / "reg.fmu"
        export_fmu(EX / "belt-coulomb.toml", exact_fmu)
        export_fmu(regular, reg_fmu)
        cfg = load_simulation(EX / "belt-coulomb.toml")
        print("\n| Coulomb belt, 100 s | FMPy ME [s] | ME rows (events) | FMPy CS [s] | distance from exact, first 10 s |"
              " | over 100 s |")
        print("|---|---|---|---|---|---|")
        cs_exact = None
        for label, fmu in (("exact switch (state events)", exact_fmu), ("regularised tanh law, ε = 1e-4 m/s", reg_fmu)):
            t_me, me = median_time(lambda: fmpy_run(fmu, "ModelExchange", cfg, ("x", "v")), args.repeat)
            t_cs, cs = median_time(lambda: fmpy_run(fmu, "CoSimulation", cfg, ("x", "v")), args.repeat)
            cs_exact = cs if cs_exact is None else cs_exact
            first = cs["time"] <= 10.0
            dist = [max(float(np.max(np.abs(cs[n][w] - cs_exact[n][w])) / np.max(np.abs(cs_exact[n]))) for n in ("x", "v"))
                    for w in (first, slice(None))]
            print(f"| {label} | {t_me:.2f} | {len(me)} ({len(me) - len(cs)}) | {t_cs:.2f} | {dist[0]:.1e} | {dist[1]:.1e} |")


if __name__ == "__main__":
    main()
