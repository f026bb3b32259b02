"""Active damping of the drive line (issue 11): a torque correction of each motor from a measured speed.

On the control unit's clock (:mod:`.ecu`), per motor ``j`` on wheel ``w``, the correction at the wheel is ::

    ΔT_w = −clip(K · s, ±T_max),        applied at the rotor as ΔT_w / i   (``torque_offset`` of the motor)

with ``s`` the signal chosen (``active_damping.signal``):

* ``speed_difference`` (default): ``s = ω̂_m / i − ω_w``, the rotor speed over the ratio minus the wheel-speed
  sensor — the drive line's twist rate. The correction is a virtual damper across the shaft: it takes energy
  out of the rotor-against-wheel motion that the falling friction characteristic feeds (the self-excited
  modes sit where the wheel swings against the rotor on the tyre's longitudinal compliance, 6–12 Hz), and it
  is zero in any steady state (a constant twist has no rate), so it takes nothing from the driver's torque on
  average. Both sensors exist on an electric bus (resolver, ABS ring).
* ``wheel_speed``: ``s = BP(ω_w)``, the wheel-speed sensor through a second-order band-pass
  ``[band_low, band_high]`` (zero at d.c., so an accelerating wheel gives no correction): a damper from the
  wheel to the road's frame (skyhook). It acts through the shaft, so its phase at the wheel includes the drive
  line's and its sensor is not collocated with the motor.

``docs/validation-suppression.md`` compares the two on the shipped scenarios. The correction passes through
the powertrain's envelope like any request (a motor at its torque limit cannot add more). The held correction
(at the rotor, N·m) is the state ``ad_torque_<motor>``.

**Rotor-inertia decoupling** (``inertia_compensation``, issue 25): the road drives the wheel's speed through the
tyre; the rotor, of inertia ``J_r`` behind the ratio ``i``, follows it only through the shaft, which then carries
``T_shaft ≈ i (T_m − J_r i ω̇_w)`` — the forced part of the torque oscillation. Adding, at the rotor, ::

    ΔT_ff = g(κ̂) · clip(k · J_r · i · d/dt BP(ω_w), ±T_ff,max / i)      (k = feedforward_share)

(the wheel-speed sensor band-passed to ``[feedforward_low, feedforward_high]`` — a second-order Butterworth at
the unit's rate — and differentiated by the backward difference over a tick) makes the rotor accelerate with the
wheel, so the shaft's torque stays what the driver asked. It needs the motor's torque headroom: at the envelope
its positive half is clipped (the part-pedal scenarios are where it has room). And it needs the tyre to hold
the wheel: a wheel without its rotor's inertia at the friction limit is unstable (measured: ``tcs-slip`` with the
PI slip controller regulating on snow, least drive-line ζ −0.14 with full compensation, +0.23 without), so the
gate ``g`` passes it in full while the wheel sensor's slip ``κ̂`` (:func:`.ecu.yaw_corrected_slip`: against the
speed estimate moved to the wheel by the yaw rate, or a turn's geometry would read as slip) stays below
``feedforward_slip`` and fades it to none at twice that.
"""

from __future__ import annotations

import numba as nb
import numpy as np
from scipy import signal as sps

from ...params.schema import ActiveDamping
from ..layout import TORQUE_OFFSET, M, S, named_indices, motor_row, motor_wheel, n_motors, signal
from . import ecu

NAME = "active_damping"
ROLE = "optional"
SECTION = "active_damping"
Settings = ActiveDamping
SAMPLED = True
STATES = (("ad_torque", "motor", "N*m", "active damping's torque correction at the rotor, held between ticks"),)
OUTPUTS = (("active_damping_torque", "motor", "N*m", "active damping's torque correction at the rotor"),)

SIGNALS = {"speed_difference": 0, "wheel_speed": 1}
Q = named_indices("ActiveDampingParameters", (("SIGNAL", 1), ("GAIN", 1), ("MAX", 1), ("SOS", 6), ("ZI", 2),
                                               ("FF_ON", 1), ("FF_MAX", 1), ("FF_RATE", 1), ("FF_SHARE", 1), ("FF_SLIP", 1), ("FF_SOS", 6),
                                               ("FF_ZI", 2)))
# memory of one motor: the band-pass's two states, whether it has started, the FIFO of pending corrections, the
# inertia compensation's band-pass states and its last output (for the difference)
W_FILTER, W_STARTED, W_PENDING = 0, 2, 3
W_FF = W_PENDING + ecu.MAX_DELAY
W_FF_LAST = W_FF + 2
W_STRIDE = W_FF_LAST + 1


