"""Slip traction control (SPEC §6, issue 11): a PI slip controller on the control unit, or the paper-era cut.

``method = "pi"`` (the default), on the control unit's clock (:mod:`.ecu`). Per motor ``j``, at each tick, from
what the unit measures — the rotor speed over the ratio ``ω̂`` (collocated with the torque the motor makes) and
the vehicle-speed estimate ``v̂`` — the slip ``κ̂ = (ω̂ r_e − v̂)/max(|v̂|, v_low)``. The controller engages
when the slip from the wheel's own speed sensor exceeds ``slip_threshold`` (not from the rotor: while the shaft
winds up at a launch the rotor leads the wheel, 0.14 against a true 0.03 on dry asphalt) (a spinning wheel: 0.12, beyond the slip a dry road needs for the motors'
full torque, so on a gripping road it never acts and the other scenarios' figures stay as they are) and then
regulates the slip to the target ``κ*`` (0.04: at the force peak of the tyre file on snow, κ ≈ 0.03, where the
curve is flat; on dry asphalt the peak is at κ ≈ 0.15 — ``tractionosc rig wheel-drum --slip K``); with the excess
``e = κ̂ − κ*`` the fraction of the motoring torque cut is ::

    c = clip(I + k_p e, 0, 1),     I ← clip(I + k_i e T_s, 0, 1)   (integrated only while c is not saturated
                                                                     in the direction e pushes: anti-windup)

and it hands back (disengages) when both ``c`` and ``I`` are back at 0; a spinning wheel is brought to
``κ*`` with no steady error (the integral finds the torque the road transmits) instead of being cut and
released around a threshold. Why PI on slip, measured at the rotor: the static map below has no state and
feeds the rotor's speed back as a torque cut only above the threshold, a switching feedback that cannot bring
the rotor's inertia to rest at the slip of maximum force — it limit-cycles at ~1 Hz (measured: 0.3–3 Hz wheel
torque amplitude 2.6 kN·m in ``tcs-slip``); the integral settles at the transmissible torque, the proportional
part damps the wheel's spin mode, and sensing at the rotor (not the ABS sensor behind the shaft) keeps the drive
line's torsion mode out of the loop's phase (collocated sensor and actuator). The held cut is the state
``tcs_cut_<motor>`` (rate zero; 0 at rest), the motor's traction factor is ``1 − c``.

``method = "threshold"``: the paper-era map, continuous with ideal sensors (the wheel's own speed): above
``κ_th`` the traction factor is ``max(0, 1 − gain · (κ − κ_th))`` (Klimov 2023 Fig. 30).
"""

from __future__ import annotations

import numba as nb
import numpy as np

from ...params.schema import TractionControl
from ..layout import TRACTION_FACTOR, P, named_indices, motor_wheel, n_motors, signal
from . import ecu

NAME = "traction_control"
ROLE = "optional"
SECTION = "traction_control"
Settings = TractionControl
SAMPLED = True
STATES = (("tcs_cut", "motor", "1", "fraction of the motoring torque the traction control cuts, held between ticks"),)
OUTPUTS = (("tcs_factor", "motor", "1", "fraction of the motoring torque the traction control lets through"),
           ("tcs_measured_slip", "motor", "1", "slip the control unit measures (rotor speed over the ratio against "
                                               "the vehicle-speed estimate)"))

Q = named_indices("TractionControlParameters", (("METHOD", 1), ("THRESHOLD", 1), ("GAIN", 1), ("TARGET", 1), ("KP", 1),
                                         ("KI", 1)))
METHODS = {"pi": 0, "threshold": 1}
# memory of one motor: the integral, then the FIFO of pending cuts
W_INTEGRAL, W_ACTIVE, W_PENDING, W_STRIDE = 0, 1, 2, 2 + ecu.MAX_DELAY


