"""Spectra with their parameters stated (SPEC §7): Welch PSD, ESD, spectrogram, coherence, peaks, Campbell.

All take uniformly sampled data (see :mod:`.timebase`). The Welch estimate uses segments of
``nperseg`` samples (default: the power of two giving Δf ≈ ``df``, default 0.25 Hz, but at least 8
averages when the record allows), a Hann window, 50 % overlap, linear detrending; Δf = fs/nperseg
and the number of averages K are returned with the estimate.

The dominant frequency in a band is the PSD peak refined by a parabola through the log-power of the
three bins around it; its uncertainty is measured, not assumed: the standard error (std/√K) of the
same refined peak in each of the K windowed segments, and never below the bin width / (2√K).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import signal

from ..errors import UserInputError

WINDOW = "hann"
OVERLAP = 0.5


@dataclass(frozen=True)
class PSD:
    f: np.ndarray
    p: np.ndarray
    fs: float
    df: float
    nperseg: int
    averages: int
    window: str = WINDOW
    overlap: float = OVERLAP

    def band(self, low: float, high: float) -> tuple[np.ndarray, np.ndarray]:
        sel = (self.f >= low) & (self.f <= high)
        return self.f[sel], self.p[sel]


def _check(x: np.ndarray, fs: float, name: str = "signal") -> np.ndarray:
    x = np.asarray(x, float)
    if x.size < 16:
        raise UserInputError(f"{name}: {x.size} samples, too short for a spectrum", allowed="at least 16 samples")
    if not np.all(np.isfinite(x)):
        raise UserInputError(f"{name}: NaN or infinite values", allowed="finite values (see --nans)")
    if np.ptp(x) == 0:
        raise UserInputError(f"{name}: constant signal, its spectrum is empty", allowed="a signal that varies")
    if not (fs > 0 and math.isfinite(fs)):
        raise UserInputError(f"bad sampling rate {fs}", allowed="> 0")
    return x


def segment_length(n: int, fs: float, df: float = 0.25, min_averages: int = 8) -> int:
    """Welch segment length: the power of two giving Δf ≈ ``df``, shortened until ``min_averages`` fit."""
    target = 2 ** int(round(math.log2(max(fs / df, 16))))
    # with 50 % overlap, K = 2n/nperseg − 1 segments: shorten until min_averages fit (or 16 samples)
    while target > 16 and 2 * n / target - 1 < min_averages:
        target //= 2
    return int(min(target, n))


def welch(x, fs: float, *, df: float = 0.25, nperseg: int | None = None, name: str = "signal") -> PSD:
    """Welch PSD with Hann window, 50 % overlap and linear detrend, its Δf and averages stated."""
    x = _check(x, fs, name)
    nper = nperseg or segment_length(x.size, fs, df)
    noverlap = int(nper * OVERLAP)
    f, p = signal.welch(x, fs=fs, window=WINDOW, nperseg=nper, noverlap=noverlap, detrend="linear",
                        scaling="density")
    step = nper - noverlap
    averages = 1 + (x.size - nper) // step
    return PSD(f, p, fs, fs / nper, nper, int(averages))


def esd(x, fs: float, name: str = "signal") -> tuple[np.ndarray, np.ndarray]:
    """Energy spectral density of a transient, one-sided, ``2|X(f)|²/fs²`` (units² s/Hz), no window."""
    x = _check(x, fs, name)
    X = np.fft.rfft(x - x.mean())
    e = 2.0 * np.abs(X) ** 2 / fs**2
    e[0] /= 2.0
    return np.fft.rfftfreq(x.size, 1.0 / fs), e


def spectrogram(x, fs: float, *, df: float = 0.5, name: str = "signal"):
    """``(f, t, S)`` with Hann segments of fs/df samples and 75 % overlap (stated in the figure)."""
    x = _check(x, fs, name)
    nper = min(x.size, 2 ** int(round(math.log2(max(fs / df, 16)))))
    return signal.spectrogram(x, fs=fs, window=WINDOW, nperseg=nper, noverlap=3 * nper // 4, detrend="linear")


def coherence(x, y, fs: float, *, df: float = 0.25):
    """Magnitude-squared coherence with the Welch parameters of :func:`welch`: ``(f, C, nperseg, K)``."""
    x = _check(x, fs, "x")
    y = _check(y, fs, "y")
    n = min(x.size, y.size)
    nper = segment_length(n, fs, df)
    f, c = signal.coherence(x[:n], y[:n], fs=fs, window=WINDOW, nperseg=nper, noverlap=nper // 2, detrend="linear")
    return f, c, nper, 1 + (n - nper) // (nper - nper // 2)


def _refine(f: np.ndarray, p: np.ndarray, k: int) -> float:
    if 0 < k < len(p) - 1 and np.all(p[k - 1:k + 2] > 0):
        a, b, c = np.log(p[k - 1:k + 2])
        denom = a - 2 * b + c
        if denom < 0:
            return float(f[k] + 0.5 * (a - c) / denom * (f[1] - f[0]))
    return float(f[k])


@dataclass(frozen=True)
class Peak:
    frequency: float
    uncertainty: float
    power: float


def dominant_frequency(x, fs: float, band: tuple[float, float] | None = None, *, df: float = 0.25,
                       psd: PSD | None = None) -> Peak:
    """The dominant frequency in ``band`` with its measured uncertainty (see the module docstring)."""
    psd = psd or welch(x, fs, df=df)
    low, high = band or (psd.df, fs / 2)
    if not (0 <= low < high):
        raise UserInputError(f"bad band {low} {high}", field="--band", allowed="0 <= LOW < HIGH")
    sel = np.where((psd.f >= low) & (psd.f <= high))[0]
    if sel.size == 0:
        raise UserInputError(f"band {low:g}–{high:g} Hz holds no frequency bin (Δf = {psd.df:.3g} Hz, "
                             f"Nyquist {fs / 2:g} Hz)", field="--band")
    k = int(sel[np.argmax(psd.p[sel])])
    edge = k in (sel[0], sel[-1])  # a peak on the band edge is not refined across it
    f0 = float(psd.f[k]) if edge else _refine(psd.f, psd.p, k)
    # per-segment refined peaks: their spread gives the uncertainty
    x = np.asarray(x, float)
    nper, step = psd.nperseg, psd.nperseg - psd.nperseg // 2
    win = signal.get_window(WINDOW, nper)
    freqs = np.fft.rfftfreq(nper, 1.0 / fs)
    ests = []
    for start in range(0, x.size - nper + 1, step):
        seg = signal.detrend(x[start:start + nper]) * win
        pw = np.abs(np.fft.rfft(seg)) ** 2
        s = np.where((freqs >= low) & (freqs <= high))[0]
        if s.size:
            ests.append(_refine(freqs, pw, int(s[np.argmax(pw[s])])))
    K = max(len(ests), 1)
    spread = float(np.std(ests) / math.sqrt(K)) if len(ests) > 1 else psd.df / 2
    return Peak(f0, max(spread, psd.df / (2 * math.sqrt(K))), float(psd.p[k]))


@dataclass(frozen=True)
class Campbell:
    times: np.ndarray
    speeds: np.ndarray
    peaks: np.ndarray
    slope: float  # Hz per unit of speed
    intercept: float
    kind: str  # "fixed mode", "speed order" or "undetermined"


def campbell(x, speed, fs: float, band: tuple[float, float], *, df: float = 0.5) -> Campbell:
    """Peak frequency of ``x`` in ``band`` per spectrogram slice against the speed channel (same grid).

    A fixed mode keeps its frequency as the speed changes (|slope| × speed range below a bin); a speed
    order has a frequency proportional to speed (intercept within two bins of zero)."""
    f, t, S = spectrogram(x, fs, df=df)
    sel = (f >= band[0]) & (f <= band[1])
    if not sel.any():
        raise UserInputError("band holds no frequency bin", field="--band")
    peaks = f[sel][np.argmax(S[sel], axis=0)]
    sp = np.interp(t, np.arange(len(speed)) / fs, speed)
    if np.ptp(sp) == 0:
        return Campbell(t, sp, peaks, 0.0, float(np.median(peaks)), "undetermined")
    slope, intercept = np.polyfit(sp, peaks, 1)
    resolution = f[1] - f[0]
    if abs(slope) * np.ptp(sp) < resolution:
        kind = "fixed mode"
    elif abs(intercept) < 2 * resolution:
        kind = "speed order"
    else:
        kind = "undetermined"
    return Campbell(t, sp, peaks, float(slope), float(intercept), kind)
