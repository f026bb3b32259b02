"""The onset detector on simulated runs, where the truth is known (docs/validation.md).

This sits above ``signals`` and the models in the data flow (simulation results → signals): it runs
models and feeds their results to the detector exactly as a user would, through a netCDF file read as
a recording.

* :func:`belt_onset`: the Stribeck belt oscillator held at a stable belt speed, then switched at t₀
  into the falling branch, where its cycle grows (measurement noise added);
* :func:`bus_metric_against_detector`: a bus twin run of a §6.1 scenario, its oscillation metric's
  zones (1-s band RMS of the wheel torque above 300 N·m, :mod:`tractionosc.runs.metrics`) beside the
  zones of ``detect --min-amplitude`` on the same run file, with the metric's band and its level as
  an amplitude (√2 × 300 N·m) and no relative level — the same question asked two ways.
"""

from __future__ import annotations

import math
import tempfile
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from ..signals.detect import DetectorSettings, Zone, detect


def belt_onset(t0=30.0, t_end=150.0, fs=50.0, noise=0.005, seed=0,
               settings=DetectorSettings(band=(0.1, 0.3), baseline=20.0)):
    """Belt oscillator (m = c = 1: 0.16 Hz) at v_b = 0.9 (stable) until t₀, then v_b = 1.2 (unstable).

    Returns ``(t, v, zones after t₀, t₀, period)``.
    """
    from ..laws import make_law
    from ..models import belt_oscillator
    from ..simulate import RunSettings, simulate

    law = make_law("stribeck-poly", {"k": 3.0, "V21": 1.0, "V22": 2.0})
    model = belt_oscillator(law, mass=1.0, stiffness=1.0, damping=0.0, belt_speed=0.9)
    first = simulate(model, {"x": float(law(0.9)) + 0.01}, RunSettings(t_end=t0, sample_rate=fs))
    y0 = np.array([float(first.x[-1]), float(first.v[-1])])
    second = simulate(model, y0, RunSettings(t_end=t_end - t0, sample_rate=fs), parameters={"belt_speed": 1.2})
    t = np.concatenate([first.time.values[:-1], second.time.values + t0])
    v = np.concatenate([first.v.values[:-1], second.v.values])
    v = v + np.random.default_rng(seed).normal(0, noise, v.size)
    zones = [z for z in detect(v, fs, settings=settings) if z.end > t0]
    return t, v, zones, t0, 1 / 0.159


@dataclass(frozen=True)
class ZonePair:
    """A metric zone and the detector zone over it (nan where one side has none)."""

    wheel: str
    metric_start: float
    metric_end: float
    detector_start: float
    detector_confirmed_at: float
    detector_end: float
    overlap: float  # |intersection| / |union| of the two intervals

    def to_dict(self) -> dict:
        return asdict(self)


def _pair(wheel: str, metric_zone, det: Zone | None) -> ZonePair:
    nan = math.nan
    if metric_zone is None:
        return ZonePair(wheel, nan, nan, det.start, det.confirmed_at, det.end, 0.0)
    if det is None:
        return ZonePair(wheel, metric_zone.start, metric_zone.end, nan, nan, nan, 0.0)
    inter = max(0.0, min(metric_zone.end, det.end) - max(metric_zone.start, det.start))
    union = max(metric_zone.end, det.end) - min(metric_zone.start, det.start)
    return ZonePair(wheel, metric_zone.start, metric_zone.end, det.start, det.confirmed_at, det.end,
                    inter / union if union > 0 else 0.0)


def joined(pairs: list[ZonePair]) -> list[ZonePair]:
    """``pairs`` with the metric zones that share one detector zone joined into one (from the first's start to the
    last's end): the metric splits a zone where its 1-s RMS dips below the level for a moment, the detector's
    envelope rides through such a dip."""
    out: list[ZonePair] = []
    groups: dict[tuple[str, float], list[ZonePair]] = {}
    for p in pairs:
        if math.isnan(p.detector_start) or math.isnan(p.metric_start):
            out.append(p)
        else:
            groups.setdefault((p.wheel, p.detector_start), []).append(p)
    for group in groups.values():
        first = group[0]
        start, end = min(p.metric_start for p in group), max(p.metric_end for p in group)
        out.append(_pair(first.wheel, _Span(start, end),
                         _Span(first.detector_start, first.detector_end, first.detector_confirmed_at)))
    return out


@dataclass(frozen=True)
class _Span:
    """A start and end (and a confirmation time) for :func:`_pair`."""
    start: float
    end: float
    confirmed_at: float = math.nan


def bus_metric_against_detector(scenario: str = "turn-regen-ice", overrides=None,
                                workdir: str | Path | None = None, run=None) -> list[ZonePair]:
    """Metric zones and detector zones of one run of ``scenario`` (see the module docstring); ``run``
    (a :class:`tractionosc.runs.twin_run.Run`) reuses a run already made."""
    from ..runs.metrics import TORQUE_THRESHOLD
    from ..runs.twin_run import run_one
    from ..signals.api import detect_file
    from ..simulate import write_netcdf

    run = run if run is not None else run_one(scenario, overrides)
    band = tuple(float(b) for b in run.metric.band)
    settings = DetectorSettings(band=band, threshold=None)
    with tempfile.TemporaryDirectory(dir=workdir) as tmp:
        path = write_netcdf(run.ds, Path(tmp) / f"{scenario}.nc")
        found = detect_file(path, channels=["wheel_torque"], settings=settings,
                            min_amplitude=f"{math.sqrt(2) * TORQUE_THRESHOLD:.6g} N*m").rows
    detector = [Zone(**{k: v for k, v in row.items() if k != "unit"}) for row in found]
    pairs = []
    for wheel in [str(w) for w in run.ds["wheel"].values]:
        mine = [z for z in run.metric.zones if z.wheel == wheel]
        theirs = [z for z in detector if z.channel == f"wheel_torque.{wheel}"]
        used = set()
        for mz in mine:  # a detector zone may span several metric zones (the metric splits at a dip of its RMS)
            match = next((i for i, d in enumerate(theirs) if d.end >= mz.start and d.start <= mz.end), None)
            if match is not None:
                used.add(match)
            pairs.append(_pair(wheel, mz, theirs[match] if match is not None else None))
        pairs += [_pair(wheel, None, d) for i, d in enumerate(theirs) if i not in used]
    return pairs
