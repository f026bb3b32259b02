"""Suspension and unsprung masses: front independent corners, rear beam axle (SPEC §6).

Spring-damper per corner, acting between the body point ``z_b = h − x θ + y φ`` and the unsprung
point below it; force on the body ``F_s = F_s0 − k Δ − c Δ̇`` with ``Δ = z_b − z_u`` (preload
``F_s0`` = static share of the sprung weight). Anti-roll bars as torsion springs on the roll
difference: front ``½ K_f (φ − (z_FL − z_FR)/s_f)²``, rear ``½ K_r (φ − φ_R)²``. Unsprung: front
corners heave alone; the rear beam axle heaves and rolls, carrying both rear tyre sets.
"""

from __future__ import annotations

import numba as nb

from .layout import P, S


@nb.njit(cache=False)
def unsprung_point(y, w, lateral):
    """Height and vertical velocity of the unsprung point of corner ``w`` at ``lateral`` m from the
    centre line (front: the corner itself; rear: the beam axle, heave plus roll)."""
    if w < 2:
        return y[S.ZU_F + w], y[S.WU_F + w]
    return y[S.ZU_R] + lateral * y[S.PHI_R], y[S.WU_R] + lateral * y[S.PHI_R_RATE]


@nb.njit(cache=False)
def unsprung_at_tire(p, y, w):
    """Height and vertical velocity of wheel centre ``w`` (rear: on the beam axle at the tyre track)."""
    return unsprung_point(y, w, p[P.WY + w])


@nb.njit(cache=False)
def spring_force(p, y, w):
    """``(F_s, Δ, Δ̇)`` of corner ``w``: force on the body (up), spring extension and its rate."""
    sx = p[P.SX + w]
    sy = p[P.SY + w]
    zb = y[S.HEAVE] - sx * y[S.PITCH] + sy * y[S.ROLL]
    vb = y[S.HEAVE_RATE] - sx * y[S.PITCH_RATE] + sy * y[S.ROLL_RATE]
    zu, vu = unsprung_point(y, w, sy)
    d = zb - zu
    dd = vb - vu
    return p[P.FS0 + w] - p[P.K_SUSP + w] * d - p[P.C_SUSP + w] * dd, d, dd


@nb.njit(cache=False)
def antiroll(p, y):
    """``(M_body, F_FL, F_FR, M_axle)``: moment on the body, forces on the front corners, moment on the rear axle."""
    s_f = p[P.SY + 0] - p[P.SY + 1]
    twist_f = y[S.ROLL] - (y[S.ZU_F] - y[S.ZU_F + 1]) / s_f
    twist_r = y[S.ROLL] - y[S.PHI_R]
    m_f = -p[P.ARB_F] * twist_f
    m_r = -p[P.ARB_R] * twist_r
    return m_f + m_r, -m_f / s_f, m_f / s_f, -m_r


@nb.njit(cache=False)
def antiroll_energy(p, y):
    s_f = p[P.SY + 0] - p[P.SY + 1]
    twist_f = y[S.ROLL] - (y[S.ZU_F] - y[S.ZU_F + 1]) / s_f
    twist_r = y[S.ROLL] - y[S.PHI_R]
    return 0.5 * p[P.ARB_F] * twist_f**2 + 0.5 * p[P.ARB_R] * twist_r**2


@nb.njit(cache=False)
def front_corner_acceleration(p, w, fz, fs, f_arb):
    return (fz - fs + f_arb) / p[P.M_UF] - p[P.G]


@nb.njit(cache=False)
def rear_axle_accelerations(p, fz, fs, m_arb_axle):
    """``(ẅ_R, φ̈_R)`` of the beam axle from the rear tyre loads and spring forces (arrays of 4)."""
    force = -p[P.M_AXLE] * p[P.G]
    moment = m_arb_axle
    for w in (2, 3):
        force += fz[w] - fs[w]
        moment += p[P.WY + w] * fz[w] - p[P.SY + w] * fs[w]
    return force / p[P.M_AXLE], moment / p[P.I_AXLE]
