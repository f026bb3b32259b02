"""Measured performance of the onset detector on logs shaped like real ones (docs/validation.md).

Every case is a :class:`~.synthetic.SyntheticLog` — a torque channel with a mean of kN·m, white noise
of 30–50 N·m, time stamps jittered around 400–500 Hz — read the way a recording is read (resampled
linearly onto 1/median step) and run through :func:`~.detect.detect` with the given settings:

* step onsets at 2 s, 12 s and 40 s into logs of 30–60 s;
* oscillation from the first sample, for the whole log and for 90 % of it;
* growing (soft) onsets from 2 N·m with e-folding times of 0.5–5 s;
* decaying bump responses (ζ 0.02–0.3), which are not auto-oscillation;
* the shipped car recording (comma2k19 RAV4 wheel speeds, no known oscillation).

Per case: start latency (start − true onset, in periods of the oscillation), confirmation delay
(confirmed_at − true onset, s) and false zones (zones outside the true oscillation). For growing
onsets the true onset is when the amplitude reaches the in-band noise (see :mod:`.synthetic`); the
detector's own latency — start after the amplitude reached the start level ``low`` × floor,
confirmation after it reached the confirmation level — is given beside it, because the time an
oscillation takes to grow from the noise to a detectable level is physics, not latency.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

from .detect import DetectorSettings, Zone, detect
from .synthetic import SyntheticLog
from .timebase import resample


@dataclass(frozen=True)
class CaseResult:
    case: str
    kind: str
    true_onset: float  # s (nan: no oscillation)
    detected: bool
    start: float  # s, of the zone over the true oscillation
    confirmed_at: float
    start_latency_periods: float  # (start − true onset) / period
    confirmation_delay_s: float  # confirmed_at − true onset
    detector_start_latency_periods: float  # growing: start − time the amplitude reached low × floor
    detector_confirmation_delay_s: float  # growing: confirmed_at − time it reached the confirmation level
    false_zones: int
    frequency_hz: float
    amplitude: float

    def to_dict(self) -> dict:
        return asdict(self)


def realistic_cases() -> dict[str, SyntheticLog]:
    """The evaluation set (names are stable: tests and docs refer to them)."""
    cases = {
        "step at 2 s of 30 s": SyntheticLog(onset=2.0, duration=30.0, mean=2000.0, noise=40.0, fs=450.0, seed=1),
        "step at 12 s of 30 s": SyntheticLog(onset=12.0, duration=30.0, mean=1500.0, noise=30.0, fs=400.0, seed=2),
        "step at 40 s of 60 s": SyntheticLog(onset=40.0, duration=60.0, mean=2500.0, noise=50.0, fs=500.0, seed=3),
        "step 150 N·m at 12 s, noise 50": SyntheticLog(onset=12.0, amplitude=150.0, noise=50.0, seed=4),
        "from the first sample, whole log": SyntheticLog(kind="from_start", onset=30.0, duration=30.0, seed=5),
        "from the first sample, 90 % of the log": SyntheticLog(kind="from_start", onset=27.0, duration=30.0, seed=6),
    }
    for tau in (0.5, 1.0, 2.0, 5.0):
        cases[f"growing τ = {tau:g} s"] = SyntheticLog(kind="growing", tau=tau, onset=5.0, amplitude=400.0,
                                                       duration=5.0 + 6.5 * tau + 8.0, seed=10 + int(4 * tau))
    for zeta in (0.3, 0.1, 0.05, 0.02):
        cases[f"bumps ζ = {zeta:g}"] = SyntheticLog(kind="bumps", zeta=zeta, frequency=8.0, amplitude=800.0,
                                                    seed=20 + int(100 * zeta))
    cases["noise only"] = SyntheticLog(kind="none", seed=30)
    return cases


def _oscillation_end(log: SyntheticLog) -> float:
    return log.onset if log.kind == "from_start" else log.duration


def evaluate_log(name: str, log: SyntheticLog, settings: DetectorSettings = DetectorSettings()) -> CaseResult:
    """One case: the log read as a recording is, detected with ``settings``, scored."""
    rec = log.recording()
    t, x, fs = resample(rec.channel("torque"))
    zones = detect(x, fs, t0=float(t[0]), channel="torque", settings=settings)
    return score(name, log, zones, settings)


def score(name: str, log: SyntheticLog, zones: list[Zone], settings: DetectorSettings) -> CaseResult:
    """Latencies and false zones of ``zones`` against the known truth of ``log``."""
    period = 1.0 / log.frequency
    onset = log.true_onset(settings.band)
    nan = math.nan
    if math.isnan(onset):
        return CaseResult(name, log.kind, nan, False, nan, nan, nan, nan, nan, nan, len(zones), nan, nan)
    end = _oscillation_end(log)
    hits = [z for z in zones if z.end >= onset - 2 * period and z.start <= end]
    false = len(zones) - len(hits)
    if not hits:
        return CaseResult(name, log.kind, onset, False, nan, nan, nan, nan, nan, nan, false, nan, nan)
    z = hits[0]
    det_start, det_conf = nan, nan
    if log.kind == "growing":
        floor = z.floor
        conf = max(settings.threshold * floor if settings.threshold else 0.0, settings.min_amplitude or 0.0)
        det_start = (z.start - log.time_to_reach(settings.low * floor)) / period
        det_conf = z.confirmed_at - log.time_to_reach(conf)
    return CaseResult(name, log.kind, onset, True, z.start, z.confirmed_at, (z.start - onset) / period,
                      z.confirmed_at - onset, det_start, det_conf, false + len(hits) - 1, z.frequency_hz, z.amplitude)


def car_recording_false_zones(settings: DetectorSettings = DetectorSettings()) -> dict[str, int]:
    """Zones on each wheel speed of the shipped car recording (there is no oscillation in it)."""
    from ..data import recording_path
    from .readers import read_recording

    rec = read_recording(recording_path("wheel_speeds.csv"))
    out = {}
    for name in rec.names:
        t, x, fs = resample(rec.channel(name))
        out[name] = len(detect(x, fs, t0=float(t[0]), channel=name, settings=settings))
    return out


def evaluation_table(settings: DetectorSettings = DetectorSettings()) -> list[CaseResult]:
    """Every realistic case scored with ``settings``."""
    return [evaluate_log(name, log, settings) for name, log in realistic_cases().items()]


def format_table(rows: list[CaseResult]) -> list[str]:
    """Markdown table of the evaluation (the report and the benchmark print it)."""
    def f(v, fmt):
        return "—" if isinstance(v, float) and math.isnan(v) else format(v, fmt)

    lines = ["| case | true onset [s] | found | start latency [periods] | confirmation delay [s] | "
             "detector latency, growing [periods / s] | false zones | frequency [Hz] | amplitude |",
             "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        det = (f"{f(r.detector_start_latency_periods, '.2f')} / {f(r.detector_confirmation_delay_s, '.2f')}"
               if r.kind == "growing" else "—")
        found = "—" if math.isnan(r.true_onset) else ("yes" if r.detected else "**no**")
        lines.append(f"| {r.case} | {f(r.true_onset, '.2f')} | {found} | {f(r.start_latency_periods, '.2f')} | "
                     f"{f(r.confirmation_delay_s, '.2f')} | {det} | {r.false_zones} | {f(r.frequency_hz, '.2f')} | "
                     f"{f(r.amplitude, '.0f')} |")
    return lines

