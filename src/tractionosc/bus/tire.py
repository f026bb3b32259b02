"""Tyres: contact kinematics, transient slip (relaxation), Magic Formula forces, radial spring.

Contact-point velocity in the body frame ``(vx − r y_i + ξ̇_i, vy + r x_i)``, turned into the wheel
frame by the steer angle. Transient slip (Pacejka 2006, §7.2.2, the "contact deflection" form that
never divides by the speed, SPEC §1)::

    u̇ = (ω r_e − v_x) − |v_x| u / σκ,   κ' = u / σκ
    v̇ = v_y − |v_x| v / σα,             α' = atan(v / σα)

in steady state ``κ' = (ω r_e − v_x)/|v_x|`` (ISO κ) and ``tan α' = v_y/|v_x|`` (the ISO slip angle
of the ``.tir`` convention: a negative PKY1 gives ``F_y < 0`` for ``α > 0``). At standstill the
deflections hold (a braked bus stays put). σα is the file's load-dependent relaxation length
(PTY); σκ is the file's (PTX) less the part the wheel-centre compliance already holds (see
:func:`relaxation`); both floored at ``SIGMA_MIN``. κ' and tan α' are held inside
``KAPPA_LIM``/``TANALPHA_LIM`` (deep in full sliding, where the force no longer depends on them)
so a spinning wheel at zero speed cannot wind the deflection up without bound. A position with
``N_TIRES = 2`` (dual rear tyres) carries twice the force of one tyre at half the load. Right-side
tyres use the file mirrored (``Fy(α) → −Fy(−α)``). Below ``V_DAMP`` a carcass damper is added
(:func:`low_speed_damping`). With a scenario ``[tire_law]``, F_x comes from that §2 law instead
(:func:`law_forces`, :mod:`.tire_law`). Radial: ``F_z = max(0, F_z0 + k_t e + c_t ė)`` with
``e = z_road − z_wheel`` while the spring part is positive, 0 after loss of contact.
"""

from __future__ import annotations

import math

import numba as nb
from numba.core import types
from numba.core.errors import TypingError
from numba.extending import overload
import numpy as np

from ..laws.pacejka import mf6_lanes
from ..laws.pacejka.mf6_lanes import mf6_relax
from ..laws.pacejka.mf_kernel import mf_combined, mf_combined4, mf_pure, mf_pure4, mf_relax, mf_stiffness  # noqa: F401
from ..vecmath import atan4
from .layout import P, S
from .road import hermite


@nb.njit(cache=False, inline='always')
def contact_velocity(p, y, w, c, s):
    """``(v_x, v_y)`` of wheel ``w``'s contact point in the wheel frame, the wheel steered by the angle of cosine
    ``c`` and sine ``s`` (:func:`steer_rotation`)."""
    r = y[S.YAW_RATE]
    vxc = y[S.VX] - r * p[P.WY + w] + y[S.HUB_V + w]
    vyc = y[S.VY] + r * p[P.WX + w]
    return vxc * c + vyc * s, -vxc * s + vyc * c


@nb.njit(cache=False, inline='always')
def steer_rotation(delta):
    """``(cos δ, sin δ)``; an unsteered wheel (``δ`` ±0) gets ``(1, δ)`` without calling either (exact)."""
    if delta == 0.0:
        return 1.0, delta
    return math.cos(delta), math.sin(delta)


