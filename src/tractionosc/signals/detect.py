"""Onset detection of auto-oscillation zones, streaming and offline (SPEC §7).

One numba kernel processes samples one by one with a fixed-size state (so it runs inside a control
loop, or over a whole file chunk by chunk, with constant memory):

1. band-pass: 2nd-order Butterworth band-pass (4th-order response) as two biquads, ``band`` in Hz;
2. envelope: amplitude a(t) = √(2·m(t)), m an exponential mean of the band-passed square with the
   time constant of one period at the band centre;
3. noise floor: a slow exponential mean of the same square (``baseline`` seconds, by default 50
   periods of the band's low edge), frozen while a candidate or zone is open, seeded by the first
   ``baseline`` seconds; each update is clipped at 4× the floor so that an onset cannot lift it (an
   oscillation growing more slowly than the baseline still becomes the new floor);
4. candidate: a rises above ``low`` × floor — its time is the estimated **start**;
5. confirmation: a stays above ``threshold`` × floor, and does not decay: a(t) ≥ ``decay_ratio`` ×
   a(t − T) (T one period at the band's low edge, held in a ring buffer; counted only once t − T lies
   inside the candidate), for ``periods`` periods at the band centre in a row — a decaying transient
   such as a wheel's response to a bump (which loses far more than 15 % per T) never confirms; the
   time is **confirmed_at**;
6. end: a falls below ``low`` × floor for one period.

While a zone is open the kernel counts up-crossings of the band-passed signal (frequency) and keeps
the peak envelope (amplitude, in the signal's unit). Offline detection is the same kernel over the
whole record, so offline and streaming give identical zones.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numba as nb
import numpy as np
from scipy import signal

from ..errors import UserInputError


@dataclass(frozen=True)
class DetectorSettings:
    band: tuple[float, float] = (3.0, 12.0)
    threshold: float = 6.0
    low: float = 2.5
    decay_ratio: float = 0.85
    periods: float = 1.5
    baseline: float | None = None  # s; default 50 periods of the band's low edge

    @property
    def baseline_seconds(self) -> float:
        return self.baseline if self.baseline is not None else 50.0 / self.band[0]

    def check(self, fs: float) -> None:
        lo, hi = self.band
        if not (0 < lo < hi < fs / 2):
            raise UserInputError(f"band {lo:g}–{hi:g} Hz", field="--band",
                                 allowed=f"0 < LOW < HIGH < Nyquist ({fs / 2:g} Hz)")
        if not self.threshold > self.low > 1:
            raise UserInputError("need threshold > low > 1", field="--threshold")
        if not 0 < self.decay_ratio <= 1 or not self.periods > 0 or not self.baseline_seconds > 0:
            raise UserInputError("decay_ratio in (0, 1], periods > 0, baseline > 0", field="detector")


@dataclass(frozen=True)
class Zone:
    channel: str
    start: float
    end: float
    frequency_hz: float
    amplitude: float
    confirmed_at: float

    def to_dict(self) -> dict:
        return asdict(self)


N_STATE = 16
_FIELDS = 6  # start, end, confirmed, frequency, amplitude, (reserved)


@nb.njit(cache=True)
def _kernel(x, t0, fs, sos, state, z1, ring, alpha_env, alpha_base, n_seed, thr, low, decay, n_conf, n_period,
            n_end, zones, max_zones):
    """Process samples x; ``state``/``z1``/``ring`` persist between calls. Returns the number of zones written."""
    # state: 0 m, 1 baseline, 2 seeded count, 3 mode (0 idle, 1 candidate, 2 zone), 4 start time,
    # 5 confirm count, 6 below count, 7 peak amp, 8 up-crossings, 9 first crossing time, 10 last crossing time,
    # 11 previous band sample, 12 ring index, 13 sample counter, 14 confirmed time, 15 ring filled
    nz = 0
    dt = 1.0 / fs
    for i in range(x.shape[0]):
        k = state[13]
        t = t0 + k * dt  # from the global sample index: chunking cannot change a time
        # band-pass: cascaded biquads, direct form II transposed
        v = x[i]
        for s in range(sos.shape[0]):
            b0, b1, b2, a1, a2 = sos[s, 0], sos[s, 1], sos[s, 2], sos[s, 4], sos[s, 5]
            y = b0 * v + z1[s, 0]
            z1[s, 0] = b1 * v - a1 * y + z1[s, 1]
            z1[s, 1] = b2 * v - a2 * y
            v = y
        m = state[0] + alpha_env * (v * v - state[0])
        state[0] = m
        amp = math.sqrt(2.0 * m)
        # ring buffer: the envelope one period ago
        ri = int(state[12])
        past = ring[ri]
        ring[ri] = amp
        state[12] = (ri + 1) % n_period
        if ri + 1 >= n_period:
            state[15] = 1.0
        mode = state[3]
        if state[2] < n_seed:
            # seeding the noise floor: plain mean of the square
            state[1] += (v * v - state[1]) / (state[2] + 1.0)
            state[2] += 1.0
            state[11] = v
            state[13] = k + 1
            continue
        floor = math.sqrt(2.0 * max(state[1], 1e-300))
        if mode == 0.0:
            # clipped at 4× the floor, so that an onset cannot lift the floor it is measured against
            state[1] += alpha_base * (min(v * v, 4.0 * state[1]) - state[1])
            if amp > low * floor:
                state[3] = 1.0
                state[4] = t
                state[5] = 0.0
                state[7] = amp
                state[8] = 0.0
                state[9] = -1.0
        else:
            if amp > state[7]:
                state[7] = amp
            # up-crossings for the frequency
            if state[11] < 0.0 <= v:
                if state[9] < 0.0:
                    state[9] = t
                else:
                    state[8] += 1.0
                    state[10] = t
            if mode == 1.0:
                # the decay test only counts once the envelope one period ago lies inside the candidate,
                # otherwise every onset (also a bump's) looks like growth
                mature = (t - state[4]) >= n_period * dt
                sustained = mature and amp > thr * floor and amp >= decay * past
                if sustained:
                    state[5] += 1.0
                    if state[5] >= n_conf:
                        state[3] = 2.0
                        state[14] = t
                elif amp < low * floor:
                    state[3] = 0.0  # a transient: back to idle, nothing reported
                elif mature and amp < decay * past:
                    state[5] = 0.0  # decaying: restart the count
            if state[3] == 2.0:
                if amp < low * floor:
                    state[6] += 1.0
                    if state[6] >= n_end:
                        if nz < max_zones:
                            zones[nz, 0] = state[4]
                            zones[nz, 1] = t - n_end * dt
                            zones[nz, 2] = state[14]
                            zones[nz, 3] = state[8] / (state[10] - state[9]) if state[8] > 0 else 0.0
                            zones[nz, 4] = state[7]
                        nz += 1
                        state[3] = 0.0
                        state[6] = 0.0
                else:
                    state[6] = 0.0
        state[11] = v
        state[13] = k + 1
    return nz


class StreamingDetector:
    """Sample-by-sample (or chunk-by-chunk) detector with constant memory; see module docstring."""

    def __init__(self, fs: float, settings: DetectorSettings = DetectorSettings(), channel: str = "",
                 t0: float = 0.0, max_zones: int = 10_000) -> None:
        settings.check(fs)
        self.fs = float(fs)
        self.settings = settings
        self.channel = channel
        lo, hi = settings.band
        self.sos = np.ascontiguousarray(signal.butter(2, [lo, hi], btype="bandpass", fs=fs, output="sos"), float)
        self.state = np.zeros(N_STATE)
        self.z1 = np.zeros((self.sos.shape[0], 2))
        centre = math.sqrt(lo * hi)
        self.alpha_env = 1.0 - math.exp(-centre / fs)  # time constant: one period at the band centre
        self.alpha_base = 1.0 - math.exp(-1.0 / (settings.baseline_seconds * fs))
        self.n_seed = float(max(1, int(settings.baseline_seconds * fs)))
        self.n_period = max(2, int(round(fs / lo)))
        self.ring = np.zeros(self.n_period)
        self.n_conf = float(max(1, int(round(settings.periods * fs / centre))))
        self.n_end = float(self.n_period)
        self.t_start = float(t0)
        self.t = float(t0)
        self.max_zones = max_zones
        self._buffer = np.zeros((max_zones, _FIELDS))
        self.zones: list[Zone] = []

    def process(self, x) -> list[Zone]:
        """Feed samples (uniformly spaced, continuing the previous call); returns zones closed in them."""
        x = np.ascontiguousarray(x, dtype=float)
        n = _kernel(x, self.t_start, self.fs, self.sos, self.state, self.z1, self.ring, self.alpha_env, self.alpha_base,
                    self.n_seed, self.settings.threshold, self.settings.low, self.settings.decay_ratio, self.n_conf,
                    float(self.n_period), self.n_end, self._buffer, self.max_zones)
        self.t = self.t_start + self.state[13] / self.fs
        new = [Zone(self.channel, *map(float, (self._buffer[j, 0], self._buffer[j, 1])),
                    frequency_hz=float(self._buffer[j, 3]), amplitude=float(self._buffer[j, 4]),
                    confirmed_at=float(self._buffer[j, 2])) for j in range(min(n, self.max_zones))]
        self.zones.extend(new)
        return new

    def update(self, sample: float) -> list[Zone]:
        """One sample (the control-loop form)."""
        return self.process(np.array([sample]))

    def finish(self) -> list[Zone]:
        """Close a zone still open at the end of the data (end = the last sample's time)."""
        if self.state[3] == 2.0:
            zone = Zone(self.channel, float(self.state[4]), self.t - 1.0 / self.fs,
                        float(self.state[8] / (self.state[10] - self.state[9])) if self.state[8] > 0 else 0.0,
                        float(self.state[7]), float(self.state[14]))
            self.zones.append(zone)
            self.state[3] = 0.0
            return [zone]
        return []


def detect(x, fs: float, *, t0: float = 0.0, channel: str = "", settings: DetectorSettings = DetectorSettings()) -> list[Zone]:
    """Offline detection: the streaming kernel over the whole record, open zones closed at the end."""
    x = np.asarray(x, float)
    if x.size < 4 or not np.all(np.isfinite(x)):
        raise UserInputError(f"{channel or 'signal'}: needs finite samples", allowed="at least 4 finite samples")
    if np.ptp(x) == 0:
        raise UserInputError(f"{channel or 'signal'}: constant signal, nothing to detect", allowed="a signal that varies")
    det = StreamingDetector(fs, settings, channel, t0)
    det.process(x)
    det.finish()
    return det.zones
