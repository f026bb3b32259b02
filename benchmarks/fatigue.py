"""Fatigue benchmark: rainflow counting of a 1 h, 1 kHz torque log in chunks, memory bounded.

The log is shaped like a real one (2 kN·m mean, a 6.5 Hz oscillation of 300 N·m from the first sample,
50 N·m noise: nearly every other sample a turning point) and made chunk by chunk (1 M samples), so that the
chunked count never holds the whole log. Printed: the counter alone and the full damage accumulator (rainflow
matrix, load duration distribution, Miner sums) in M samples/s on one core (medians of 3), the peak of Python's
allocations during the chunked count (tracemalloc, numpy's buffers included), whether the chunked count equals
the whole count cycle for cycle, and the two libraries on the same data (fatpack, rainflow: a 200,000-sample
slice; they count in interpreted Python) as the ratio's baseline. Last line: throughput against the 20 M
samples/s target.

Run: ``python benchmarks/fatigue.py`` (pinned to one core where ``os.sched_setaffinity`` exists).
"""

from __future__ import annotations

import os
import statistics
import time
import tracemalloc

import numpy as np

from tractionosc.fatigue.damage import DamageAccumulator, aligned_edges
from tractionosc.fatigue.rainflow import RainflowCounter, count_cycles
from tractionosc.params import load_parameters

FS = 1000.0
SECONDS = 3600
CHUNK = 1_000_000
TARGET = 20e6


def chunks(seed=0):
    rng = np.random.default_rng(seed)
    total = int(SECONDS * FS)
    for start in range(0, total, CHUNK):
        size = min(CHUNK, total - start)
        t = (start + np.arange(size)) / FS
        yield 2000 + 300 * np.sin(2 * np.pi * 6.5 * t) + 50 * rng.standard_normal(size)


def counter_only(parts):
    c = RainflowCounter()
    n = 0
    for x in parts:
        n += len(c.feed(x))
    return n + len(c.finish())


def accumulator(parts, component):
    acc = DamageAccumulator("shaft", component, np.linspace(0, 2000, 33), np.linspace(1000, 3000, 33),
                            aligned_edges(1000, 3000, 32))
    for x in parts:
        acc.feed(x, 1.0 / FS, np.full(x.size, 20.0))
    return acc.finish()


def timed(fn, repeat=3):
    out = []
    for _ in range(repeat):
        start = time.perf_counter()
        fn()
        out.append(time.perf_counter() - start)
    return statistics.median(out)


def main() -> None:
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})
    parts = list(chunks())
    n = sum(p.size for p in parts)
    shaft = load_parameters("ebus-18t").values.fatigue["shaft"]
    counter_only(parts[:1])  # compile
    t_count = timed(lambda: counter_only(parts))
    t_acc = timed(lambda: accumulator(parts, shaft))
    tracemalloc.start()
    res = accumulator(chunks(), shaft)  # made chunk by chunk: the whole log is never held
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    whole = count_cycles(np.concatenate(parts))
    chunked = count_cycles(np.concatenate(parts), chunk=CHUNK)
    same = all(np.array_equal(getattr(whole, f), getattr(chunked, f)) for f in ("start", "end", "count"))
    print(f"log: {SECONDS} s at {FS:g} Hz = {n:,} samples, {res.cycles_counted:,.1f} cycles "
          f"({res.half_cycles} half), damage {res.damage:.4g}")
    print(f"counter alone: {n / t_count / 1e6:.1f} M samples/s; with matrix, LDD and Miner sums: "
          f"{n / t_acc / 1e6:.1f} M samples/s")
    print(f"chunked count ({CHUNK:,} samples a chunk) equals the whole count: {same}; peak allocations while "
          f"counting chunk by chunk: {peak / 2**20:.0f} MiB (a chunk is {CHUNK * 8 / 2**20:.0f} MiB)")
    sl = parts[0][:200_000]
    try:
        import fatpack

        def fp():
            rev = sl[np.r_[0, np.flatnonzero(np.diff(np.sign(np.diff(sl))) != 0) + 1, sl.size - 1]]
            fatpack.find_rainflow_cycles(rev)
        t_fp = timed(fp)
        print(f"fatpack (turning points by numpy, four-point loop in Python): {sl.size / t_fp / 1e6:.2f} M samples/s "
              f"-> tractionosc {t_fp / sl.size * n / t_count:.0f}x")
    except ImportError:
        print("fatpack not installed (pip install -e '.[test]')")
    try:
        import rainflow

        t_rf = timed(lambda: list(rainflow.extract_cycles(sl)), repeat=1)
        print(f"rainflow (ASTM E1049 in Python): {sl.size / t_rf / 1e6:.2f} M samples/s "
              f"-> tractionosc {t_rf / sl.size * n / t_count:.0f}x")
    except ImportError:
        print("rainflow not installed (pip install -e '.[test]')")
    print(f"counting throughput {n / t_count / 1e6:.1f} M samples/s against the {TARGET / 1e6:.0f} M target: "
          f"{'met' if n / t_count >= TARGET else 'NOT met'}; peak memory {peak / 2**20:.0f} MiB against 200 MiB: "
          f"{'met' if peak < 200 * 2**20 else 'NOT met'}")


if __name__ == "__main__":
    main()