@nb.njit(cache=False, inline='always')
def relaxation(p, fz, mf_in, mf_out, c, hub_k, cl, relax_out):
    """``(σκ, σα)`` of the contact at the load ``fz`` per tyre, floored at ``SIGMA_MIN``.

    The file's σκ is the whole longitudinal lag of the tyre, carcass and contact in series
    (Pacejka 2006, §7.2: σκ = K_xκ / C_x). The twin models the paper's compliance c explicitly
    between wheel centre and body (``hub_k``, per tyre), so the contact keeps only the rest,
    ``σκ − K_xκ/c``: the series compliance of the vehicle equals the file's, not twice it. MF 5.2 files give σ
    by their PTX/PTY coefficients (``c``, :func:`mf_relax`), MF 6.x files as K/C of their carcass stiffnesses at
    the inflation pressure (``cl``, :func:`mf6_relax`, into ``relax_out``): where the file's C_x is the twin's c,
    the hub compliance holds the whole longitudinal lag and the contact keeps the floor."""
    smin = p[P.SIGMA_MIN]
    if fz <= 0.0:
        return smin, smin
    if p[P.LANES_MF6] > 0.5:
        mf_in[0] = fz
        mf6_relax(mf_in, cl, relax_out)
        sk = relax_out[0]
        sa = relax_out[1]
        if hub_k > 0.0:
            sk -= relax_out[2] / hub_k
        sk = sk if sk > smin else smin
        sa = sa if sa > smin else smin
        return sk, sa
    mf_in[0] = 0.0
    mf_in[1] = 0.0
    mf_in[2] = 0.0
    mf_in[3] = fz
    mf_relax(mf_in, c, mf_out)
    sk = mf_out[0]
    sa = mf_out[1]
    if hub_k > 0.0:
        mf_stiffness(mf_in, c, mf_out)
        sk -= mf_out[0] / hub_k
    sk = sk if sk > smin else smin
    sa = sa if sa > smin else smin
    return sk, sa


@nb.njit(cache=False, inline='always')
def slip_rates(p, u, v, sk, sa, slip_velocity, vxw, vyw):
    """``(u̇, v̇)`` of the transient-slip deflections, with the windup limits."""
    du = slip_velocity - abs(vxw) * u / sk
    dv = vyw - abs(vxw) * v / sa
    if du * u > 0.0:
        du *= windup_factor(abs(u), p[P.KAPPA_LIM] * sk)
    if dv * v > 0.0:
        dv *= windup_factor(abs(v), p[P.TANALPHA_LIM] * sa)
    return du, dv


@nb.njit(cache=False, inline='always')
def windup_factor(x, limit):
    """How much of an outward deflection rate is kept at deflection ``x`` of ``limit``: 1 up to 90 % of the
    limit, 0 at it, linear between. A hard stop (rate 1 → 0 at the limit) made the rate, and the low-speed
    damper's force ``c u̇`` with it, jump there: a spinning wheel of a bus sliding through standstill (15 t on
    ice, its body turned round) chattered on the stop at 50,000 steps per second. The ramp is continuous."""
    band = 0.02 * limit
    if x <= limit - band:
        return 1.0
    if x >= limit:
        return 0.0
    return (limit - x) / band


@nb.njit(cache=False, inline='always')
def low_speed_damping(p, w, vxw, du, dv):
    """Carcass damping force ``(F_x, F_y)`` added below ``V_DAMP``: ``c w(v) (u̇, −v̇)`` with the cosine
    window ``w = ½(1 + cos(π|v|/V_DAMP))``; the signs follow the forces' own dependence on the
    deflections (``F_x`` grows with ``u``, ``F_y`` falls with ``v``: negative PKY1), so the damper dissipates. Without it the relaxation model is undamped at standstill
    (its damping rate ``|v|/σ`` vanishes) and a launch rings the carcass (Pacejka 2006, §8.6.2)."""
    a = abs(vxw)
    vd = p[P.V_DAMP]
    if a >= vd:
        return 0.0, 0.0
    c = p[P.C_LOWSPEED + w] * 0.5 * (1.0 + math.cos(math.pi * a / vd))
    return c * du, -c * dv


