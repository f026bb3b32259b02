"""Onset detection of auto-oscillation zones, streaming and offline (SPEC §7).

One numba kernel processes samples one by one with a fixed-size state, so it runs inside a control
loop or over a whole file chunk by chunk with constant memory. Per sample:

1. **band-pass**: 2nd-order Butterworth band-pass (4th-order response) as two biquads, ``band`` in
   Hz. The filter starts in its *steady state for the first sample* (``scipy.signal.sosfilt_zi`` ×
   x₀), as if the signal had always had that value: a torque log with a mean of 2 kN·m does not ring
   the filter at the start. Being a band-pass it removes the mean (and ramps: its numerator is s²),
   so the levels below are those of the oscillation, never of the offset.
2. **envelope**: m(t), an exponential mean of the band-passed square with the time constant of one
   period at the band centre; the amplitude is a = √(2m) (the amplitude of a sinusoid).
3. **noise floor** f: *minimum statistics* (Martin 2001, the noise tracker of speech enhancement).
   The band-passed square is averaged over blocks of ``block`` s; f is the smallest of the last
   ``baseline``/``block`` block means times the bias factor 1/E[min] of that many χ²_ν/ν variables
   (ν = 2 L (∫|H|²)²/∫|H|⁴, the degrees of freedom of a block of band-passed Gaussian noise), so that
   for noise f is the noise's mean square. A minimum follows the quiet parts of a record: an
   oscillation that lasts most of the record does not become its own floor, as a mean would make it.
   Blocks are not taken while a candidate or zone is open (the floor is frozen there).
   **Where the floor starts.** Offline (:func:`detect`) the floor starts at :func:`spectral_floor`:
   the mean square that the band-pass passes of the *broadband* part of the first ``baseline`` s —
   the Welch PSD with narrow lines removed by a running median across frequency — so a record that
   oscillates from its first sample is measured against its noise, not against the oscillation. A
   :class:`StreamingDetector` takes that starting floor as ``floor=`` (from a calibration, a previous
   run or the offline estimate); without it, it learns the floor from its first block and cannot
   open a zone before.
4. **candidate**: a rises above ``low`` × √f — its time is the estimated **start**; it is dropped
   when a stays below that level for one period T (a shorter dip keeps it and its start), and its
   start moves to the present when a has decayed for a whole period T in a row to below a third of
   the candidate's peak — a zone that grows out of a dying transient starts where the decay ended,
   not where the transient began, while a dip of a live (modulated) oscillation does not move it;
5. **confirmation**: a stays above the confirmation level and does not decay, a(t) ≥
   ``decay_ratio`` × a(t − T) (T one period at the band's low edge, held in a ring buffer; counted
   only once t − T lies inside the candidate), for ``periods`` periods at the band centre — counted
   with a leak (a sample that fails takes one back), so an amplitude-modulated oscillation that mostly
   holds confirms while the fall of a bump drains what its rise gave;
   a decaying transient such as a wheel's response to a bump (which loses far more than 15 % per T)
   never confirms. Nor may a falls below ``decay_ratio`` × its peak hold (a peak tracker released at
   that same rate, decay_ratio per T): a sustained oscillation never falls from its own recent peak,
   while an impulse inside an open candidate (a second bump, the rear axle after the front) rises and
   falls within a fraction of the confirmation time. The resolution this gives: a transient decaying
   by less than 15 % per T (ζ below about 0.163/(2π f T), 0.01 at 8 Hz) counts as sustained. The
   confirmation level is the largest of the criteria given: ``threshold`` × √f
   (relative) and ``min_amplitude`` (absolute, in the signal's unit); the time is **confirmed_at**;
6. **end**: a falls below ``low`` × √f — and, with ``min_amplitude``, below half of it
   (hysteresis) — for one period T.

While a zone is open the kernel counts up-crossings of the band-passed signal (frequency), keeps the
peak envelope (amplitude, in the signal's unit) and sums the raw signal (the zone's mean). Offline
detection is the same kernel over the whole record, so a streaming detector given the same starting
floor gives identical zones, however the samples are chunked.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, replace

import numba as nb
import numpy as np
from scipy import signal, stats

from ..errors import UserInputError
from .nature import classify

#: A zone confirmed at ``min_amplitude`` ends when its amplitude falls below this fraction of it.
END_FRACTION = 0.5


@dataclass(frozen=True)
class DetectorSettings:
    """Detector parameters (see the module docstring for what each does).

    ``threshold`` (relative, × the floor amplitude) and ``min_amplitude`` (absolute, the signal's
    unit) may be given alone or together; when both are given, both hold for a zone.
    """

    band: tuple[float, float] = (3.0, 12.0)
    threshold: float | None = 6.0
    low: float = 2.5
    decay_ratio: float = 0.85
    periods: float = 2.5  # confirmation time after maturity, in periods at the band centre (see module doc)
    baseline: float | None = None  # s; default 50 periods of the band's low edge
    min_amplitude: float | None = None  # in the signal's unit
    block: float | None = None  # s; default the larger of 0.5 s and 2 periods of the band's low edge

    @property
    def baseline_seconds(self) -> float:
        return self.baseline if self.baseline is not None else 50.0 / self.band[0]

    @property
    def block_seconds(self) -> float:
        return self.block if self.block is not None else max(0.5, 2.0 / self.band[0])

    def check(self, fs: float) -> None:
        lo, hi = self.band
        if not (math.isfinite(fs) and fs > 0):
            raise UserInputError(f"sampling rate {fs!r}", field="fs", allowed="a finite rate > 0 Hz")
        if not (0 < lo < hi < fs / 2):
            raise UserInputError(f"band {lo:g}–{hi:g} Hz", field="--band",
                                 allowed=f"0 < LOW < HIGH < Nyquist ({fs / 2:g} Hz)")
        if self.threshold is None and self.min_amplitude is None:
            raise UserInputError("give a relative threshold, a minimum amplitude or both", field="--threshold")
        if not (math.isfinite(self.low) and self.low > 1):
            raise UserInputError(f"low level {self.low!r}", field="detector.low", allowed="> 1")
        if self.threshold is not None and not (math.isfinite(self.threshold) and self.threshold > self.low):
            raise UserInputError(f"threshold {self.threshold!r}", field="--threshold",
                                 allowed=f"a finite number above the start level {self.low:g}")
        if self.min_amplitude is not None and not (math.isfinite(self.min_amplitude) and self.min_amplitude > 0):
            raise UserInputError(f"minimum amplitude {self.min_amplitude!r}", field="--min-amplitude",
                                 allowed="a finite value > 0 in the channel's unit")
        if not 0 < self.decay_ratio <= 1 or not self.periods > 0:
            raise UserInputError("decay_ratio in (0, 1], periods > 0", field="detector")
        if not (self.baseline_seconds > 0 and math.isfinite(self.baseline_seconds)):
            raise UserInputError(f"baseline {self.baseline!r}", field="detector.baseline", allowed="> 0 s")
        if not (0 < self.block_seconds <= self.baseline_seconds):
            raise UserInputError(f"block {self.block_seconds!r} s", field="detector.block",
                                 allowed=f"0 < block <= baseline ({self.baseline_seconds:g} s)")


@dataclass(frozen=True)
class Zone:
    """An oscillation zone. ``amplitude`` is the peak envelope, ``mean`` the signal's mean over the
    zone and ``floor`` the noise-floor amplitude it was confirmed against, all in the signal's unit.
    ``nature`` (self-excited, forced or transient) and ``nature_evidence`` come from
    :func:`.nature.classify` over the zone's samples: :func:`detect` gives them; a
    :class:`StreamingDetector` keeps no samples and leaves them None."""

    channel: str
    start: float
    end: float
    frequency_hz: float
    amplitude: float
    confirmed_at: float
    mean: float = math.nan
    floor: float = math.nan
    nature: str | None = None
    nature_evidence: dict | None = None

    def to_dict(self) -> dict:
        return asdict(self)


# kernel state (float64 array, persists between calls)
(_M, _FLOOR, _MODE, _START, _CONF, _BELOW, _PEAK, _CROSS, _FIRST, _LAST, _PREV, _RING, _K, _CONFK, _SUMX, _NX,
 _BSUM, _BN, _FCOUNT, _FIDX, _FCONF, _INIT, _SUMMARK, _NMARK, _HOLD, _NDEC) = range(26)
N_STATE = 26
# kernel parameters (float64 array)
(_ALPHA, _THR2, _LOW2, _DECAY2, _NCONF, _NPERIOD, _NEND, _AMIN2, _AEND2, _NBLOCK, _RELEASE) = range(11)
_FIELDS = 7  # start, end, confirmed (sample indices), frequency (cycles per sample), peak m, mean, floor m


@nb.njit(cache=True)
def detector_kernel(x, sos, zi, st, z, ring, fring, bias, par, zones, max_zones):
    """Process samples ``x``; ``st``, ``z``, ``ring``, ``fring`` persist between calls.

    Returns the number of zones closed in ``x`` (those beyond ``max_zones`` are counted, not written).
    Everything is kept in local variables inside the loop and stored back at the end: numba cannot
    keep array elements in registers, and this doubles the throughput.
    """
    n = x.shape[0]
    if n == 0:
        return 0
    b00, b01, b02, a01, a02 = sos[0, 0], sos[0, 1], sos[0, 2], sos[0, 4], sos[0, 5]
    b10, b11, b12, a11, a12 = sos[1, 0], sos[1, 1], sos[1, 2], sos[1, 4], sos[1, 5]
    if st[_INIT] == 0.0:  # steady state for the first sample: no start-up ringing from the signal's mean
        z[0, 0], z[0, 1], z[1, 0], z[1, 1] = zi[0, 0] * x[0], zi[0, 1] * x[0], zi[1, 0] * x[0], zi[1, 1] * x[0]
        st[_INIT] = 1.0
    z00, z01, z10, z11 = z[0, 0], z[0, 1], z[1, 0], z[1, 1]
    alpha, thr2, low2, decay2 = par[_ALPHA], par[_THR2], par[_LOW2], par[_DECAY2]
    n_conf, n_period, n_end = par[_NCONF], int(par[_NPERIOD]), par[_NEND]
    amin2, aend2, n_block, release = par[_AMIN2], par[_AEND2], par[_NBLOCK], par[_RELEASE]
    n_ring = fring.shape[0]
    m, floor, mode, start, conf, below = st[_M], st[_FLOOR], st[_MODE], st[_START], st[_CONF], st[_BELOW]
    peak, cross, first, last, prev = st[_PEAK], st[_CROSS], st[_FIRST], st[_LAST], st[_PREV]
    ri, k, confk, sumx, nx = int(st[_RING]), st[_K], st[_CONFK], st[_SUMX], st[_NX]
    bsum, bn, fcount, fidx, fconf = st[_BSUM], st[_BN], int(st[_FCOUNT]), int(st[_FIDX]), st[_FCONF]
    summark, nmark, hold, ndec = st[_SUMMARK], st[_NMARK], st[_HOLD], st[_NDEC]
    nz = 0
    for i in range(n):
        xi = x[i]
        y = b00 * xi + z00  # direct form II transposed
        z00 = b01 * xi - a01 * y + z01
        z01 = b02 * xi - a02 * y
        v = b10 * y + z10
        z10 = b11 * y - a11 * v + z11
        z11 = b12 * y - a12 * v
        v2 = v * v
        m += alpha * (v2 - m)
        past = ring[ri]  # the envelope (mean square) one period ago
        ring[ri] = m
        ri += 1
        if ri == n_period:
            ri = 0
        if mode == 0.0:
            bsum += v2
            bn += 1.0
            if bn >= n_block:  # a finished block: the floor is the bias-corrected minimum of the last ones
                fring[fidx] = bsum / bn
                fidx = (fidx + 1) % n_ring
                if fcount < n_ring:
                    fcount += 1
                lowest = fring[0]
                for j in range(1, fcount):
                    if fring[j] < lowest:
                        lowest = fring[j]
                floor = bias[fcount] * lowest
                bsum = 0.0
                bn = 0.0
            if floor > 0.0 and m > low2 * floor:
                mode = 1.0
                start = k
                conf = 0.0
                below = 0.0
                ndec = 0.0
                peak = m
                cross = 0.0
                first = -1.0
                sumx = 0.0
                nx = 0.0
                hold = m
        if mode != 0.0:
            sumx += xi
            nx += 1.0
            if m > peak:
                peak = m
            if prev < 0.0 <= v:  # up-crossing, for the frequency
                if first < 0.0:
                    first = k
                else:
                    cross += 1.0
                    last = k
            hold *= release  # peak hold released at the decay criterion's own rate (decay_ratio² per T)
            if m > hold:
                hold = m
            if mode == 1.0:
                # the decay test counts only once the envelope one period ago lies inside the candidate,
                # otherwise every onset (also a bump's) looks like growth; the peak-hold test catches the
                # rise and fall of an impulse inside an open candidate (a second bump), which the first cannot
                mature = (k - start) >= n_period
                level = thr2 * floor
                if amin2 > level:
                    level = amin2
                if m < low2 * floor:
                    # below the start level for one period T: a transient, back to idle, nothing reported
                    # (a shorter dip, noise on a slowly growing oscillation, keeps the candidate and its start)
                    if conf > 0.0:
                        conf -= 1.0
                    below += 1.0
                    if below >= n_end:
                        mode = 0.0
                        below = 0.0
                        bsum = 0.0
                        bn = 0.0
                else:
                    below = 0.0
                    if mature and m > level and m >= decay2 * past and m >= decay2 * hold:
                        conf += 1.0
                        if conf >= n_conf:
                            mode = 2.0
                            confk = k
                            fconf = floor
                    elif mature:
                        # not sustained: the count leaks (a modulated oscillation that mostly holds still
                        # confirms; a bump's fall drains what its rise gave)
                        if conf > 0.0:
                            conf -= 1.0
                    if mature and m < decay2 * past:
                        ndec += 1.0
                        if ndec >= n_period and m * 9.0 < peak:
                            # decayed for a whole period T to below a third of the candidate's peak amplitude:
                            # what came before is a transient dying out, not the start of this zone; the start
                            # moves to where the decay ends (a dip of a live oscillation does not move it)
                            start = k
                            peak = m
                            ndec = 0.0
                    else:
                        ndec = 0.0
            if mode == 2.0:
                end_level = low2 * floor
                if aend2 > end_level:
                    end_level = aend2
                if m < end_level:
                    if below == 0.0:
                        summark = sumx - xi
                        nmark = nx - 1.0
                    below += 1.0
                    if below >= n_end:
                        if nz < max_zones:
                            zones[nz, 0] = start
                            zones[nz, 1] = k - n_end
                            zones[nz, 2] = confk
                            zones[nz, 3] = cross / (last - first) if cross > 0.0 else 0.0
                            zones[nz, 4] = peak
                            zones[nz, 5] = summark / nmark if nmark > 0.0 else xi
                            zones[nz, 6] = fconf
                        nz += 1
                        mode = 0.0
                        below = 0.0
                        bsum = 0.0
                        bn = 0.0
                else:
                    below = 0.0
        prev = v
        k += 1.0
    z[0, 0], z[0, 1], z[1, 0], z[1, 1] = z00, z01, z10, z11
    st[_M], st[_FLOOR], st[_MODE], st[_START], st[_CONF], st[_BELOW] = m, floor, mode, start, conf, below
    st[_PEAK], st[_CROSS], st[_FIRST], st[_LAST], st[_PREV] = peak, cross, first, last, prev
    st[_RING], st[_K], st[_CONFK], st[_SUMX], st[_NX] = ri, k, confk, sumx, nx
    st[_BSUM], st[_BN], st[_FCOUNT], st[_FIDX], st[_FCONF] = bsum, bn, fcount, fidx, fconf
    st[_SUMMARK], st[_NMARK], st[_HOLD], st[_NDEC] = summark, nmark, hold, ndec
    return nz


def band_filter(band: tuple[float, float], fs: float) -> np.ndarray:
    """The detector's band-pass as second-order sections (2nd-order Butterworth, two biquads)."""
    return np.ascontiguousarray(signal.butter(2, list(band), btype="bandpass", fs=fs, output="sos"), float)


