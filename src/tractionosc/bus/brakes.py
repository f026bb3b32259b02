"""Brakes and their blending with regeneration (SPEC §6).

The brake pedal ``b`` asks each wheel for ``b · T_max`` (front and rear maxima of the preset).
Modes (scenario ``driver.brake_mode``): ``blended`` — the motors of a driven wheel regenerate as much of
its demand as their limits allow together (shared in proportion to each motor's limit), friction brakes
supply the rest, an undriven wheel is friction only; ``regen`` — the pedal commands regenerative torque
only (``b`` × each motor's regen limit), no friction brakes (Table 1 #3 of Klimov 2023);
``mechanical`` — friction brakes only. Friction torque builds
with the actuator lag ``τ_b`` and acts as ``−T_b sat(ω/ω_ε)``: a continuous Coulomb torque whose
holding region ``|ω| < ω_ε`` keeps the locked wheel an ordinary ODE.

Optionally (scenario ``[brake_law]``, the paper's complex braking) the friction torque follows the
characteristic of eq. (20), ``M_k(ω) = k ω (1 − g₃ω² + g₄ω⁴)`` with the corrected g₃, g₄ (erratum 1),
scaled so that the actuator torque ``T_b`` is the torque at the characteristic's maximum ω₁:
``−T_b M_k(ω)/M_k(ω₁)``. Beyond ω₂ the quintic would grow without bound, outside the sliding range
the law describes, so it is held at its minimum M_k(ω₂) there (C¹: the slope is zero at ω₂).
"""

from __future__ import annotations

import numba as nb

from .drive import regen_limit
from .layout import M, P

BLENDED = 0
REGEN = 1
MECHANICAL = 2


@nb.njit(cache=False, inline='always')
def sat(x):
    return -1.0 if x < -1.0 else (1.0 if x > 1.0 else x)


@nb.njit(cache=False, inline='always')
def regen_available(p, m, omega_m):
    """``(at the rotor, at the wheel)``: the regenerative torque motor row ``m`` can give at rotor speed
    ``omega_m`` (magnitudes ≥ 0)."""
    available = regen_limit(p, m, omega_m)
    return available, available * p[m + M.RATIO]


@nb.njit(cache=False, inline='always')
def demands(p, mode, brake_pedal, w, available_at_wheel):
    """``(friction torque command, regenerative torque at the wheel)`` of wheel ``w`` (magnitudes ≥ 0) in
    blending ``mode`` (:data:`BLENDED`, :data:`REGEN`, :data:`MECHANICAL`), whose motors can regenerate
    ``available_at_wheel`` together (0 for an undriven wheel)."""
    demand = brake_pedal * p[P.TB_MAX + w]
    if mode == MECHANICAL:
        return demand, 0.0
    if mode == REGEN:
        return 0.0, brake_pedal * available_at_wheel
    regen_at_wheel = min(demand, available_at_wheel)
    return demand - regen_at_wheel, regen_at_wheel


@nb.njit(cache=False, inline='always')
def motor_regen(regen_at_wheel, available, available_at_wheel):
    """The regenerative rotor torque of one motor of a wheel: the wheel's regenerative torque shared in
    proportion to the motors' limits (``available`` at this rotor, ``available_at_wheel`` of all)."""
    if available_at_wheel <= 0.0:
        return 0.0
    return regen_at_wheel * available / available_at_wheel


@nb.njit(cache=False, inline='always')
def characteristic(p, omega):
    """``M_k(ω)/M_k(ω₁)`` of eq. (20), odd in ω, held at its minimum beyond ω₂."""
    w = min(abs(omega), p[P.BLAW_W2])
    m = w * (1.0 - p[P.BLAW_G3] * w * w + p[P.BLAW_G4] * w**4) / p[P.BLAW_NORM]
    return m if omega >= 0.0 else -m


@nb.njit(cache=False, inline='always')
def friction_torque(p, brake, omega):
    """Brake torque on the wheel (sign opposite to the spin)."""
    if p[P.BLAW_ON] > 0.5:
        return -brake * characteristic(p, omega)
    return -brake * sat(omega / p[P.OMEGA_EPS])


def pack_parameters(p, bp, brake_law) -> None:
    """The brakes' entries of ``p``: each wheel's maximum, the actuator's lag, the holding band, and the
    characteristic of eq. (20) with the corrected g₃, g₄ (erratum 1) where ``brake_law`` (a
    :class:`~tractionosc.laws.BrakeTorque`) is given."""
    br = bp.brake
    p[P.TB_MAX:P.TB_MAX + 4] = [br.front_max_torque] * 2 + [br.rear_max_torque] * 2
    p[P.TAU_B] = br.actuator_time_constant
    p[P.OMEGA_EPS] = bp.numerics.brake_holding_speed
    if brake_law is not None:
        w1, w2 = brake_law.omega1, brake_law.omega2
        g3 = (w1**2 + w2**2) / (3 * w1**2 * w2**2)
        g4 = 1 / (5 * w1**2 * w2**2)
        p[P.BLAW_ON], p[P.BLAW_W1], p[P.BLAW_W2], p[P.BLAW_G3], p[P.BLAW_G4] = 1.0, w1, w2, g3, g4
        p[P.BLAW_NORM] = w1 * (1 - g3 * w1**2 + g4 * w1**4)