def parameter_block(settings: ActiveDamping, ctx) -> np.ndarray:
    """Signal, gain and limit (at the wheel), and the band-pass at the control unit's rate."""
    from ...errors import UserInputError

    rate = ctx.params.ecu.sample_rate
    lo, hi = settings.band_low, settings.band_high
    if not lo < hi < rate / 2:
        raise UserInputError(f"band {lo:g}–{hi:g} Hz",
                             field="active_damping.band_high" if hi >= rate / 2 else "active_damping.band_low",
                             allowed=f"band_low < band_high < half the control unit's rate ({rate / 2:g} Hz)")
    q = np.zeros(Q.SIZE)
    q[Q.SIGNAL], q[Q.GAIN], q[Q.MAX] = SIGNALS[settings.signal], settings.gain, settings.max_torque
    sos = sps.butter(1, [lo, hi], btype="bandpass", fs=rate, output="sos")
    q[Q.SOS:Q.SOS + 6] = sos[0]
    q[Q.ZI:Q.ZI + 2] = sps.sosfilt_zi(sos)[0]
    if settings.inertia_compensation:
        lo, hi = settings.feedforward_low, settings.feedforward_high
        if not lo < hi < rate / 2:
            raise UserInputError(f"band {lo:g}–{hi:g} Hz", field="active_damping.feedforward_high" if hi >= rate / 2
                                 else "active_damping.feedforward_low",
                                 allowed=f"feedforward_low < feedforward_high < half the control unit's rate "
                                         f"({rate / 2:g} Hz)")
        ff = sps.butter(1, [lo, hi], btype="bandpass", fs=rate, output="sos")
        q[Q.FF_ON], q[Q.FF_MAX], q[Q.FF_RATE] = 1.0, settings.feedforward_max, rate
        q[Q.FF_SHARE], q[Q.FF_SLIP] = settings.feedforward_share, settings.feedforward_slip
        q[Q.FF_SOS:Q.FF_SOS + 6] = ff[0]
        q[Q.FF_ZI:Q.FF_ZI + 2] = sps.sosfilt_zi(ff)[0]
    return q


#: Entries of the parameter block that scale the loop (:func:`tractionosc.bus.modes.gain_margin`).
GAINS = ("GAIN",)
#: Its amplitude limits, lifted in the small-signal linearisation.
LIMITS = ("MAX", "FF_MAX")


def linear_memory(settings: ActiveDamping, ctx) -> np.ndarray:
    """The band-pass states and the pending corrections are dynamics; the started flag is logic."""
    return ecu.dynamic_mask(W_STRIDE, (W_STARTED,), ctx.layout.n_motors)


def memory(settings: ActiveDamping, ctx) -> np.ndarray:
    """Per motor: the band-pass (not started), no pending correction."""
    return np.zeros(W_STRIDE * ctx.layout.n_motors)


@nb.njit(cache=False, inline='always')
def sample(t, y, p, c, x, w, m):
    """One tick: each motor's correction from its signal, published after the unit's delay."""
    for j in range(n_motors(p)):
        q = m + W_STRIDE * j
        wheel = y[S.OMEGA + motor_wheel(p, j)]
        raw = ecu.rotor_speed_at_wheel(p, y, j) - wheel if p[c + Q.SIGNAL] == 0.0 else wheel
        if w[q + W_STARTED] == 0.0:  # the filter in its steady state for the first reading: no start-up ring
            w[q + W_FILTER] = p[c + Q.ZI] * raw
            w[q + W_FILTER + 1] = p[c + Q.ZI + 1] * raw
            w[q + W_STARTED] = 1.0
        s = ecu.biquad(p[c + Q.SOS], p[c + Q.SOS + 1], p[c + Q.SOS + 2], p[c + Q.SOS + 4], p[c + Q.SOS + 5],
                       raw, w, q + W_FILTER)
        limit = p[c + Q.MAX]
        at_wheel = -min(limit, max(-limit, p[c + Q.GAIN] * s))
        row = motor_row(p, j)
        ratio = p[row + M.RATIO]
        at_rotor = at_wheel / ratio
        if p[c + Q.FF_ON] > 0.5:
            if w[q + W_STARTED] == 1.0:  # the first reading starts the filter in its steady state
                w[q + W_FF] = p[c + Q.FF_ZI] * wheel
                w[q + W_FF + 1] = p[c + Q.FF_ZI + 1] * wheel
                w[q + W_FF_LAST] = 0.0
                w[q + W_STARTED] = 2.0
            f = ecu.biquad(p[c + Q.FF_SOS], p[c + Q.FF_SOS + 1], p[c + Q.FF_SOS + 2], p[c + Q.FF_SOS + 4],
                           p[c + Q.FF_SOS + 5], wheel, w, q + W_FF)
            accel = (f - w[q + W_FF_LAST]) * p[c + Q.FF_RATE]
            w[q + W_FF_LAST] = f
            ff_limit = p[c + Q.FF_MAX] / ratio
            slip0 = p[c + Q.FF_SLIP]
            gate = min(1.0, max(0.0, (2.0 * slip0 - abs(ecu.yaw_corrected_slip(p, y, motor_wheel(p, j)))) / slip0))
            at_rotor += gate * min(ff_limit, max(-ff_limit, p[c + Q.FF_SHARE] * p[row + M.J_ROTOR] * ratio * accel))
        ecu.publish(p, y, x + j, w, q + W_PENDING, at_rotor)


@nb.njit(cache=False, inline='always')
def control(t, y, p, c, x, o, u, dy, out):
    """The held corrections added to the motors' torque requests."""
    for j in range(n_motors(p)):
        dy[x + j] = 0.0
        k = signal(p, TORQUE_OFFSET, j)
        u[k] += y[x + j]
        out[o + j] = y[x + j]
