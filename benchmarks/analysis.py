"""Analysis benchmark: time of the whole conclusions table (target: at most 30 s on this machine).

Runs ``conclusions_table()`` (the ten rows of SPEC §4.6: Bendixson slices, equilibrium branches,
Hopf points with l1, and a simulation per row) ``--repeat`` times in fresh subprocesses — the first
with an empty code cache (cold: SymPy work plus numba compilation of every reduced model), the
others warm — and prints the median warm time and the cold time, last line the ratio to the target.

Run: ``python benchmarks/analysis.py [--repeat 3]``
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time

CODE = "from tractionosc.analysis.conclusions import conclusions_table; conclusions_table()"
TARGET = 30.0


def timed(env) -> float:
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-c", CODE], check=True, env=env)
    return time.perf_counter() - t0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    env = dict(os.environ, TRACTIONOSC_CACHE=tempfile.mkdtemp(prefix="tractionosc-bench-"))
    cold = timed(env)
    warm = [timed(env) for _ in range(args.repeat)]
    median = statistics.median(warm)
    print(f"conclusions table: cold (empty code cache) {cold:.1f} s; warm median of {args.repeat} {median:.1f} s "
          f"(runs: {', '.join(f'{w:.1f}' for w in warm)}), process start included")
    print(f"RATIO warm {median:.1f} s / target {TARGET:.0f} s = {median / TARGET:.2f} (<= 1 meets the target); "
          f"cold {cold / TARGET:.2f}")


if __name__ == "__main__":
    main()