@nb.njit(cache=False, inline='always')
def law_forces(p, w, kappa, alpha, fz, vxw, mf_in, mf_out, c):
    """``(F_x, F_y)`` with a tabulated §2 law for F_x (see :mod:`.tire_law`)."""
    off = int(p[P.LAW_OFF])
    n = int(p[P.LAW_N])
    x = kappa if p[P.LAW_KIND] < 0.5 else kappa * max(abs(vxw), p[P.V_LOW])
    f_law, _ = hermite(p[off:off + n], p[off + n:off + 2 * n], p[P.LAW_X0], p[P.LAW_DX], x)
    scale = fz / p[P.LAW_FZREF]
    fx = scale * f_law
    n_t = p[P.N_TIRES + w]
    mirror = p[P.MIRROR + w] > 0.5
    mf_in[0] = 0.0
    mf_in[1] = -alpha if mirror else alpha
    mf_in[2] = 0.0
    mf_in[3] = fz / n_t
    mf_pure(mf_in, c, mf_out)
    fy0 = n_t * (-mf_out[1] if mirror else mf_out[1])
    ratio = abs(fx) / (scale * p[P.LAW_PEAK]) if p[P.LAW_PEAK] > 0.0 else 0.0
    return fx, fy0 * math.sqrt(max(0.0, 1.0 - min(1.0, ratio) ** 2))


@nb.njit(cache=False, inline='always')
def forces(p, w, kappa, alpha, fz, mf_in, mf_out, c, vxw=0.0):
    """``(F_x, F_y)`` in the wheel frame of position ``w`` (all its tyres) at transient slips."""
    if fz <= 0.0:
        return 0.0, 0.0
    if p[P.LAW_ON] > 0.5:
        return law_forces(p, w, kappa, alpha, fz, vxw, mf_in, mf_out, c)
    n = p[P.N_TIRES + w]
    mirror = p[P.MIRROR + w] > 0.5
    mf_in[0] = kappa
    mf_in[1] = -alpha if mirror else alpha
    mf_in[2] = 0.0
    mf_in[3] = fz / n
    if p[P.MF_COMBINED] > 0.5:
        mf_combined(mf_in, c, mf_out)
    else:
        mf_pure(mf_in, c, mf_out)
    fy = -mf_out[1] if mirror else mf_out[1]
    return n * mf_out[0], n * fy


@nb.njit(cache=False, inline='always')
def forces4(p, fz, lanes_in, lanes_out, work, vxw, mf_in, mf_out, c):
    """:func:`forces` of the four wheel positions at once: ``lanes_in[w]`` the transient slip κ and
    ``lanes_in[4 + w]`` tan α of wheel ``w`` (overwritten), ``fz[w]`` its load; ``(F_x, F_y)`` in the wheel frame
    to ``lanes_out[w]``, ``lanes_out[4 + w]``. One four-point Magic Formula call (``mf_combined4``/``mf_pure4``,
    their ``atan``/``sin``/``cos`` four at a time); a wheel off the ground gets 0 and its lane the static load
    (the result is discarded, the lane only has to stay finite). A tabulated §2 law goes wheel by wheel."""
    atan4(lanes_in[4:8], lanes_in[4:8])  # the slip angles
    if p[P.LAW_ON] > 0.5:
        for w in range(4):
            fx, fy = forces(p, w, lanes_in[w], lanes_in[4 + w], fz[w], mf_in, mf_out, c, vxw[w])
            lanes_out[w] = fx
            lanes_out[4 + w] = fy
        return
    for w in range(4):
        n = p[P.N_TIRES + w]
        if p[P.MIRROR + w] > 0.5:
            lanes_in[4 + w] = -lanes_in[4 + w]
        lanes_in[8 + w] = 0.0
        lanes_in[12 + w] = fz[w] / n if fz[w] > 0.0 else p[P.FZ0 + w] / n
    if p[P.MF_COMBINED] > 0.5:
        mf_combined4(lanes_in, c, lanes_out, work)
    else:
        mf_pure4(lanes_in, c, lanes_out, work)
    for w in range(4):
        n = p[P.N_TIRES + w]
        if fz[w] > 0.0:
            lanes_out[w] = n * lanes_out[w]
            lanes_out[4 + w] = n * (-lanes_out[4 + w] if p[P.MIRROR + w] > 0.5 else lanes_out[4 + w])
        else:
            lanes_out[w] = 0.0
            lanes_out[4 + w] = 0.0


