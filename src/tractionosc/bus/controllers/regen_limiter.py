"""Regeneration limited at the onset of an oscillation (issue 11; the paper's recommendation for intensive braking).

On the control unit's clock (:mod:`.ecu`), per motor: the streaming onset detector of :mod:`tractionosc.signals.detect`
— the same numba kernel and settings type as ``tractionosc detect``, one sample per tick — runs on the speed
the inverter measures, the rotor speed over the ratio (rad/s at the wheel; the motor's torque is what the
limiter changes, so it is not the signal to watch). Its band is ``[band_low, band_high]``, a zone confirms at
``min_amplitude`` and at six times the noise floor, and the floor starts at ``noise_floor`` (a quiet road's
level: the detector can act from the first tick, not only after learning a floor for a block).

While the motor regenerates (measured: phase current against rotor speed) and a zone is open, the fraction
``r`` of the regenerative torque let through falls at ``ramp_down`` per second to ``floor_factor``; when the
zone ends it is restored at ``ramp_up`` per second — up to ``backoff`` × the fraction at which the zone was
confirmed, the limit learnt (restoring all of it would bring the oscillation back: the road has not changed).
The torque taken from regeneration goes to the wheel's friction brake (:mod:`.powertrain`), so the bus
brakes as the driver asks. The held cut ``1 − r`` is the state ``regen_cut_<motor>``; the outputs are ``r`` and
whether a zone is open.
"""

from __future__ import annotations

from functools import lru_cache

import numba as nb
import numpy as np

from ...params.schema import RegenLimiter
from ...signals import detect
from ..layout import REGEN_FACTOR, P, named_indices, n_motors, rotor, signal, torque
from . import ecu

NAME = "regen_limiter"
ROLE = "optional"
SECTION = "regen_limiter"
Settings = RegenLimiter
SAMPLED = True
STATES = (("regen_cut", "motor", "1", "fraction of the regenerative torque the limiter cuts, held between ticks"),
          ("regen_zone", "motor", "1", "1 while the limiter's detector has an oscillation zone open"))
OUTPUTS = (("regen_limit_factor", "motor", "1", "fraction of the regenerative torque the limiter lets through"),
           ("regen_limit_zone", "motor", "1", "1 while the limiter's detector has an oscillation zone open"))

#: The detector's relative confirmation level (× the floor's amplitude), as ``tractionosc detect``'s default.
THRESHOLD = 6.0

Q = named_indices("RegenLimiterParameters", (("FLOOR", 1), ("DOWN", 1), ("UP", 1), ("BACKOFF", 1), ("N_PERIOD", 1),
                                      ("N_BLOCKS", 1), ("SOS", 12), ("ZI", 4), ("PAR", 11),
                                      ("BIAS", 0)))
# memory of one motor after its detector block: the factor, the ceiling, the previous zone flag, the FIFO
C_FACTOR, C_CEILING, C_PREVIOUS, C_PENDING = 0, 1, 2, 3
N_CONTROL = 3 + 2 * ecu.MAX_DELAY


def detector_settings(settings: RegenLimiter) -> detect.DetectorSettings:
    """The detector's settings from the limiter's."""
    return detect.DetectorSettings(band=(settings.band_low, settings.band_high), threshold=THRESHOLD,
                                   min_amplitude=settings.min_amplitude)


def _detector(settings: RegenLimiter, ctx) -> detect.StreamingDetector:
    return _fresh_detector(settings, float(ctx.params.ecu.sample_rate))


@lru_cache(maxsize=16)
def _fresh_detector(settings: RegenLimiter, rate: float) -> detect.StreamingDetector:
    """A detector seeded with the floor, never fed: its arrays are the initial ones (only copied from here)."""
    from ...errors import UserInputError

    try:
        return detect.StreamingDetector(rate, detector_settings(settings), floor=settings.noise_floor**2 / 2.0)
    except UserInputError as exc:
        field = "regen_limiter.band_high" if settings.band_high >= rate / 2 else "regen_limiter.band_low"
        raise UserInputError(f"{exc.message} at the control unit's rate {rate:g} Hz", field=field,
                             allowed=exc.allowed) from None


def _sizes(det: detect.StreamingDetector) -> tuple[int, int]:
    return det.n_period, det.floor_ring.size


@nb.njit(cache=False, inline='always')
def detector_size(n_period, n_blocks):
    """Memory of one motor's detector: its state, filter state, envelope ring, floor ring, x, one zone row."""
    return detect.N_STATE + 4 + n_period + n_blocks + 1 + detect._FIELDS


