"""Chassis: planar motion of the whole bus, longitudinal wheel-centre compliance, and body ride.

Planar (body frame, ISO 8855; SPEC §6), with ``m = m_b + Σ m_h`` (body and the four wheel-centre
masses that move longitudinally on the paper's compliance ``c``, Fig. 1 of Klimov 2023)::

    m_b (v̇x − r vy)            = Σ F_hub,i − F_aero
    m_h,i (v̇x − r vy + ξ̈_i)    = F_xb,i − F_hub,i,        F_hub,i = c ξ_i + d ξ̇_i
    m v̇y + r (m vx + Σ m_h ξ̇_i) = Σ F_yb,i
    I_z ṙ                      = Σ (x_i F_yb,i − y_i F_xb,i) + Σ M_z,i

so the kinetic energy ``½ m_b vx² + Σ ½ m_h (vx + ξ̇)² + ½ m vy² + ½ I_z r²`` changes exactly by
the power of the tyre forces at the contact velocities minus drag and hub-damper losses (the
power-balance test relies on this). Ride of the sprung mass (heave h, pitch θ nose down, roll φ
left side up) on the suspension forces ``F_s,i`` at points ``(x_i, y_i)`` from the sprung CG, with
pitch and roll centres at the ground (all load transfer passes through the suspension)::

    m_s ḧ = Σ F_s,i − m_s g
    I_y θ̈ = −Σ x_i F_s,i − m_s h_s a_x + m_s g h_s θ
    I_x φ̈ =  Σ y_i F_s,i + M_arb + m_s h_s a_y + m_s g h_s φ
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

from ..params.schema import G

from .layout import P


@nb.njit(cache=False, inline='always')
def planar(p, vx, vy, r, fxb, fyb, fhub, hub_v, mz=0.0):
    """``(v̇x, v̇y, ṙ, a_x, a_y)`` from body-frame tyre forces and hub forces (arrays of 4) and the tyres' aligning
    moments ``mz`` summed (about the vertical, the same axis in every wheel's frame)."""
    m = p[P.MASS]
    m_b = p[P.MASS_BODY]
    drag = p[P.RHO_CDA] * vx * abs(vx)
    sum_hub = 0.0
    sum_fy = 0.0
    yaw_moment = mz
    hub_momentum = 0.0
    for w in range(4):
        sum_hub += fhub[w]
        sum_fy += fyb[w]
        yaw_moment += p[P.WX + w] * fyb[w] - p[P.WY + w] * fxb[w]
        hub_momentum += p[P.HUB_M + w] * hub_v[w]
    ax = (sum_hub - drag) / m_b
    dvx = ax + r * vy
    dvy = (sum_fy - r * (m * vx + hub_momentum)) / m
    dr = yaw_moment / p[P.IZ]
    ay = dvy + r * vx
    return dvx, dvy, dr, ax, ay


@nb.njit(cache=False, inline='always')
def hub_acceleration(p, w, fxb, fhub, ax):
    """ξ̈ of wheel centre ``w`` relative to the body."""
    return (fxb - fhub) / p[P.HUB_M + w] - ax


@nb.njit(cache=False, inline='always')
def ride(p, fs, m_arb, pitch, roll, ax, ay):
    """``(ḧ, θ̈, φ̈)`` of the sprung mass from corner spring forces ``fs`` (4) and the anti-roll moment."""
    ms = p[P.SPRUNG_MASS]
    hs = p[P.H_SPRUNG]
    g = p[P.G]
    heave_f = -ms * g
    pitch_m = -ms * hs * ax + ms * g * hs * pitch
    roll_m = m_arb + ms * hs * ay + ms * g * hs * roll
    for w in range(4):
        heave_f += fs[w]
        pitch_m -= p[P.SX + w] * fs[w]
        roll_m += p[P.SY + w] * fs[w]
    return heave_f / ms, pitch_m / p[P.IY], roll_m / p[P.IX]


@nb.njit(cache=False, inline='always')
def ackermann(p, delta):
    """Road-wheel angles ``(δ_left, δ_right)`` of the steered front axle for the bicycle-equivalent angle
    ``delta`` (left positive): both wheels aim at one turn centre on the rear axle line; wheel ``w`` turns by
    its side's angle where ``STEERED`` is set. Straight ahead (``delta`` ±0) both are ``delta`` itself, without the
    three transcendental calls."""
    if delta == 0.0:
        return delta, delta
    tan_d = math.tan(delta)
    L = p[P.WHEELBASE]
    half = 0.5 * (p[P.WY + 0] - p[P.WY + 1])
    return math.atan2(L * tan_d, L - half * tan_d), math.atan2(L * tan_d, L + half * tan_d)


RHO_AIR = 1.2  # kg/m³


def pack_parameters(p, bp, geo) -> None:
    """The chassis's entries of the parameter vector ``p`` (layout ``P``) from the vehicle ``bp`` and its geometry
    ``geo`` (:func:`.build.geometry`): masses and inertias, the wheels' planar positions from the CG, the wheel
    centres' masses (the unsprung mass of each corner: half a beam axle), drag, the steering's lag."""
    v, s = bp.vehicle, bp.suspension
    hub_m = np.array([s.front_unsprung_mass, s.front_unsprung_mass, s.rear_axle_mass / 2, s.rear_axle_mass / 2])
    p[P.G] = G
    p[P.MASS] = v.mass
    p[P.MASS_BODY] = v.mass - hub_m.sum()
    p[P.SPRUNG_MASS] = geo.sprung_mass
    p[P.IZ], p[P.IY], p[P.IX] = v.yaw_inertia, v.pitch_inertia, v.roll_inertia
    p[P.H_SPRUNG] = geo.h_sprung
    p[P.RHO_CDA] = 0.5 * RHO_AIR * v.drag_coefficient * v.frontal_area
    half_f, half_r = v.front_track / 2, v.rear_track / 2
    p[P.WX:P.WX + 4] = [geo.a, geo.a, -geo.b, -geo.b]
    p[P.WY:P.WY + 4] = [half_f, -half_f, half_r, -half_r]
    p[P.HUB_M:P.HUB_M + 4] = hub_m
    p[P.TAU_STEER] = bp.driver.steer_time_constant  # the steering actuator's lag (the driver only commands)
    p[P.WHEELBASE] = v.wheelbase
