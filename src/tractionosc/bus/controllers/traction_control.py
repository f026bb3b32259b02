"""Slip-based traction control (SPEC §6): the motoring torque of a spinning wheel is cut.

Slip of the wheel each motor drives against a reference speed, ``κ = (ω r_e − v_ref)/max(|v_ref|, v_low)``;
above the threshold ``κ_th`` the motor's traction factor is multiplied by ``max(0, 1 − gain · (κ − κ_th))``
(no states: a static map, which is why it limit-cycles, Klimov 2023 Fig. 30 and issue 11). The reference is
the mean of the undriven wheels' ``ω r_e`` (the paper's bus: the front wheels); when every wheel is driven
there is no such wheel and the reference is the body's longitudinal speed, an ideal vehicle-speed estimate (a
real controller fuses wheel speeds and acceleration for it). Writes ``traction_factor`` of each motor.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from ...params.schema import TractionControl
from ..layout import TRACTION_FACTOR, P, S, _enum, motor_wheel, n_motors, signal

NAME = "traction_control"
ROLE = "optional"
SECTION = "traction_control"
Settings = TractionControl
STATES = ()
OUTPUTS = (("tcs_factor", "motor", "1", "fraction of the motoring torque the traction control lets through"),)

Q = _enum("TractionControlParameters", (("THRESHOLD", 1), ("GAIN", 1)))


def parameter_block(settings: TractionControl, ctx) -> np.ndarray:
    """Threshold and gain."""
    q = np.zeros(Q.SIZE)
    q[Q.THRESHOLD], q[Q.GAIN] = settings.slip_threshold, settings.gain
    return q


@nb.njit(cache=False)
def reference_speed(p, y):
    """The reference the slip is measured against (m/s): the undriven wheels' mean ``ω r_e``, else ``vx``."""
    v_ref = 0.0
    n_free = 0
    for k in range(4):
        if p[P.DRIVEN + k] < 0.5:
            v_ref += y[S.OMEGA + k]
            n_free += 1
    return p[P.R_ROLL] * v_ref / n_free if n_free > 0 else y[S.VX]


@nb.njit(cache=False)
def factor(p, c, y, w):
    """Fraction of the motoring torque let through at wheel ``w``."""
    v_ref = reference_speed(p, y)
    kappa = (y[S.OMEGA + w] * p[P.R_ROLL] - v_ref) / max(abs(v_ref), p[P.V_LOW])
    excess = kappa - p[c + Q.THRESHOLD]
    if excess <= 0.0:
        return 1.0
    return max(0.0, 1.0 - p[c + Q.GAIN] * excess)


@nb.njit(cache=False)
def control(t, y, p, c, x, o, u, dy, out):
    """Each motor's traction factor times the factor of its wheel's slip."""
    for j in range(n_motors(p)):
        f = factor(p, c, y, motor_wheel(p, j))
        k = signal(p, TRACTION_FACTOR, j)
        u[k] = u[k] * f
        out[o + j] = f