def _band_response(sos: np.ndarray, fs: float, n: int = 8192) -> tuple[np.ndarray, np.ndarray]:
    f, h = signal.sosfreqz(sos, worN=n, fs=fs)
    return f, np.abs(h) ** 2


def block_degrees_of_freedom(sos: np.ndarray, fs: float, block_s: float) -> float:
    """ν of a block mean of band-passed Gaussian white noise: 2 L (∫|H|²)² / ∫|H|⁴ (L the block length)."""
    f, h2 = _band_response(sos, fs)
    return float(2.0 * block_s * np.trapezoid(h2, f) ** 2 / np.trapezoid(h2**2, f))


def minimum_bias(dof: float, count: int) -> np.ndarray:
    """``b[j] = 1 / E[min of j iid χ²_ν/ν]`` for j = 0…count (b[0] unused): the minimum-statistics correction."""
    grid = np.linspace(0.0, 1.0, 4001)
    sf = stats.chi2.sf(grid * dof, dof)
    out = np.ones(count + 1)
    for j in range(1, count + 1):
        out[j] = 1.0 / np.trapezoid(sf**j, grid)  # E[X] = ∫ P(X > x) dx; min of j variables has sf^j (X ≤ 1 here)
    out[1] = 1.0  # the mean of one block is unbiased (the integral above cuts the tail beyond 1)
    return out


