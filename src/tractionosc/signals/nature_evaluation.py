"""Measured error rates of the nature verdict (:mod:`.nature`) on logs shaped like real ones.

Cases are drawn at random — a seed fixes them — over the ranges a bus's torque logger sees: a mean of
1–5 kN·m, white noise of 30–80 N·m, time stamps jittered by 15 % around 200–1000 Hz (resampled linearly
as every recording is), 5–60 s, 4–11 Hz:

* ``self-excited``: a limit cycle of 150–600 N·m from the first sample (``from_start``), switched on
  part-way (``step``) or growing from 2 N·m with an e-folding time of 0.3–3 s (``growing``);
* ``forced``: a stable mode (ζ 0.02–0.2) driven by white noise, of the same RMS as those limit cycles,
  over the whole log or from part-way on;
* ``transient``: one ring or a train of rings (``bumps``, ζ 0.005–0.15, every 3–8 s) of 150–600 N·m.

Each case is judged twice: the whole record (:func:`.nature.classify_record`) and every zone the
detector finds (:func:`.detect.detect`; a forced response seldom has one — it does not rise from its own
level — nor does a ring faster than the detector's decay limit). Rows of :func:`error_rates` give, per
true nature and way of judging, the count and the share of each verdict.
"""

from __future__ import annotations

import math
from collections import Counter
from dataclasses import dataclass

import numpy as np

from .detect import detect
from .nature import NATURES, classify, classify_record
from .synthetic import SyntheticLog
from .timebase import resample

@dataclass(frozen=True)
class Case:
    log: SyntheticLog
    truth: str


def draw_cases(n: int, seed: int = 0) -> list[Case]:
    """``n`` cases of each true nature (see module docstring for the ranges)."""
    rng = np.random.default_rng(seed)
    cases = []
    for truth in NATURES:
        for i in range(n):
            common = dict(duration=float(rng.uniform(5.0, 60.0)), fs=float(rng.uniform(200.0, 1000.0)),
                          mean=float(rng.uniform(1000.0, 5000.0)), noise=float(rng.uniform(30.0, 80.0)),
                          frequency=float(rng.uniform(4.0, 11.0)), amplitude=float(rng.uniform(150.0, 600.0)),
                          seed=int(rng.integers(1 << 30)))
            d = common["duration"]
            if truth == "self-excited":
                kind = ("from_start", "step", "growing")[i % 3]
                extra = {"from_start": dict(onset=d), "step": dict(onset=float(rng.uniform(0.1, 0.5)) * d),
                         "growing": dict(onset=float(rng.uniform(0.05, 0.3)) * d, tau=float(rng.uniform(0.3, 3.0)),
                                         start_amplitude=2.0)}[kind]
                if kind == "growing":  # long enough to reach its amplitude and hold it for 3 s
                    extra["onset"] = min(extra["onset"], 1.0)
                    common["duration"] = max(d, extra["onset"] + extra["tau"] * math.log(common["amplitude"] / 2.0) + 3.0)
            elif truth == "forced":
                kind = "forced"
                extra = dict(zeta=float(rng.uniform(0.02, 0.2)), onset=0.0 if i % 2 == 0 else float(rng.uniform(0.1, 0.5)) * d)
            else:
                kind = "bumps"
                first = float(rng.uniform(0.5, 2.0))
                spacing = float(rng.uniform(3.0, 8.0))
                times = tuple(float(v) for v in np.arange(first, d - 1.0, spacing)) if i % 2 else (first,)
                extra = dict(zeta=float(rng.uniform(0.005, 0.15)), bumps=times)
            cases.append(Case(SyntheticLog(kind=kind, jitter=0.15, **common, **extra), truth))
    return cases


def judge(case: Case) -> tuple[str, list[str]]:
    """The record's verdict and each detector zone's."""
    rec = case.log.recording()
    t, x, fs = resample(rec.channel("torque"))
    whole = classify_record(x, fs).nature
    zones = []
    for z in detect(x, fs, t0=float(t[0])):
        a = int(round((z.start - t[0]) * fs))
        b = int(round((z.end - t[0]) * fs)) + 1
        zones.append(classify(x, fs, z.frequency_hz, start=a, end=b).nature)
    return whole, zones


def error_rates(n: int = 40, seed: int = 0) -> list[dict]:
    """Rows ``{truth, judged, cases, <verdict>: share…, right}`` for the record and the zone verdicts."""
    counts = {("record", t): Counter() for t in NATURES} | {("zone", t): Counter() for t in NATURES}
    for case in draw_cases(n, seed):
        whole, zones = judge(case)
        counts["record", case.truth][whole] += 1
        for v in zones:
            counts["zone", case.truth][v] += 1
    rows = []
    for (how, truth), c in counts.items():
        total = sum(c.values())
        row = {"judged": how, "truth": truth, "cases": total}
        row |= {v: (c[v] / total if total else math.nan) for v in NATURES}
        row["right"] = row[truth]
        rows.append(row)
    return rows
