"""Nature benchmark: error rates of the self-excited / forced / transient verdict (issue 24, item 3).

Cases drawn by :func:`tractionosc.signals.nature_evaluation.draw_cases` — limit cycles of 150–600 N·m,
forced narrow-band responses of the same RMS (ζ 0.02–0.2), rings and trains of rings; 30–80 N·m noise on a
1–5 kN·m mean; 5–60 s; 200–1000 Hz with 15 % jittered stamps — judged on the whole record and on every zone
the detector finds. Seeds other than the tests' (the tests use seed 0 with few cases). Then the resolution
limit: forced responses of lighter damping (ζ 0.005–0.02) and short records, where the envelope has had
little time to wander, and limit cycles at lower signal-to-noise ratio. Last line: the record verdicts against
the targets (≥ 95 % right, ≤ 5 % of forced responses called self-excited).

Run: ``python benchmarks/nature.py [--cases N] [--seed S]`` (defaults 100 per nature, seed 2026).
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from tractionosc.signals.nature import classify_record
from tractionosc.signals.nature_evaluation import error_rates
from tractionosc.signals.synthetic import SyntheticLog
from tractionosc.signals.timebase import resample


def verdict(log: SyntheticLog) -> str:
    t, x, fs = resample(log.recording().channel("torque"))
    return classify_record(x, fs).nature


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", type=int, default=100)
    ap.add_argument("--seed", type=int, default=2026)
    args = ap.parse_args()
    t0 = time.perf_counter()
    rows = error_rates(args.cases, args.seed)
    print(f"{'judged':7} {'truth':13} {'cases':>5}  self-excited  forced  transient  right")
    for r in rows:
        print(f"{r['judged']:7} {r['truth']:13} {r['cases']:5d}  {r['self-excited']:12.3f}  {r['forced']:6.3f}"
              f"  {r['transient']:9.3f}  {r['right']:5.3f}")
    print(f"({time.perf_counter() - t0:.0f} s)")

    rng = np.random.default_rng(args.seed + 1)
    print("\nresolution: forced responses called self-excited (record verdict, 20 cases a cell)")
    print(f"{'zeta':>6} " + " ".join(f"{d:>6.0f} s" for d in (5, 10, 20, 60)))
    for zeta in (0.005, 0.01, 0.02, 0.05):
        cells = []
        for d in (5, 10, 20, 60):
            wrong = sum(verdict(SyntheticLog(kind="forced", onset=0.0, duration=d, zeta=zeta,
                                             frequency=float(rng.uniform(4, 11)), amplitude=float(rng.uniform(150, 600)),
                                             noise=float(rng.uniform(30, 80)), fs=float(rng.uniform(200, 1000)),
                                             mean=2000.0, seed=int(rng.integers(1 << 30)))) == "self-excited"
                        for _ in range(20))
            cells.append(wrong / 20)
        print(f"{zeta:6.3f} " + " ".join(f"{c:8.2f}" for c in cells))
    print("\nresolution: limit cycles (from the first sample, 20 s) called self-excited against amplitude / noise")
    for ratio in (0.5, 1.0, 2.0, 3.0, 5.0):
        right = sum(verdict(SyntheticLog(kind="from_start", onset=20.0, duration=20.0, amplitude=ratio * 60.0,
                                         noise=60.0, fs=500.0, frequency=float(rng.uniform(4, 11)),
                                         seed=int(rng.integers(1 << 30)))) == "self-excited" for _ in range(20))
        print(f"  A/σ = {ratio:3.1f}: {right / 20:.2f}")
    record = {r["truth"]: r for r in rows if r["judged"] == "record"}
    total = sum(r["cases"] for r in record.values())
    right = sum(r["right"] * r["cases"] for r in record.values()) / total
    false_self = record["forced"]["self-excited"]
    print(f"\nrecord verdicts: {right:.3f} right (target >= 0.95), forced called self-excited {false_self:.3f} "
          f"(target <= 0.05): {'met' if right >= 0.95 and false_self <= 0.05 else 'NOT met'}")


if __name__ == "__main__":
    main()