#: The seed needs the band resolved into at least this many Welch bins (a line spans about 4).
MIN_SEED_BINS = 12


def spectral_floor(x, fs: float, settings: DetectorSettings = DetectorSettings()) -> float | None:
    """Mean square of the band-passed *broadband* part of the first ``baseline`` s of ``x``, or None.

    The Welch PSD (Hann, 50 % overlap, linear detrend, Δf ≈ band width / 36 or as fine as three
    averages allow) over ``[low/2, 2·high]``, smoothed by a running median across frequency about a
    third of the band wide — wider than a sinusoid's line (about 4 bins), so a line is removed while
    a coloured noise spectrum is followed — divided by the median-to-mean ratio of its χ²_{2K}
    estimates, weighted by the band-pass's |H(f)|² and integrated. For a record that oscillates from
    its first sample this is the level of its noise, not of its oscillation; for pure noise it is the
    noise's mean square. None when the first ``baseline`` s cannot resolve the band into
    :data:`MIN_SEED_BINS` bins (a narrow band at low frequency over a short baseline): no line could
    be told from the noise there, and the floor is then learnt by the kernel from its first block.
    """
    settings.check(fs)
    x = np.asarray(x, float)
    lo, hi = settings.band
    seg = x[:min(x.size, int(settings.baseline_seconds * fs))]
    nper = 2 ** int(round(math.log2(max(fs * 36.0 / (hi - lo), 16))))
    while nper > 16 and nper > seg.size // 2:  # at least three averages
        nper //= 2
    if seg.size < 32 or fs / nper > (hi - lo) / MIN_SEED_BINS:
        return None
    f, p = signal.welch(seg, fs=fs, window="hann", nperseg=nper, noverlap=nper // 2, detrend="linear")
    averages = 1 + (seg.size - nper) // (nper - nper // 2)
    sel = (f >= lo / 2) & (f <= min(2 * hi, fs / 2))
    in_band = np.count_nonzero((f >= lo) & (f <= hi))
    width = max(5, in_band // 3) | 1
    from scipy.ndimage import median_filter

    smooth = median_filter(p[sel], size=width, mode="nearest")
    dof = 2.0 * averages
    smooth = smooth / (stats.chi2.median(dof) / dof)
    h2 = np.abs(signal.sosfreqz(band_filter(settings.band, fs), worN=f[sel], fs=fs)[1]) ** 2
    ms = float(np.trapezoid(smooth * h2, f[sel]))
    return ms if ms > 0 and math.isfinite(ms) else None


class StreamingDetector:
    """Sample-by-sample (or chunk-by-chunk) detector with constant memory; see the module docstring.

    ``floor`` is the starting noise floor as a mean square of the band-passed signal (the signal's
    unit squared; :func:`spectral_floor` gives it from data). Without it the floor is learnt from the
    first block and no zone can open before.
    """

    def __init__(self, fs: float, settings: DetectorSettings = DetectorSettings(), channel: str = "",
                 t0: float = 0.0, max_zones: int = 10_000, floor: float | None = None) -> None:
        settings.check(fs)
        self.fs = float(fs)
        self.settings = settings
        self.channel = channel
        lo, hi = settings.band
        self.sos = band_filter(settings.band, fs)
        self.zi = np.ascontiguousarray(signal.sosfilt_zi(self.sos))
        self.state = np.zeros(N_STATE)
        self.z = np.zeros((2, 2))
        centre = math.sqrt(lo * hi)
        self.n_period = max(2, int(round(fs / lo)))
        self.ring = np.zeros(self.n_period)
        n_block = max(1, int(round(settings.block_seconds * fs)))
        n_blocks = max(1, int(round(settings.baseline_seconds / settings.block_seconds)))
        self.floor_ring = np.zeros(n_blocks)
        dof = block_degrees_of_freedom(self.sos, fs, n_block / fs)
        self.bias = minimum_bias(dof, n_blocks)
        amin2 = 0.0 if settings.min_amplitude is None else settings.min_amplitude**2 / 2.0
        self.params = np.array([
            1.0 - math.exp(-centre / fs),  # envelope time constant: one period at the band centre
            0.0 if settings.threshold is None else settings.threshold**2,
            settings.low**2, settings.decay_ratio**2,
            float(max(1, int(round(settings.periods * fs / centre)))), float(self.n_period), float(self.n_period),
            amin2, amin2 * END_FRACTION**2, float(n_block),
            settings.decay_ratio ** (2.0 / self.n_period)])  # peak-hold release per sample: decay² per T
        if floor is not None:
            if not (math.isfinite(floor) and floor > 0):
                raise UserInputError(f"starting floor {floor!r}", field="floor", allowed="a finite mean square > 0")
            self.floor_ring[:] = floor / self.bias[n_blocks]
            self.state[_FCOUNT] = n_blocks
            self.state[_FLOOR] = floor
            self.state[_M] = floor
        self.t_start = float(t0)
        self.t = float(t0)
        self.max_zones = max_zones
        self._buffer = np.zeros((max_zones, _FIELDS))
        self.zones: list[Zone] = []

    @property
    def floor(self) -> float:
        """The current noise floor as an amplitude (signal's unit)."""
        return math.sqrt(2.0 * self.state[_FLOOR])

    def _zone(self, row) -> Zone:
        start, end, confk, cycles, peak, mean, fconf = row
        return Zone(self.channel, float(self.t_start + start / self.fs), float(self.t_start + end / self.fs),
                    frequency_hz=float(cycles * self.fs), amplitude=math.sqrt(2.0 * peak),
                    confirmed_at=float(self.t_start + confk / self.fs), mean=float(mean), floor=math.sqrt(2.0 * fconf))

    def process(self, x) -> list[Zone]:
        """Feed samples (uniformly spaced, continuing the previous call); returns zones closed in them."""
        x = np.ascontiguousarray(x, dtype=float)
        n = detector_kernel(x, self.sos, self.zi, self.state, self.z, self.ring, self.floor_ring, self.bias, self.params,
                    self._buffer, self.max_zones)
        self.t = self.t_start + self.state[_K] / self.fs
        new = [self._zone(self._buffer[j]) for j in range(min(n, self.max_zones))]
        self.zones.extend(new)
        return new

    def update(self, sample: float) -> list[Zone]:
        """One sample (the control-loop form)."""
        return self.process(np.array([sample]))

    @property
    def in_zone(self) -> bool:
        """Whether a confirmed zone is open now (what a controller acts on)."""
        return self.state[_MODE] == 2.0

    def finish(self) -> list[Zone]:
        """Close a zone still open at the end of the data (end = the last sample's time)."""
        st = self.state
        if st[_MODE] != 2.0:
            return []
        cycles = st[_CROSS] / (st[_LAST] - st[_FIRST]) if st[_CROSS] > 0 else 0.0
        mean = st[_SUMX] / st[_NX] if st[_NX] > 0 else math.nan
        zone = self._zone((st[_START], st[_K] - 1.0, st[_CONFK], cycles, st[_PEAK], mean, st[_FCONF]))
        self.zones.append(zone)
        st[_MODE] = 0.0
        return [zone]


def detect(x, fs: float, *, t0: float = 0.0, channel: str = "", settings: DetectorSettings = DetectorSettings(),
           floor: float | None = None) -> list[Zone]:
    """Offline detection: the streaming kernel over the whole record, open zones closed at the end.

    The floor starts at ``floor`` (a mean square) or, by default, at :func:`spectral_floor` of ``x``
    (learnt from the first block where that cannot resolve the band).
    """
    x = np.asarray(x, float)
    name = channel or "signal"
    if x.ndim != 1 or x.size < 4 or not np.all(np.isfinite(x)):
        raise UserInputError(f"{name}: needs finite samples", allowed="at least 4 finite samples")
    if np.ptp(x) == 0:
        raise UserInputError(f"{name}: constant signal, nothing to detect", allowed="a signal that varies")
    settings.check(fs)
    if x.size < 2 * max(2, int(round(fs / settings.band[0]))):
        raise UserInputError(f"{name}: {x.size} samples hold fewer than two periods of the band's low edge",
                             allowed=f"a record longer than {2 / settings.band[0]:g} s")
    det = StreamingDetector(fs, settings, channel, t0, floor=spectral_floor(x, fs, settings) if floor is None else floor)
    # (spectral_floor may say None: the floor is then learnt from the first block)
    det.process(x)
    det.finish()
    return [with_nature(z, x, fs, t0, settings.band) for z in det.zones]


def with_nature(zone: Zone, x: np.ndarray, fs: float, t0: float, band: tuple[float, float]) -> Zone:
    """``zone`` with its nature judged from the samples ``x`` (uniform at ``fs`` from ``t0``) it covers, at the
    zone's frequency (the band's centre when the zone counted no crossing)."""
    a = max(0, int(round((zone.start - t0) * fs)))
    b = min(x.size, int(round((zone.end - t0) * fs)) + 1)
    f = zone.frequency_hz if band[0] / 2 < zone.frequency_hz < fs / 2 else math.sqrt(band[0] * band[1])
    verdict = classify(x, fs, f, start=a, end=max(b, a + 1))
    return replace(zone, nature=verdict.nature, nature_evidence=verdict.evidence)
