"""Suspension and unsprung masses: each axle independent or a beam, as the layout says (SPEC §6).

Spring-damper per corner, acting between the body point ``z_b = h − x θ + y φ`` and the unsprung
point below it; force on the body ``F_s = F_s0 − k Δ − c Δ̇`` with ``Δ = z_b − z_u`` (preload
``F_s0`` = static share of the sprung weight). Axle ``a`` has two unsprung coordinates ``ZU[2a]``,
``ZU[2a+1]`` (:mod:`.layout`): an independent axle's corners heave alone (left, right); a beam axle heaves
and rolls as one body carrying both wheels (the paper's rear axle). Anti-roll bar of an axle: a torsion spring
on the roll difference between body and axle, ``½ K (φ − φ_a)²``, with the axle's roll
``φ_a = (z_L − z_R)/s`` (``s`` the spring track) for independent corners and the beam's own roll otherwise.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from ..params.schema import G

from .layout import P, S


@nb.njit(cache=False, inline='always')
def unsprung_point(p, y, w, lateral):
    """Height and vertical velocity of the unsprung point of corner ``w`` at ``lateral`` m from the
    centre line (independent: the corner itself; beam: the axle's heave plus roll)."""
    a = w // 2
    if p[P.BEAM + a] > 0.5:
        k = S.ZU + 2 * a
        q = S.WU + 2 * a
        return y[k] + lateral * y[k + 1], y[q] + lateral * y[q + 1]
    return y[S.ZU + w], y[S.WU + w]


@nb.njit(cache=False, inline='always')
def unsprung_at_tire(p, y, w):
    """Height and vertical velocity of wheel centre ``w`` (on a beam axle: at the tyre track)."""
    return unsprung_point(p, y, w, p[P.WY + w])


@nb.njit(cache=False, inline='always')
def spring_force(p, y, w):
    """``(F_s, Δ, Δ̇)`` of corner ``w``: force on the body (up), spring extension and its rate."""
    sx = p[P.SX + w]
    sy = p[P.SY + w]
    zb = y[S.HEAVE] - sx * y[S.PITCH] + sy * y[S.ROLL]
    vb = y[S.HEAVE_RATE] - sx * y[S.PITCH_RATE] + sy * y[S.ROLL_RATE]
    zu, vu = unsprung_point(p, y, w, sy)
    d = zb - zu
    dd = vb - vu
    return p[P.FS0 + w] - p[P.K_SUSP + w] * d - p[P.C_SUSP + w] * dd, d, dd


@nb.njit(cache=False, inline='always')
def _bar_twist(p, y, a):
    """Twist of axle ``a``'s anti-roll bar and the spring track of the axle."""
    s = p[P.SY + 2 * a] - p[P.SY + 2 * a + 1]
    if p[P.BEAM + a] > 0.5:
        return y[S.ROLL] - y[S.ZU + 2 * a + 1], s
    return y[S.ROLL] - (y[S.ZU + 2 * a] - y[S.ZU + 2 * a + 1]) / s, s


@nb.njit(cache=False, inline='always')
def antiroll(p, y, f_corner, m_axle):
    """Moment of the anti-roll bars on the body; fills ``f_corner`` (4, forces on independent corners, up)
    and ``m_axle`` (2, moments on beam axles)."""
    m_body = 0.0
    for a in range(2):
        tw, s = _bar_twist(p, y, a)
        m = -p[P.ARB + a] * tw
        m_body += m
        if p[P.BEAM + a] > 0.5:
            f_corner[2 * a] = 0.0
            f_corner[2 * a + 1] = 0.0
            m_axle[a] = -m
        else:
            f_corner[2 * a] = -m / s
            f_corner[2 * a + 1] = m / s
            m_axle[a] = 0.0
    return m_body


@nb.njit(cache=False, inline='always')
def antiroll_energy(p, y):
    """Energy stored in the anti-roll bars (J)."""
    e = 0.0
    for a in range(2):
        tw, s = _bar_twist(p, y, a)
        e += 0.5 * p[P.ARB + a] * tw**2
    return e


@nb.njit(cache=False, inline='always')
def unsprung_accelerations(p, fz, fs, f_corner, m_axle, dy):
    """Writes ``d(WU)/dt`` into ``dy`` from the tyre loads ``fz``, spring forces ``fs`` (arrays of 4) and the
    anti-roll bars' corner forces and axle moments."""
    g = p[P.G]
    for a in range(2):
        left = 2 * a
        right = left + 1
        mass = p[P.M_U + a]
        if p[P.BEAM + a] > 0.5:
            force = -mass * g
            moment = m_axle[a]
            for w in (left, right):
                force += fz[w] - fs[w]
                moment += p[P.WY + w] * fz[w] - p[P.SY + w] * fs[w]
            dy[S.WU + left] = force / mass
            dy[S.WU + right] = moment / p[P.I_U + a]
        else:
            for w in (left, right):
                dy[S.WU + w] = (fz[w] - fs[w] + f_corner[w]) / mass - g


@nb.njit(cache=False, inline='always')
def unsprung_energy(p, y):
    """Kinetic and gravitational energy of the unsprung coordinates (J, zero at static equilibrium's datum)."""
    g = p[P.G]
    e = 0.0
    for a in range(2):
        left = 2 * a
        mass = p[P.M_U + a]
        if p[P.BEAM + a] > 0.5:
            e += 0.5 * mass * y[S.WU + left] ** 2 + 0.5 * p[P.I_U + a] * y[S.WU + left + 1] ** 2
            e += mass * g * y[S.ZU + left]
        else:
            for w in (left, left + 1):
                e += 0.5 * mass * y[S.WU + w] ** 2 + mass * g * y[S.ZU + w]
    return e


@nb.njit(cache=False, inline='always')
def link_tangent(p, w, r_loaded):
    """``tan θ`` of corner ``w``'s links (issue 24, ``mechanisms.anti_squat``): the slope of the side-view line from
    where the wheel's torque reacts to the instant centre of the rear axle's links — from the contact patch when
    drive and brake torques react on the axle housing (a portal axle with hub motors), from the wheel centre when
    they react on the body (inboard motors: the shaft turns, the housing carries no torque). A longitudinal tyre
    force ``F_x`` then pulls the body up and the axle down by ``F_x tan θ`` (Milliken & Milliken, *Race Car Vehicle
    Dynamics*, ch. 17; Gillespie, *Fundamentals of Vehicle Dynamics*, ch. 8: anti-squat = tan θ / (h/L)). Zero
    at the front axle and with the mechanism off."""
    if p[P.AS_ON] < 0.5 or w < 2:
        return 0.0
    height = p[P.AS_HEIGHT] - (r_loaded if p[P.AS_BODY] > 0.5 else 0.0)
    return height / p[P.AS_AHEAD]


@nb.njit(cache=False, inline='always')
def link_force(p, w, fx, r_loaded, t_link):
    """The links' vertical force pair at corner ``w`` (up on the body, down on the axle): ``F_x tan θ``
    (:func:`link_tangent`) with rigid links; where the housing winds up (``mechanisms.axle_windup``), the part of
    it that is the wheel torque's reaction, ``F_x R_l / l_ic``, is instead the torque the links carry, ``−t_link``
    (the housing's on the links, shared by the two sides) over their lever ``l_ic``. In steady state the two are
    equal (``t_link = −Σ F_x R_l``)."""
    tangent = link_tangent(p, w, r_loaded)
    if tangent == 0.0 or p[P.WINDUP_STATE] < 0.5:
        return fx * tangent
    return (fx * (p[P.AS_HEIGHT] - r_loaded) - 0.5 * t_link) / p[P.AS_AHEAD]


def pack_parameters(p, bp, geo, lay) -> None:
    """The suspension's entries of ``p``: the spring points from the sprung CG, rates, dampers and static
    preloads (each corner carries its axle's share of the sprung weight), each axle's kind (:class:`.layout.Layout`)
    with its anti-roll bar and unsprung mass, and the rear links' anti-squat and the housing's wind-up."""
    s, mech = bp.suspension, bp.mechanisms
    p[P.SX:P.SX + 4] = [geo.a_s, geo.a_s, -geo.b_s, -geo.b_s]
    p[P.SY:P.SY + 4] = [s.front_spring_track / 2, -s.front_spring_track / 2, s.rear_spring_track / 2,
                        -s.rear_spring_track / 2]
    p[P.K_SUSP:P.K_SUSP + 4] = [s.front_stiffness] * 2 + [s.rear_stiffness] * 2
    p[P.C_SUSP:P.C_SUSP + 4] = [s.front_damping] * 2 + [s.rear_damping] * 2
    p[P.FS0:P.FS0 + 4] = np.array([geo.sprung_front / 2] * 2 + [geo.sprung_rear / 2] * 2) * G
    p[P.BEAM:P.BEAM + 2] = [1.0 if beam else 0.0 for beam in lay.beam]
    p[P.ARB:P.ARB + 2] = s.front_antiroll_stiffness, s.rear_antiroll_stiffness
    # unsprung: an independent axle's corner mass, or a beam's whole mass and roll inertia
    p[P.M_U] = 2 * s.front_unsprung_mass if lay.beam[0] else s.front_unsprung_mass
    p[P.M_U + 1] = s.rear_axle_mass if lay.beam[1] else s.rear_axle_mass / 2
    p[P.I_U:P.I_U + 2] = s.front_axle_roll_inertia or 0.0, s.rear_axle_roll_inertia
    p[P.AS_ON] = 1.0 if mech.anti_squat else 0.0
    p[P.AS_BODY] = 1.0 if mech.drive_reaction == "body" else 0.0
    p[P.AS_AHEAD], p[P.AS_HEIGHT] = mech.rear_instant_centre_ahead, mech.rear_instant_centre_height
    p[P.WINDUP_STATE] = lay.windup_index
    p[P.WINDUP_I], p[P.WINDUP_K], p[P.WINDUP_C] = (mech.rear_axle_pitch_inertia, mech.windup_stiffness,
                                                 mech.windup_damping)