def parameter_block(settings: RegenLimiter, ctx) -> np.ndarray:
    """Ramps and limits, and the detector's filter, bias table and kernel parameters at the unit's rate."""
    det = _detector(settings, ctx)
    n_period, n_blocks = _sizes(det)
    q = np.zeros(Q.SIZE + det.bias.size)
    q[Q.FLOOR], q[Q.DOWN], q[Q.UP], q[Q.BACKOFF] = (settings.floor_factor, settings.ramp_down, settings.ramp_up,
                                                     settings.backoff)
    q[Q.N_PERIOD], q[Q.N_BLOCKS] = n_period, n_blocks
    q[Q.SOS:Q.SOS + 12] = det.sos.ravel()
    q[Q.ZI:Q.ZI + 4] = det.zi.ravel()
    q[Q.PAR:Q.PAR + det.params.size] = det.params
    q[Q.BIAS:] = det.bias
    return q


def memory(settings: RegenLimiter, ctx) -> np.ndarray:
    """Per motor: a fresh detector seeded with the noise floor, the factor 1, the ceiling 1, no zone."""
    det = _detector(settings, ctx)
    n_period, n_blocks = _sizes(det)
    one = np.concatenate([det.state, det.z.ravel(), det.ring, det.floor_ring, np.zeros(1 + detect._FIELDS),
                          [1.0, 1.0, 0.0], np.zeros(2 * ecu.MAX_DELAY)])
    assert one.size == detector_size(n_period, n_blocks) + N_CONTROL
    return np.tile(one, ctx.layout.n_motors)


def linear_memory(settings: RegenLimiter, ctx) -> np.ndarray:
    """Only the pending commands are dynamics: the detector and the ramps are a state machine, held at their
    operating point in a linearisation."""
    det = _detector(settings, ctx)
    size = detector_size(*_sizes(det))
    one = np.zeros(size + N_CONTROL, bool)
    one[size + C_PENDING:] = True
    return np.tile(one, ctx.layout.n_motors)


@nb.njit(cache=False, inline='always')
def sample(t, y, p, c, x, w, m):
    """One tick: feed each motor's detector, ramp its regenerative fraction, publish the cut and the zone flag."""
    n = n_motors(p)
    n_period = int(p[c + Q.N_PERIOD])
    n_blocks = int(p[c + Q.N_BLOCKS])
    size = detector_size(n_period, n_blocks)
    stride = size + N_CONTROL
    sos = p[c + Q.SOS:c + Q.SOS + 12].reshape(2, 6)
    zi = p[c + Q.ZI:c + Q.ZI + 4].reshape(2, 2)
    par = p[c + Q.PAR:c + Q.PAR + 11]
    bias = p[c + Q.BIAS:c + Q.BIAS + n_blocks + 1]
    dt = p[P.ECU_DT]
    for j in range(n):
        a = m + stride * j
        st = w[a:a + detect.N_STATE]
        b = a + detect.N_STATE
        z = w[b:b + 4].reshape(2, 2)
        ring = w[b + 4:b + 4 + n_period]
        fring = w[b + 4 + n_period:b + 4 + n_period + n_blocks]
        xi = b + 4 + n_period + n_blocks
        w[xi] = ecu.rotor_speed_at_wheel(p, y, j)
        zones = w[xi + 1:xi + 1 + detect._FIELDS].reshape(1, detect._FIELDS)
        detect.detector_kernel(w[xi:xi + 1], sos, zi, st, z, ring, fring, bias, par, zones, 1)
        in_zone = st[detect._MODE] == 2.0
        k = a + size
        factor = w[k + C_FACTOR]
        generating = y[torque(p, j)] * y[rotor(p, j)] < 0.0
        if in_zone and generating:
            if w[k + C_PREVIOUS] == 0.0:  # confirmed now: the limit learnt is a share of the fraction it came at
                w[k + C_CEILING] = max(p[c + Q.FLOOR], p[c + Q.BACKOFF] * factor)
                w[k + C_PREVIOUS] = 1.0
            factor = max(p[c + Q.FLOOR], factor - p[c + Q.DOWN] * dt)
        else:
            if not in_zone:
                w[k + C_PREVIOUS] = 0.0
            factor = min(w[k + C_CEILING], factor + p[c + Q.UP] * dt)
        w[k + C_FACTOR] = factor
        ecu.publish(p, y, x + j, w, k + C_PENDING, 1.0 - factor)
        ecu.publish(p, y, x + n + j, w, k + C_PENDING + ecu.MAX_DELAY, 1.0 if in_zone else 0.0)


@nb.njit(cache=False, inline='always')
def control(t, y, p, c, x, o, u, dy, out):
    """Each motor's regeneration factor times the held fraction."""
    n = n_motors(p)
    for j in range(n):
        dy[x + j] = 0.0
        dy[x + n + j] = 0.0
        f = 1.0 - y[x + j]
        k = signal(p, REGEN_FACTOR, j)
        u[k] = u[k] * f
        out[o + j] = f
        out[o + n + j] = y[x + n + j]
