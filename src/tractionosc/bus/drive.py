"""Rear drives: PMSM torque envelope, regenerative limits, current loop, reducer and drive line.

Each rear wheel has its own motor (Klimov 2023, §3.1). Rotor ↔ wheel through the reducer ratio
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

from .layout import P


@nb.njit(cache=False)
def _torque_or_power(t_max, p_max, w):
    """``min(T_max, P_max/w)`` for ``w ≥ 0`` without dividing by zero."""
    return p_max / w if w * t_max > p_max else t_max


@nb.njit(cache=False)
def traction_limit(p, omega_m):
    """Largest motoring torque (N·m, ≥ 0) at rotor speed ``omega_m``."""
    w = abs(omega_m)
    t = _torque_or_power(p[P.T_PEAK], p[P.P_PEAK], w)
    w_max = p[P.W_MAX]
    if w > w_max:
        t *= max(0.0, (1.05 * w_max - w) / (0.05 * w_max))
    return t


@nb.njit(cache=False)
def regen_limit(p, omega_m):
    """Largest regenerative torque magnitude (N·m, ≥ 0) at rotor speed ``omega_m``."""
    w = abs(omega_m)
    return _torque_or_power(p[P.T_REGEN], p[P.P_REGEN], w) * min(1.0, w / p[P.W_FADE])


@nb.njit(cache=False)
def shaft_torque(p, twist, omega_m, omega_w):
    return p[P.C_SHAFT] * twist + p[P.D_SHAFT] * (omega_m / p[P.RATIO] - omega_w)


@nb.njit(cache=False)
def efficiency_factor(p, t_shaft, omega_m):
    """``(f, mesh loss in W)``: the rotor sees ``f T_shaft / i`` (see module docstring)."""
    power = t_shaft * omega_m / p[P.RATIO]
    eta = p[P.ETA_GEAR]
    s = math.tanh(power / p[P.P_EPS_GEAR])
    f = 0.5 * (1.0 + s) / eta + 0.5 * (1.0 - s) * eta
    return f, power * (f - 1.0)


@nb.njit(cache=False)
def rates(p, twist, omega_m, torque, omega_w, torque_cmd):
    """``(θ̇, ω̇_m, Ṫ_m, T_shaft, mesh loss)`` of one drive."""
    t_shaft = shaft_torque(p, twist, omega_m, omega_w)
    f, loss = efficiency_factor(p, t_shaft, omega_m)
    d_twist = omega_m / p[P.RATIO] - omega_w
    d_omega = (torque - f * t_shaft / p[P.RATIO]) / p[P.J_ROTOR]
    d_torque = (torque_cmd - torque) / p[P.TAU_I]
    return d_twist, d_omega, d_torque, t_shaft, loss
