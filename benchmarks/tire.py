"""Tyre benchmark: every steady-state output of a .tir file at 10⁶ operating points.

The grid is 10 loads × 100 slips × 100 slip angles × 10 cambers (0.14–1.7 F_z0, κ ±0.5, α ±0.2 rad,
γ 0–0.05 rad) at the file's speed and pressure, as ``tire_table`` evaluates it: the conditioning, the
compiled forces and moments (:mod:`tractionosc.laws.pacejka.kernel6`, numba threads on every core), the
radii (the MF 6.2 loaded radius a root per point), contact patch and relaxation lengths. Printed per file,
medians of 5 after one warm-up: the compiled path, the NumPy form of the same equations (the baseline,
measured in the same run) and their ratio; then the whole command ``tractionosc tire eval … --out t.npz``
(median of 3, warm numba cache), against the 2 s target for 10⁶ points.

Run: ``python benchmarks/tire.py``.
"""

from __future__ import annotations

import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from tractionosc.laws import MagicFormulaTire
from tractionosc.laws.pacejka.api import tire_table

FILES = ["bus_mf62.tir", "bus_mf61.tir", "CityBus_Pac02Tire.tir"]
TARGET_S = 2.0


def grid(tire: MagicFormulaTire) -> dict[str, np.ndarray]:
    f = tire.nominal_load
    return {"fz": np.linspace(0.14 * f, 1.7 * f, 10), "kappa": np.linspace(-0.5, 0.5, 100),
            "alpha": np.linspace(-0.2, 0.2, 100), "gamma": np.linspace(0.0, 0.05, 10)}


def median_time(fn, repeat: int) -> float:
    fn()
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main() -> None:
    rows = []
    for path in FILES:
        tire = MagicFormulaTire(path)
        g = grid(tire)
        fast = median_time(lambda: tire_table(tire, **g, turn_slip=False), 5)
        slow = median_time(lambda: tire.evaluate(**{k: v for k, v in zip(
            ("fz", "kappa", "alpha", "gamma"), np.meshgrid(*g.values(), indexing="ij"))}, compiled=False), 3)
        rows.append((Path(str(path)).name, tire.tir.version_label, fast, slow))
        print(f"{Path(str(path)).name:32s} {tire.tir.version_label:8s} compiled {fast:6.2f} s   NumPy {slow:6.2f} s   "
              f"ratio {slow / fast:4.1f}x   (10^6 points)")
    with tempfile.TemporaryDirectory() as tmp:
        cmd = [sys.executable, "-m", "tractionosc", "tire", "eval", FILES[0], "--fz", "5000:60000:10",
               "--kappa=-0.5:0.5:100", "--alpha=-0.2:0.2:100", "--gamma", "0:0.05:10", "--no-turn-slip",
               "--out", str(Path(tmp) / "t.npz")]
        whole = median_time(lambda: subprocess.run(cmd, check=True, capture_output=True), 3)
    print(f"tractionosc tire eval (MF 6.2, 10^6 points, --out .npz): {whole:.2f} s")
    best = rows[0][2]
    print(f"MF 6.2 at 10^6 points: {best:.2f} s in the API, {whole:.2f} s as a command; target {TARGET_S:.0f} s: "
          f"{'met' if best < TARGET_S else 'NOT met'} (API), {'met' if whole < TARGET_S else 'NOT met'} (command)")


if __name__ == "__main__":
    main()
