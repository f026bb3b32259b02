"""The nature of an oscillation from the signal alone: self-excited, forced or transient (SPEC §7).

Three things make a drive line oscillate, and they leave different envelopes:

* **self-excited** — a limit cycle: an unstable mode grows until a nonlinearity holds its amplitude. Its
  envelope is nearly constant (or grows). Measured through additive noise it is a Rice process: a
  sinusoid of amplitude A₀ plus narrow-band Gaussian noise of mean square 2σ² in the analysis band, Rice
  factor K = A₀²/(2σ²).
* **forced** — a stable mode driven by broadband excitation (the road): a narrow-band Gaussian process.
  Its envelope is Rayleigh distributed and wanders on the mode's time scale 1/(ζω) (Rice 1944; the same
  test tells a noise-driven stable mode from a limit cycle in thermoacoustics, Lieuwen 2002; Noiray &
  Schuermans 2013).
* **transient** — ringing after a disturbance: an envelope that decays exponentially.

The statistic that tells the first two apart is the **intensity contrast** of the envelope A(t) (the
scintillation index of optics), ``S = var(A²) / mean(A²)²``: for the Rice process S = (1 + 2K)/(1 + K)² —
0 for a clean limit cycle, 0.17 at K = 10 — and for any narrow-band Gaussian process S = 1 (the intensity
A² is exponentially distributed). It needs no noise level and no model, is invariant to the signal's unit,
its mean (the band-pass removes it) and its gain. A limit cycle counts as self-excited when S <
:data:`CONTRAST_LIMIT` (K > 5.7 for a clean one: the oscillation's power six times the noise's in the
analysis band). The limit of the test is physical: a forced response observed for less than about one
correlation time 1/(ζω) of its envelope has had no time to wander and looks like a limit cycle; the
evidence carries the number of envelope correlation times in the window (``correlation_times``) so that a
reader can judge, and docs/validation-bus.md gives the measured error rates over SNR, bandwidth, duration
and sample rate (``benchmarks/nature.py`` prints them).

The rules, in order, on the window's **active span** (from where the envelope, smoothed over a period, first
reaches half its 90th percentile to where it last does — quiet time or a growth before or after an oscillation is
left out, :func:`active_span`):

1. **transient** when the oscillation's energy comes in rings (at least :data:`RING_SHARE` of it in the
   decaying episodes of :func:`decaying_episodes`, found on the causally filtered envelope), or in isolated
   bursts (contrast above :data:`BURST_CONTRAST`, which no Gaussian process reaches however long), or when
   log A over the active span follows a line (r ≤ −:data:`TREND_R`) down to at most :data:`DECAY_FRACTION` of
   its start;
2. **self-excited** when log A follows a line up by the inverse factor (the growth of an onset);
3. otherwise by the contrast: **self-excited** below :data:`CONTRAST_LIMIT`, **forced** above. Where log A
   follows a line (|r| ≥ TREND_R) the contrast is measured about it (the intensity over the fitted
   exponential), so that a trend does not count as wandering.

The evidence also carries the whole window's line: ``decrement`` (the logarithmic decrement per period,
−λ/f for a slope λ of log A), ``amplitude_change`` and ``trend_r``.

How the window is cut from a detector zone: the signal is band-passed around the zone's frequency (2nd-order
Butterworth, f/1.35 … 1.35 f, forwards and backwards: no phase lag) with context on both sides, and the
envelope (|analytic signal|, SciPy's Hilbert transform) is taken from one period after the zone's start to
one period before its end, leaving out the detector's own rise and fall.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy import signal

from ..errors import UserInputError

NATURES = ("self-excited", "forced", "transient")
#: Intensity contrast below which an envelope is a limit cycle's (1 for a Gaussian narrow-band process).
CONTRAST_LIMIT = 0.2
#: |r| of the log-envelope's line from which the envelope counts as following one exponential.
TREND_R = 0.8
#: A transient's fitted amplitude falls to at most this fraction over the window.
DECAY_FRACTION = 0.5
#: Contrast above which the energy comes in isolated bursts (a Gaussian process gives 1, however long).
BURST_CONTRAST = 4.0
#: Share of the oscillation's energy in rings from which a window is transient.
RING_SHARE = 0.4
#: Relative half-width of the analysis band: [f / BAND_FACTOR, f × BAND_FACTOR].
BAND_FACTOR = 1.35
#: Shortest window that is classified, in periods of the oscillation.
MIN_PERIODS = 3.0


@dataclass(frozen=True)
class Nature:
    """A verdict and the statistics behind it (``evidence``: plain numbers, JSON-ready)."""

    nature: str
    evidence: dict = field(default_factory=dict)

    def to_dict(self) -> dict:
        return {"nature": self.nature, "nature_evidence": dict(self.evidence)}


def analysis_band(frequency: float, fs: float) -> tuple[float, float]:
    """The band around ``frequency`` the envelope is taken in (see module docstring)."""
    return frequency / BAND_FACTOR, min(frequency * BAND_FACTOR, 0.45 * fs)


def envelope(x, fs: float, frequency: float, *, causal: bool = False) -> np.ndarray:
    """|analytic signal| of ``x`` band-passed around ``frequency``, in ``x``'s unit: forwards and backwards
    (zero phase) by default; ``causal`` filters forwards only, starting in the steady state of the first
    sample, which keeps the time asymmetry of a ring (a sudden rise, a slow decay) that a zero-phase filter
    smears into a symmetric bump."""
    lo, hi = analysis_band(frequency, fs)
    sos = signal.butter(2, [lo, hi], btype="band", fs=fs, output="sos")
    x = np.asarray(x, float)
    if causal:
        y, _ = signal.sosfilt(sos, x, zi=signal.sosfilt_zi(sos) * x[0])
    else:
        y = signal.sosfiltfilt(sos, x - x.mean())
    return np.abs(signal.hilbert(y))


def _correlation_time(intensity: np.ndarray, fs: float) -> float:
    """Time for the intensity's autocorrelation (mean removed) to fall below 1/e (s); the window's length
    when it never does."""
    d = intensity - intensity.mean()
    n = d.size
    spec = np.fft.rfft(d, 2 * n)
    acf = np.fft.irfft(spec * np.conj(spec))[:n]
    if acf[0] <= 0:
        return 0.0
    below = np.flatnonzero(acf / acf[0] < math.exp(-1.0))
    return (below[0] if below.size else n) / fs


def _smooth(a: np.ndarray, n: int) -> np.ndarray:
    """Moving mean over ``n`` samples (one period: the envelope without the noise's fastest wobble)."""
    if n <= 1 or a.size < n:
        return a
    c = np.cumsum(np.r_[0.0, a])
    out = (c[n:] - c[:-n]) / n
    pad = a.size - out.size
    return np.r_[np.full(pad // 2, out[0]), out, np.full(pad - pad // 2, out[-1])]


def decaying_episodes(a: np.ndarray, fs: float, frequency: float) -> list[dict]:
    """Rings in an envelope: each a peak reached fast and left by an exponential decay.

    Peaks are taken from the highest down, each excursion (from where the envelope last rose through half
    the peak to where it falls to a quarter of it, or the window's end) masked before the next; the search
    stops at peaks below three times the envelope's 5th percentile (the noise or the oscillation's own floor).
    A candidate lower than the envelope within a period of it, or whose excursion runs into one already
    taken, is a flank of that one and is skipped. An excursion is a ring when its fall lasts at least 1.5
    periods, log A over it follows a line (r ≤ −:data:`TREND_R`), the amplitude falls to half or less, and the
    rise took less than half the time the fall to half took — the time asymmetry no stationary Gaussian process
    has (it is time-reversible), and a limit cycle has no such excursions at all.
    """
    period = max(1, int(round(fs / frequency)))
    s = _smooth(a, period)
    base = float(np.quantile(s, 0.05))
    free = np.ones(s.size, bool)
    episodes = []
    while free.any():
        p = int(np.flatnonzero(free)[np.argmax(s[free])])
        peak = s[p]
        if not peak > 3.0 * base or len(episodes) >= 1000:
            break
        near = s[max(0, p - period):p + period + 1]
        if peak < near.max():  # the flank of a peak already taken, not a peak of its own
            free[max(0, p - period):p + period + 1] = False
            continue
        below_half = np.flatnonzero(s[:p] < 0.5 * peak)
        rise_from = int(below_half[-1]) if below_half.size else 0
        after = np.flatnonzero(s[p:] < 0.25 * peak)
        fall_to = p + int(after[0]) if after.size else s.size - 1
        half = np.flatnonzero(s[p:fall_to + 1] < 0.5 * peak)
        overlaps = not free[rise_from:fall_to + 1].all()  # runs into an excursion already taken
        free[rise_from:fall_to + 1] = False
        if overlaps:
            continue
        if half.size == 0 or fall_to - p < 1.5 * period:
            continue
        rise, fall = (p - rise_from) / fs, half[0] / fs
        t = np.arange(fall_to + 1 - p) / fs
        seg = np.log(np.maximum(a[p:fall_to + 1], 1e-300))
        r = float(np.corrcoef(t, seg)[0, 1])
        if r <= -TREND_R and rise < 0.5 * fall:
            slope = float(np.polyfit(t, seg, 1)[0])
            episodes.append({"peak_s": p / fs, "rise_s": rise, "fall_to_half_s": fall, "trend_r": r,
                             "decrement": -slope / frequency, "span": (rise_from, fall_to + 1)})
    return episodes


def _log_line(a: np.ndarray, fs: float, period: int) -> tuple[float, float, float]:
    """Slope (1/s), intercept and correlation coefficient of the least-squares line through log a(t), a
    smoothed over ``period`` samples first (the noise's fast wobble would lower r without changing the
    trend)."""
    t = np.arange(a.size) / fs
    a = _smooth(a, period)
    log_a = np.log(np.maximum(a, 1e-12 * max(float(a.max()), 1e-300)))
    slope, intercept = np.polyfit(t, log_a, 1)
    r = float(np.corrcoef(t, log_a)[0, 1]) if np.ptp(log_a) > 0 else 0.0
    return float(slope), float(intercept), r


def active_span(a: np.ndarray, fs: float, frequency: float) -> tuple[int, int]:
    """From where the envelope (smoothed over a period) first reaches half its 90th percentile to where it
    last does: the oscillating part of a window with quiet time or a growth before or after it."""
    s = _smooth(a, max(1, int(round(fs / frequency))))
    above = np.flatnonzero(s >= 0.5 * float(np.quantile(s, 0.9)))
    return int(above[0]), int(above[-1]) + 1


def classify_envelope(a: np.ndarray, fs: float, frequency: float, *, causal: np.ndarray | None = None) -> Nature:
    """The verdict on an envelope ``a`` sampled at ``fs`` (zero-phase; ``causal``: the same window's
    envelope filtered forwards only, for the rings; default ``a``). Rules in the module docstring."""
    a = np.asarray(a, float)
    causal = a if causal is None else np.asarray(causal, float)
    duration = a.size / fs
    period = max(1, int(round(fs / frequency)))
    slope, _, r = _log_line(a, fs, period)
    change = math.exp(slope * duration)  # fitted amplitude at the end over that at the start
    episodes = decaying_episodes(causal, fs, frequency)
    ringing = np.zeros(causal.size, bool)
    for e in episodes:
        ringing[slice(*e["span"])] = True
    power = causal * causal
    excess = np.maximum(power - float(np.quantile(power, 0.05)), 0.0)
    ring_share = float(excess[ringing].sum() / excess.sum()) if excess.sum() > 0 else 0.0
    first, last = active_span(a, fs, frequency)
    if (last - first) * frequency < MIN_PERIODS * fs:
        first, last = 0, a.size
    active = a[first:last]
    a_slope, a_intercept, a_r = _log_line(active, fs, period)
    intensity = active * active
    if abs(a_r) >= TREND_R:  # an exponential trend is not wandering: measure about it
        intensity = intensity / np.exp(2.0 * (a_slope * np.arange(active.size) / fs + a_intercept))
    contrast = float(intensity.var() / intensity.mean() ** 2)
    tau = _correlation_time(intensity, fs)
    evidence = {
        "statistic": "intensity contrast var(A^2)/mean(A^2)^2 (0: limit cycle, 1: Gaussian narrow-band)",
        "contrast": contrast, "contrast_limit": CONTRAST_LIMIT,
        "decrement": -slope / frequency, "amplitude_change": change, "trend_r": r,
        "rings": len(episodes), "ring_share": ring_share,
        "window_s": duration, "active_s": [first / fs, last / fs], "periods": duration * frequency,
        "correlation_times": float(active.size / fs / tau) if tau > 0 else math.inf,
    }
    active_change = math.exp(a_slope * active.size / fs)
    evidence["active_change"] = active_change
    if (ring_share >= RING_SHARE or (a_r <= -TREND_R and active_change <= DECAY_FRACTION)
            or contrast > BURST_CONTRAST):
        return Nature("transient", evidence)
    if a_r >= TREND_R and active_change >= 1.0 / DECAY_FRACTION:
        return Nature("self-excited", evidence)
    return Nature("self-excited" if contrast < CONTRAST_LIMIT else "forced", evidence)


def classify(x, fs: float, frequency: float, *, start: int = 0, end: int | None = None) -> Nature:
    """The nature of the oscillation at ``frequency`` (Hz) in samples ``start:end`` of ``x`` (uniform at
    ``fs``). The samples around the window, where there are any, are filtered with it (no filter edge
    inside the window); one period at each end of the window is left out."""
    x = np.asarray(x, float)
    end = x.size if end is None else end
    if not (math.isfinite(frequency) and 0 < frequency < fs / 2):
        raise UserInputError(f"frequency {frequency!r} Hz", field="frequency",
                             allowed=f"0 < f < Nyquist ({fs / 2:g} Hz)")
    if not 0 <= start < end <= x.size:
        raise UserInputError(f"window {start}:{end} of {x.size} samples", field="window")
    period = max(1, int(round(fs / frequency)))
    pad = 4 * period
    lo, hi = max(0, start - pad), min(x.size, end + pad)
    a = envelope(x[lo:hi], fs, frequency)
    causal = envelope(x[lo:hi], fs, frequency, causal=True)
    first, last = start - lo + period, end - lo - period
    if (last - first) < MIN_PERIODS * period:
        first, last = start - lo, end - lo
    if last - first < 4:
        raise UserInputError(f"window of {end - start} samples", field="window",
                             allowed="at least a few periods of the oscillation")
    return classify_envelope(a[first:last], fs, frequency, causal=causal[first:last])


def classify_record(x, fs: float, band: tuple[float, float] = (3.0, 12.0)) -> Nature:
    """The nature of the strongest oscillation in ``band`` over the whole record ``x`` (uniform at ``fs``):
    the Welch peak in the band (:func:`~.spectra.dominant_frequency`) is the frequency the envelope is
    taken at. For a record in which the detector finds no zone — a forced response that never rises from
    its own level, a ring that decays too fast to confirm — this is the verdict; the evidence carries the
    frequency."""
    from .spectra import dominant_frequency

    x = np.asarray(x, float)
    if x.ndim != 1 or x.size < 16 or not np.all(np.isfinite(x)):
        raise UserInputError("the record needs at least 16 finite samples", field="x")
    lo, hi = band
    if not (0 < lo < hi < fs / 2):
        raise UserInputError(f"band {lo:g}–{hi:g} Hz", field="--band",
                             allowed=f"0 < LOW < HIGH < Nyquist ({fs / 2:g} Hz)")
    df = min(0.25, (hi - lo) / 8.0, fs / 32.0)
    frequency = dominant_frequency(x, fs, band, df=df).frequency
    verdict = classify(x, fs, frequency)
    return Nature(verdict.nature, {**verdict.evidence, "frequency_hz": frequency})