@nb.njit(cache=False, inline='always')
def forces4_lanes(p, fz, lanes_in, lanes_out, moments, vxw, l_in, l_out, work, cl, kernel, with_moments):
    """:func:`forces4` by a steady-state lane ``kernel`` of :mod:`tractionosc.laws.pacejka.mf6_lanes` (an MF 6.x
    file, or any file whose moments enter the plant): ``(F_x, F_y)`` of each position to ``lanes_out`` as there,
    and, ``with_moments``, its ``(M_z, M_y)`` (all its tyres, ISO-W, the right side's mirrored) to ``moments[w]``,
    ``moments[4 + w]``. Inputs as :func:`forces4` (κ, then tan α: the kernels take no tangent); the speed |v_x|
    (the kernels run forwards; the sign of the slips carries the direction); the inflation pressure is in the
    kernels' coefficients ``cl`` (``P.INFLATION`` the same). Camber is 0 (the twin's wheels stay upright) and turn
    slip off. A mirrored file gives ``F_y(α) → −F_y(−α)`` and ``M_z(α) → −M_z(−α)``; F_x and M_y are even in the
    side. A wheel off the ground gets 0 (its lane the static load, to stay finite). ``l_in`` holds 16 floats,
    ``l_out`` 16."""
    for w in range(4):
        n = p[P.N_TIRES + w]
        ta = lanes_in[4 + w]
        l_in[w] = lanes_in[w]
        l_in[4 + w] = -ta if p[P.MIRROR + w] > 0.5 else ta
        l_in[8 + w] = fz[w] / n if fz[w] > 0.0 else p[P.FZ0 + w] / n
        l_in[12 + w] = abs(vxw[w])
    kernel(l_in, cl, l_out, work)
    for w in range(4):
        n = p[P.N_TIRES + w]
        loaded = fz[w] > 0.0
        sign = -1.0 if p[P.MIRROR + w] > 0.5 else 1.0
        lanes_out[w] = n * l_out[w] if loaded else 0.0
        lanes_out[4 + w] = n * sign * l_out[4 + w] if loaded else 0.0
        if with_moments:
            moments[w] = n * sign * l_out[8 + w] if loaded else 0.0
            moments[4 + w] = n * l_out[12 + w] if loaded else 0.0


# ---- the tyre kernels the plant is compiled with (one per module: :mod:`.compiled`, :func:`kernel_name`) ------
# ``c`` the MF 5.2 coefficients (``P.MF_OFF``), ``cl`` the lane kernels' (``P.LANES_OFF``).
#: the tyre kernels by number: the compiled module's constant ``TYRES`` picks one (:func:`tyres`)
KERNELS = ("mf52", "mf52_moments_combined", "mf52_moments_pure", "mf6_combined", "mf6_pure", "mf6_moments_combined",
           "mf6_moments_pure")
#: each lane kernel's function of :mod:`tractionosc.laws.pacejka.mf6_lanes` and whether it gives the moments
LANE_KERNELS = {"mf52_moments_combined": ("mf52_combined4", True), "mf52_moments_pure": ("mf52_pure4", True),
                 "mf6_combined": ("mf6_forces_combined4", False), "mf6_pure": ("mf6_forces_pure4", False),
                 "mf6_moments_combined": ("mf6_combined4", True), "mf6_moments_pure": ("mf6_pure4", True)}


def lane_kernel(name: str):
    """``(function, with_moments)`` of the lane kernel ``name`` of :data:`LANE_KERNELS`."""
    function, with_moments = LANE_KERNELS[name]
    return getattr(mf6_lanes, function), with_moments


