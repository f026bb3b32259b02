"""The powertrain controller: pedals and the other controllers' requests → motor torque and brake commands.

Runs last in the chain. Per motor ``j`` on wheel ``w`` at rotor speed ``ω_m`` (SPEC §6, :mod:`..brakes`,
:mod:`..drive`)::

    T_cmd = pedal · T_max(ω_m) · traction_factor − sgn(ω_m) · T_regen · regen_factor + torque_offset

with ``T_regen`` the motor's share of the regenerative torque the brake blending asks of its wheel
(scenario ``driver.brake_mode``: blended, regen, mechanical), then held inside the motor's envelope (motoring
``|T| ≤ T_max(ω_m)``, generating ``|T| ≤ min(T_regen, P_regen/|ω_m|)``, :func:`..drive.generating_limit`) so
no controller can ask the machine for more than it has. The friction brake command of each wheel is the blending's
remainder plus the regenerative torque a controller held back (``regen_factor < 1``, the regeneration limiter):
the driver's braking is kept whatever share the motors give.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from .. import brakes, drive
from ..layout import (BRAKE_MODES, MOTOR_COMMAND, REGEN_FACTOR, TORQUE_OFFSET, TRACTION_FACTOR, U, M,
                      named_indices, motor_row, motor_wheel, n_motors, rotor, signal)

NAME = "powertrain"
ROLE = "last"
SECTION = None
Settings = None
STATES = ()
OUTPUTS = ()

Q = named_indices("PowertrainParameters", (("BRAKE_MODE", 1),))


def parameter_block(settings, ctx) -> np.ndarray:
    """The brake blending mode of the scenario."""
    q = np.zeros(Q.SIZE)
    q[Q.BRAKE_MODE] = BRAKE_MODES[ctx.scenario.brake_mode]
    return q


@nb.njit(cache=False, inline='always')
def envelope(p, m, command, omega_m):
    """``command`` held inside the motor's envelope at rotor speed ``omega_m`` (motoring or generating)."""
    if command * omega_m >= 0.0:
        limit = drive.traction_limit(p, m, omega_m)
    else:
        limit = drive.generating_limit(p, m, omega_m)
    return min(limit, max(-limit, command))


@nb.njit(cache=False, inline='always')
def control(t, y, p, c, x, o, u, dy, out):
    """Brake blending per wheel, then the torque command of each of the wheel's motors.

    Wheel by wheel, so that nothing is allocated (the chain runs without reference counting, see
    :mod:`..compiled`): the regenerative torque the wheel's motors can give together is summed first, then
    the blending splits the pedal's demand, then each motor takes its share."""
    mode = int(p[c + Q.BRAKE_MODE])
    n_m = n_motors(p)
    pedal = u[U.PEDAL]
    for w in range(4):
        avail_wheel = 0.0  # regenerative torque the wheel's motors can give together, at the wheel
        for j in range(n_m):
            if motor_wheel(p, j) == w:
                avail_wheel += brakes.regen_available(p, motor_row(p, j), y[rotor(p, j)])[1]
        u[U.FRICTION + w], regen_wheel = brakes.demands(p, mode, u[U.BRAKE_PEDAL], w, avail_wheel)
        for j in range(n_m):
            if motor_wheel(p, j) != w:
                continue
            m = motor_row(p, j)
            omega_m = y[rotor(p, j)]
            traction = pedal * drive.traction_limit(p, m, omega_m) * u[signal(p, TRACTION_FACTOR, j)]
            asked = brakes.motor_regen(regen_wheel, brakes.regen_available(p, m, omega_m)[0], avail_wheel)
            regen = asked * u[signal(p, REGEN_FACTOR, j)]
            u[U.FRICTION + w] += (asked - regen) * p[m + M.RATIO]  # what regeneration does not give, friction does
            sgn = 1.0 if omega_m >= 0.0 else -1.0
            command = traction - sgn * regen + u[signal(p, TORQUE_OFFSET, j)]
            u[signal(p, MOTOR_COMMAND, j)] = envelope(p, m, command, omega_m)