def parameter_block(settings: TractionControl, ctx) -> np.ndarray:
    """Method, the threshold map's threshold and gain, the PI's target and gains."""
    q = np.zeros(Q.SIZE)
    q[Q.METHOD] = METHODS[settings.method]
    q[Q.THRESHOLD], q[Q.GAIN] = settings.slip_threshold, settings.gain
    q[Q.TARGET], q[Q.KP], q[Q.KI] = settings.target_slip, settings.kp, settings.ki
    return q


def ticks(settings: TractionControl) -> bool:
    """The PI method runs on the control unit's clock; the threshold map is continuous."""
    return settings.method == "pi"


#: Entries of the parameter block that scale the loop (:func:`tractionosc.bus.modes.gain_margin`).
GAINS = ("KP", "KI")


def linear_memory(settings: TractionControl, ctx) -> np.ndarray:
    """The integral and the pending cuts are dynamics; the engaged flag is logic."""
    return ecu.dynamic_mask(W_STRIDE, (W_ACTIVE,), ctx.layout.n_motors)


def memory(settings: TractionControl, ctx) -> np.ndarray:
    """Per motor: the integral (0: no cut), not regulating, no pending cut."""
    return np.zeros(W_STRIDE * ctx.layout.n_motors)


@nb.njit(cache=False, inline='always')
def measured_slip(p, y, j):
    """The slip of motor ``j``'s wheel as the control unit measures it (see module docstring)."""
    v_ref = ecu.vehicle_speed_estimate(p, y)
    return (ecu.rotor_speed_at_wheel(p, y, j) * p[P.R_ROLL] - v_ref) / max(abs(v_ref), p[P.V_LOW])


sensor_slip = ecu.sensor_slip  # the wheel sensor's slip (the active damping's decoupling reads it too)


@nb.njit(cache=False, inline='always')
def threshold_factor(p, c, y, w):
    """The threshold map's fraction of the motoring torque let through at wheel ``w``."""
    excess = sensor_slip(p, y, w) - p[c + Q.THRESHOLD]
    if excess <= 0.0:
        return 1.0
    return max(0.0, 1.0 - p[c + Q.GAIN] * excess)


@nb.njit(cache=False, inline='always')
def sample(t, y, p, c, x, w, m):
    """One tick of the PI slip controller for every motor."""
    if p[c + Q.METHOD] != 0.0:
        return
    dt = p[P.ECU_DT]
    for j in range(n_motors(p)):
        q = m + W_STRIDE * j
        kappa = measured_slip(p, y, j)
        if w[q + W_ACTIVE] == 0.0 and sensor_slip(p, y, motor_wheel(p, j)) > p[c + Q.THRESHOLD]:
            w[q + W_ACTIVE] = 1.0  # the wheel spins: regulate from now on
        cut = 0.0
        if w[q + W_ACTIVE] != 0.0:
            e = kappa - p[c + Q.TARGET]
            integral = w[q + W_INTEGRAL]
            raw = integral + p[c + Q.KP] * e
            cut = min(1.0, max(0.0, raw))
            if not ((raw >= 1.0 and e > 0.0) or (raw <= 0.0 and e < 0.0)):
                integral = min(1.0, max(0.0, integral + p[c + Q.KI] * e * dt))
            w[q + W_INTEGRAL] = integral
            if cut <= 0.0 and integral <= 0.0:
                w[q + W_ACTIVE] = 0.0  # the road transmits what the driver asks: hand back
        ecu.publish(p, y, x + j, w, q + W_PENDING, cut)


@nb.njit(cache=False, inline='always')
def control(t, y, p, c, x, o, u, dy, out):
    """Each motor's traction factor times the let-through fraction (held cut, or the threshold map)."""
    n = n_motors(p)
    for j in range(n):
        if p[c + Q.METHOD] == 0.0:
            f = 1.0 - y[x + j]
        else:
            f = threshold_factor(p, c, y, motor_wheel(p, j))
        dy[x + j] = 0.0
        k = signal(p, TRACTION_FACTOR, j)
        u[k] = u[k] * f
        out[o + j] = f
        out[o + n + j] = measured_slip(p, y, j)
