"""Traction drives: PMSM torque envelope, regenerative limits, current loop, reducer and drive line.

One drive per motor of the layout (the paper's bus: one in each rear wheel, Klimov 2023, §3.1); every
function takes ``m``, the offset of the motor's row in the parameter vector (:func:`.layout.motor_row`),
and reads that motor's own values. Rotor ↔ wheel through the reducer ratio
``i`` (rotor speed = i × wheel speed) and the drive line's torsional stiffness ``c_m`` and damping
``d_m``, both referred to the wheel (the paper's "reduced stiffness of all elements from the rotor
shaft to the wheel")::

    θ̇ = ω_m / i − ω_w,    T_shaft = c_m θ + d_m (ω_m / i − ω_w)   (torque on the wheel)
    J_m ω̇_m = T_m − f T_shaft / i,   τ_i Ṫ_m = T_cmd − T_m            (current-loop lag)

with the reducer's efficiency η in the direction of the power flow ``P = T_shaft ω_m / i``:
``f = 1/η`` when the motor drives the wheel, ``f = η`` when the wheel drives the motor
(regeneration), blended by ``tanh(P / P_ε)`` (``P_ε`` = 500 W) so the right-hand side stays
smooth through zero power; the mesh loss ``P (f − 1)`` goes into the dissipation.

Envelope: ``|T| ≤ min(T_peak, P_peak/|ω_m|)`` tapered to zero over the last 5 % before
``max_speed``. Regeneration: ``|T| ≤ min(T_regen, P_regen/|ω_m|)``, faded linearly to zero below
``W_FADE`` (inverters cannot regenerate at standstill; this also keeps a locked wheel from being
driven backwards).
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

from .layout import MOTOR_COLS, WHEELS, M


@nb.njit(cache=False, inline='always')
def _torque_or_power(t_max, p_max, w):
    """``min(T_max, P_max/w)`` for ``w ≥ 0`` without dividing by zero."""
    return p_max / w if w * t_max > p_max else t_max


@nb.njit(cache=False, inline='always')
def traction_limit(p, m, omega_m):
    """Largest motoring torque (N·m, ≥ 0) of motor row ``m`` at rotor speed ``omega_m``."""
    w = abs(omega_m)
    t = _torque_or_power(p[m + M.T_PEAK], p[m + M.P_PEAK], w)
    w_max = p[m + M.W_MAX]
    if w > w_max:
        t *= max(0.0, (1.05 * w_max - w) / (0.05 * w_max))
    return t


@nb.njit(cache=True)
def traction_limits(p, m, omega_m):
    """:func:`traction_limit` at each of the rotor speeds ``omega_m`` (an array; the analyses of a run's samples)."""
    out = np.empty(omega_m.size)
    for k in range(omega_m.size):
        out[k] = traction_limit(p, m, omega_m[k])
    return out


@nb.njit(cache=False, inline='always')
def generating_limit(p, m, omega_m):
    """The machine's generating torque limit (N·m, ≥ 0): ``min(T_regen, P_regen/|ω_m|)``, without the low-speed
    fade of :func:`regen_limit` (the fade is what the blending asks for, not what the machine can do)."""
    return _torque_or_power(p[m + M.T_REGEN], p[m + M.P_REGEN], abs(omega_m))


@nb.njit(cache=False, inline='always')
def regen_limit(p, m, omega_m):
    """Largest regenerative torque magnitude (N·m, ≥ 0) of motor row ``m`` at rotor speed ``omega_m``."""
    w = abs(omega_m)
    return _torque_or_power(p[m + M.T_REGEN], p[m + M.P_REGEN], w) * min(1.0, w / p[m + M.W_FADE])


@nb.njit(cache=False, inline='always')
def shaft_torque(p, m, twist, omega_m, omega_w):
    """Torque of the drive line on the wheel (N·m): ``c_m θ + d_m (ω_m / i − ω_w)``."""
    return p[m + M.C_SHAFT] * twist + p[m + M.D_SHAFT] * (omega_m / p[m + M.RATIO] - omega_w)


@nb.njit(cache=False, inline='always')
def efficiency_factor(p, m, t_shaft, omega_m):
    """``(f, mesh loss in W)``: the rotor sees ``f T_shaft / i`` (see module docstring)."""
    power = t_shaft * omega_m / p[m + M.RATIO]
    eta = p[m + M.ETA_GEAR]
    s = math.tanh(power / p[m + M.P_EPS_GEAR])
    f = 0.5 * (1.0 + s) / eta + 0.5 * (1.0 - s) * eta
    return f, power * (f - 1.0)


@nb.njit(cache=False, inline='always')
def rates(p, m, twist, omega_m, torque, omega_w, torque_cmd):
    """``(θ̇, ω̇_m, Ṫ_m, T_shaft, mesh loss)`` of the drive of motor row ``m``."""
    t_shaft = shaft_torque(p, m, twist, omega_m, omega_w)
    f, loss = efficiency_factor(p, m, t_shaft, omega_m)
    d_twist = omega_m / p[m + M.RATIO] - omega_w
    d_omega = (torque - f * t_shaft / p[m + M.RATIO]) / p[m + M.J_ROTOR]
    d_torque = (torque_cmd - torque) / p[m + M.TAU_I]
    return d_twist, d_omega, d_torque, t_shaft, loss


def motor_table(bp) -> np.ndarray:
    """The rows of the motor table (columns ``M``), one per motor, its own values where it has them."""
    rows = []
    for spec in bp.motor_specs():
        d, m = spec.drive, spec.motor
        row = np.zeros(MOTOR_COLS)
        row[M.WHEEL] = WHEELS.index(spec.wheel)
        row[M.RATIO], row[M.J_ROTOR], row[M.C_SHAFT], row[M.D_SHAFT] = (d.gear_ratio, d.rotor_inertia,
                                                                        d.shaft_stiffness, d.shaft_damping)
        row[M.ETA_GEAR], row[M.P_EPS_GEAR] = d.gear_efficiency, bp.numerics.reducer_power_switch
        row[M.T_PEAK], row[M.P_PEAK], row[M.W_MAX] = m.peak_torque, m.peak_power, m.max_speed
        row[M.T_REGEN], row[M.P_REGEN], row[M.W_FADE] = m.regen_torque, m.regen_power, m.regen_fade_speed
        row[M.TAU_I], row[M.KT_MOTOR] = m.current_loop_time_constant, m.torque_constant
        rows.append(row)
    return np.concatenate(rows)