def tyres(kind, p, fz, lanes_in, lanes_out, moments, vxw, l_in, l_out, work, mf_in, mf_out, c, cl):
    """The tyre kernel number ``kind`` of :data:`KERNELS`. In compiled code ``kind`` is a compile-time constant and
    the overload below types that kernel alone, so a module compiles one; this body is the uncompiled form
    (``NUMBA_DISABLE_JIT=1``, the benchmark's baseline)."""
    name = KERNELS[kind]
    if name == "mf52":
        forces4(p, fz, lanes_in, lanes_out, work, vxw, mf_in, mf_out, c)
        return
    forces4_lanes(p, fz, lanes_in, lanes_out, moments, vxw, l_in, l_out, work, cl, *lane_kernel(name))


@overload(tyres, inline='always')
def _tyres(kind, p, fz, lanes_in, lanes_out, moments, vxw, l_in, l_out, work, mf_in, mf_out, c, cl):
    if not isinstance(kind, types.IntegerLiteral):
        raise TypingError("tire.tyres needs its kernel number as a compile-time constant")
    name = KERNELS[kind.literal_value]
    if name == "mf52":
        def mf52(kind, p, fz, lanes_in, lanes_out, moments, vxw, l_in, l_out, work, mf_in, mf_out, c, cl):
            forces4(p, fz, lanes_in, lanes_out, work, vxw, mf_in, mf_out, c)
        return mf52
    kernel_fn, with_moments = lane_kernel(name)

    def lanes(kind, p, fz, lanes_in, lanes_out, moments, vxw, l_in, l_out, work, mf_in, mf_out, c, cl):
        forces4_lanes(p, fz, lanes_in, lanes_out, moments, vxw, l_in, l_out, work, cl, kernel_fn, with_moments)
    return lanes


def kernel_name(p) -> str:
    """The tyre kernel a parameter vector asks for (of :data:`KERNELS`): ``mf52`` (the MF 5.2 forces of
    :func:`forces4`), else a lane kernel: ``mf52_moments_combined``, ``mf6_pure``, ``mf6_moments_combined`` …"""
    if p[P.LANES_ON] < 0.5:
        return "mf52"
    family = "mf6" if p[P.LANES_MF6] > 0.5 else "mf52"
    moments = "_moments" if p[P.MOMENTS_ON] > 0.5 else ""
    return f"{family}{moments}_{'combined' if p[P.MF_COMBINED] > 0.5 else 'pure'}"


@nb.njit(cache=False, inline='always')
def vertical(p, w, e, de):
    """``(F_z, F_spring)`` of position ``w``: total radial force and its spring part (N)."""
    fk = p[P.FZ0 + w] + p[P.KT + w] * e
    if fk <= 0.0:
        return 0.0, 0.0
    fz = fk + p[P.CT + w] * de
    return (fz if fz > 0.0 else 0.0), fk


@nb.njit(cache=False, inline='always')
def radial_energy(p, w, e):
    """Potential of the one-sided radial spring, zero at the static deflection."""
    k = p[P.KT + w]
    f0 = p[P.FZ0 + w]
    if f0 + k * e <= 0.0:
        return -f0 * f0 / (2.0 * k)
    return f0 * e + 0.5 * k * e * e


@nb.njit(cache=False, inline='always')
def radii(p, w, deflection):
    """``(R_e, R_l)`` of position ``w`` at its radial ``deflection`` (m): with ``mechanisms.load_dependent_radius``
    the effective rolling radius of MF-Tyre 5.2 / PAC2002 (Pacejka & Besselink, *Tire and Vehicle Dynamics*, 3rd
    ed., §7.2.4; the TNO MF-Tyre 5.2 equation manual), ``R_e = R0 − ρ_Fz0 (D_reff atan(B_reff ρ_d) + F_reff ρ_d)``
    with ``ρ_d = ρ/ρ_Fz0``, and the loaded radius ``R_l = R0 − ρ`` (ρ ≥ 0: a tyre off the road has both at R0);
    otherwise ``rolling_radius`` for both."""
    if p[P.RADIUS_ON] < 0.5:
        return p[P.R_ROLL], p[P.R_ROLL]
    rho = deflection if deflection > 0.0 else 0.0
    r0 = p[P.R0]
    rho0 = p[P.RHO_FZ0]
    rd = rho / rho0 if rho0 > 0.0 else 0.0
    return r0 - rho0 * (p[P.DREFF] * math.atan(p[P.BREFF] * rd) + p[P.FREFF] * rd), r0 - rho


