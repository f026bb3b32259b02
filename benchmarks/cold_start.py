"""Cold start (issue 29, item 7): the first run on a fresh machine, every compile cache empty.

* **first bus simulate**: ``tractionosc simulate straight-accel-dry`` (20 s simulated, written to netCDF) in a
  fresh interpreter with empty tractionosc and numba caches: the command's wall time, imports, build,
  compilation and writing included; then the same command again (the caches warm) for the ratio.
* **main job**: ``tractionosc reproduce`` the same way, cold then warm; ``--processes 1`` runs it without the
  second process (the sections of ``reproduce.SECOND_PROCESS`` here too) for the comparison.

Targets (issue 29): ``reproduce`` cold ≤ 150 s, a first bus ``simulate`` ≤ 15 s.

Run: ``python benchmarks/cold_start.py [--skip-reproduce] [--processes 1|2]``. Every run is a subprocess with
``TRACTIONOSC_CACHE`` and ``NUMBA_CACHE_DIR`` in a new temporary folder; nothing of the user's caches is read
or touched.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def timed(args: list[str], env: dict, cwd: Path) -> float:
    """Wall time of ``python -m tractionosc ARGS`` (checked)."""
    start = time.perf_counter()
    subprocess.run([sys.executable, "-m", "tractionosc", *args], env=env, cwd=cwd, check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    return time.perf_counter() - start


def cold_and_warm(args: list[str], label: str, target: float) -> None:
    with tempfile.TemporaryDirectory(prefix="tractionosc-cold-") as tmp:
        env = {**os.environ, "TRACTIONOSC_CACHE": str(Path(tmp) / "cache"),
               "NUMBA_CACHE_DIR": str(Path(tmp) / "numba")}
        cold = timed(args, env, Path(tmp))
        warm = timed(args, env, Path(tmp))
    print(f"  {label}: cold {cold:.1f} s (target <= {target:g} s), warm {warm:.1f} s, cold/warm {cold / warm:.2f}",
          flush=True)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--skip-reproduce", action="store_true", help="only the first bus simulate")
    ap.add_argument("--processes", type=int, default=None, choices=(1, 2),
                    help="reproduce's processes (default: its own choice, 2 on two cores or more)")
    a = ap.parse_args()
    print(f"cold start, empty caches ({os.cpu_count()} cores)", flush=True)
    cold_and_warm(["simulate", "straight-accel-dry", "--no-progress", "--out", "run.nc"], "first bus simulate", 15)
    if not a.skip_reproduce:
        extra = ["--processes", str(a.processes)] if a.processes else []
        cold_and_warm(["reproduce", "--no-progress", "--out", "report", *extra], "reproduce", 150)


if __name__ == "__main__":
    main()
