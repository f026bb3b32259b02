"""What the control unit measures and how it holds its commands: shared by the sampled controllers.

The unit (preset ``[ecu]``) reads its sensors once per tick of its clock (``sample_rate``, 1 kHz by default:
a traction inverter's speed loop runs at 1–10 kHz, a vehicle ECU's slip control at 100 Hz–1 kHz) and writes
each command ``delay_samples`` ticks later (default one: the command computed from the measurements of tick k
is applied at tick k + 1, the computation and bus transfer of a real unit), held constant in between
(zero-order hold; the integration loop ends its steps on the ticks, :mod:`tractionosc.integrators.loop`).

Sensors, all without noise (the twin's road gives the disturbance) and read at the tick:

* rotor speed (resolver) — :func:`rotor_speed_at_wheel` gives it over the reducer ratio, the wheel's speed
  as the inverter sees it through a drive line taken as rigid;
* wheel speeds (ABS sensors) — ``y[S.OMEGA + w]``;
* vehicle speed estimate — :func:`vehicle_speed_estimate`: the mean ``ω r_e`` of the undriven wheels (the
  paper's bus: the front wheels), or the body's speed where every wheel is driven (an ideal estimate; a real
  unit fuses wheel speeds and acceleration for it);
* yaw rate — ``y[S.YAW_RATE]``, the stability control's gyro (ESC is mandatory on buses in the EU, UN R13),
  which moves the speed estimate to each wheel (:func:`yaw_corrected_slip`);
* never the true slip or tyre force.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from ..layout import M, P, S, motor_row, rotor

#: Largest computation delay (ticks) the unit models: the pending commands of one held value take this many slots.
MAX_DELAY = 4


def dynamic_mask(stride: int, logic: tuple[int, ...], n_motors: int) -> np.ndarray:
    """A controller's ``linear_memory``: per motor ``stride`` entries, all dynamics but the ``logic`` ones."""
    one = np.ones(stride, bool)
    one[list(logic)] = False
    return np.tile(one, n_motors)


@nb.njit(cache=False, inline='always')
def publish(p, y, xi, w, q, value):
    """Hold ``value`` in state ``y[xi]`` after the unit's computation delay: with a delay of ``d`` ticks the
    command published now is the one computed ``d`` ticks ago (a FIFO of ``MAX_DELAY`` slots at ``w[q:]``)."""
    d = int(p[P.ECU_DELAY])
    if d == 0:
        y[xi] = value
        return
    y[xi] = w[q]
    for i in range(d - 1):
        w[q + i] = w[q + i + 1]
    w[q + d - 1] = value


@nb.njit(cache=False, inline='always')
def rotor_speed_at_wheel(p, y, j):
    """Motor ``j``'s measured rotor speed over its reducer ratio (rad/s at the wheel)."""
    return y[rotor(p, j)] / p[motor_row(p, j) + M.RATIO]


@nb.njit(cache=False, inline='always')
def vehicle_speed_estimate(p, y):
    """The unit's estimate of the vehicle's speed (m/s): the undriven wheels' mean ``ω r_e``, else ``vx``."""
    v_ref = 0.0
    n_free = 0
    for k in range(4):
        if p[P.DRIVEN + k] < 0.5:
            v_ref += y[S.OMEGA + k]
            n_free += 1
    return p[P.R_ROLL] * v_ref / n_free if n_free > 0 else y[S.VX]


@nb.njit(cache=False, inline='always')
def sensor_slip(p, y, w):
    """The slip of wheel ``w`` from its own wheel-speed sensor against the vehicle-speed estimate."""
    v_ref = vehicle_speed_estimate(p, y)
    return (y[S.OMEGA + w] * p[P.R_ROLL] - v_ref) / max(abs(v_ref), p[P.V_LOW])


@nb.njit(cache=False, inline='always')
def yaw_corrected_slip(p, y, w):
    """The slip of wheel ``w`` from its wheel-speed sensor against the vehicle-speed estimate moved to the wheel by
    the yaw-rate sensor, ``v̂_w = v̂ − ψ̇ y_w`` (``y_w`` the wheel's lateral position): in a 30 m turn the plain
    :func:`sensor_slip` of a rear wheel is off by the track's share of the radius (−0.025 / +0.045 against a true
    0.016 / 0.009 in ``turn-part-pedal-dry``), this by about 0.01."""
    v_w = vehicle_speed_estimate(p, y) - y[S.YAW_RATE] * p[P.WY + w]
    return (y[S.OMEGA + w] * p[P.R_ROLL] - v_w) / max(abs(v_w), p[P.V_LOW])


@nb.njit(cache=False, inline='always')
def biquad(b0, b1, b2, a1, a2, x, w, q):
    """One sample of a second-order section (direct form II transposed), its two states at ``w[q:q + 2]``."""
    out = b0 * x + w[q]
    w[q] = b1 * x - a1 * out + w[q + 1]
    w[q + 1] = b2 * x - a2 * out
    return out