def pack_parameters(p, bp, tyre) -> None:
    """The tyres' and wheels' entries of ``p`` for the ``.tir`` file's data ``tyre`` (:func:`.build.tire_data`):
    per wheel position its number of tyres (dual at an axle that has them), radial rate and damping, static load
    (the spring's preload and the corner's unsprung weight: :func:`.chassis.pack_parameters` and
    :func:`.suspension.pack_parameters` first), the wheel centre's longitudinal compliance, the wheel's inertia,
    the mirrored side; the relaxation's and the slip's numerical floors; which kernel runs (MF 5.2 or the lanes)
    and the load-dependent radii."""
    t, s, nu, mech = bp.tire, bp.suspension, bp.numerics, bp.mechanisms
    per_tyre = np.repeat([2.0 if bp.dual_tires(axle) else 1.0 for axle in ("front", "rear")], 2)
    p[P.N_TIRES:P.N_TIRES + 4] = per_tyre
    p[P.KT:P.KT + 4] = t.vertical_stiffness * per_tyre
    p[P.CT:P.CT + 4] = t.vertical_damping * per_tyre
    p[P.FZ0:P.FZ0 + 4] = p[P.FS0:P.FS0 + 4] + p[P.HUB_M:P.HUB_M + 4] * p[P.G]
    p[P.HUB_K:P.HUB_K + 4] = t.longitudinal_stiffness * per_tyre
    p[P.HUB_C:P.HUB_C + 4] = s.longitudinal_damping * per_tyre
    p[P.J_WHEEL:P.J_WHEEL + 4] = [t.front_wheel_inertia] * 2 + [t.rear_wheel_inertia] * 2
    p[P.R_ROLL] = t.rolling_radius
    p[P.F_RR] = t.rolling_resistance
    p[P.MIRROR:P.MIRROR + 4] = [0.0, 1.0, 0.0, 1.0] if tyre.side == "LEFT" else [1.0, 0.0, 1.0, 0.0]
    p[P.SIGMA_MIN], p[P.KAPPA_LIM], p[P.TANALPHA_LIM] = (nu.relaxation_length_floor, nu.slip_windup_limit,
                                                         nu.slip_angle_windup_limit)
    p[P.C_LOWSPEED:P.C_LOWSPEED + 4] = t.low_speed_damping * per_tyre
    p[P.V_DAMP] = nu.low_speed_damping_window
    p[P.V_LOW] = nu.slip_speed_floor
    p[P.MF_COMBINED] = 1.0 if tyre.combined else 0.0
    # the MF 5.2 kernel of formulas.py where it suffices (forces alone: the calibrated twin's path, unchanged);
    # the steady-state lane kernels for an MF 6.x file or where the moments enter
    p[P.LANES_ON] = 1.0 if (tyre.mf6 or mech.tyre_moments) else 0.0
    p[P.LANES_MF6] = 1.0 if tyre.mf6 else 0.0
    p[P.MOMENTS_ON] = 1.0 if mech.tyre_moments else 0.0
    p[P.INFLATION] = tyre.pressure
    p[P.RADIUS_ON] = 1.0 if mech.load_dependent_radius else 0.0
    p[P.R0] = t.unloaded_radius
    p[P.BREFF], p[P.DREFF], p[P.FREFF] = tyre.radius[:3]
    # the file's nominal deflection with the twin's own radial stiffness per tyre: ρ/ρ_Fz0 is then the spring's
    # share of the load over FNOMIN, as in the file's fit
    p[P.RHO_FZ0] = tyre.radius[3] / t.vertical_stiffness if tyre.radius[3] > 0 else 0.0
