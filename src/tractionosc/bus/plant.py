"""The bus twin's plant ``f(t, x, u, p)``: the subsystems of this package assembled (SPEC §6).

:func:`plant_into` fills the derivatives ``dy`` and the plant's outputs from the state ``y``, the parameters ``p``
and the signal vector ``u`` (:data:`.layout.U`: steering command, friction brake commands per wheel, air-gap
torque command per motor) that the controllers of :mod:`.controllers` write; :mod:`.compiled` composes them
into the ``rhs``, ``jac`` and ``outputs`` the integration loop of :mod:`tractionosc.integrators.loop`
calls. :func:`events` and :func:`energy` are the plant's. States, parameters and outputs are addressed through
:mod:`.layout`. Two states accumulate energy: ``WORK`` (motor shaft power, work of the road
profile on the tyres, and the power of the ride model's inertial coupling terms) and
``DISSIPATED`` (tyre slip, brakes, rolling resistance, drag, all dampers, reducer mesh losses), so the power balance
``ΔE = W − D`` is checked to the solver's tolerance (:func:`energy`).

Flow inside one evaluation: wheel loads (suspension, road, radial tyre) → contact kinematics and transient
slip → tyre forces → motors (current loop on the command), brakes, drive lines, wheel spin → chassis.
"""

from __future__ import annotations

import math

import numba as nb

from ..laws.pacejka.mf6_lanes import LANE_WORK as LANE_WORK6
from ..laws.pacejka.mf_kernel import LANE_WORK
from . import brakes, chassis, drive, layout, suspension, tire
from .layout import MOTOR_COMMAND, M, O, P, S, U, block_ends, named_indices
from .road_kernel import effective_road


_WORK = max(LANE_WORK, LANE_WORK6)  # the four-point kernels' work array (either kind)

#: The plant's work array, block by block (length; what it holds): per wheel unless said; each block a slice
#: ``scratch[W.NAME:W_END.NAME]`` of the caller's array (the plant allocates nothing).
SCRATCH_BLOCKS: tuple[tuple[str, int, str], ...] = (
    ("MF_IN", 4, "the relaxation lengths' Magic Formula call: its inputs"),
    ("MF_OUT", 2, "and its outputs"),
    ("FXB", 4, "tyre force along the body's x (tilted contact included)"),
    ("FYB", 4, "tyre force along the body's y"),
    ("FHUB", 4, "wheel-centre compliance force"),
    ("HUB_V", 4, "wheel-centre velocity relative to the body"),
    ("FZ", 4, "vertical tyre force"),
    ("FS", 4, "suspension spring force (with the links' force pair)"),
    ("WHEEL_TORQUE", 4, "drive and brake torque on the wheel"),
    ("F_TILT", 4, "the contact force's component along the road (tilted contact)"),
    ("SPRING_RATE", 4, "the spring's extension rate (the links' force pair works on it)"),
    ("F_ARB", 4, "anti-roll bar force at each corner"),
    ("M_ARB_AXLE", 2, "anti-roll moment per axle"),
    ("R_EFF", 4, "effective rolling radius (tire.radii)"),
    ("R_ARM", 4, "loaded radius, the torque arm"),
    ("LANES_IN", 16, "the four wheels' Magic Formula inputs (tire.forces4)"),
    ("LANES_OUT", 8, "and forces"),
    ("COS_W", 4, "steer rotation, from the first pass over the wheels to the second"),
    ("SIN_W", 4, ""),
    ("VX_W", 4, "contact velocity, wheel frame"),
    ("VY_W", 4, ""),
    ("SLIP_W", 4, "slip velocity omega r_e - v_x"),
    ("DU_W", 4, "contact deflection rates"),
    ("DV_W", 4, ""),
    ("LANE_WORK", _WORK, "the four-point kernels' work array"),
    ("L_IN", 16, "the steady-state lane kernels' inputs (tire.forces4_lanes)"),
    ("L_OUT", 16, "and outputs"),
    ("MOMENTS", 8, "M_z, M_y per wheel"),
    ("RELAX_OUT", 3, "the relaxation lengths' lane kernel's outputs"),
)
W = named_indices("W", tuple((name, n) for name, n, _ in SCRATCH_BLOCKS))
W_END = block_ends(W)
#: Length of the work array :func:`plant_into` slices its per-wheel vectors from.
SCRATCH = W.SIZE


# Compiled without numba's reference counting (``_nrt=False``): every array here is a view of the caller's,
# and the counting of those views (an atomic increment and decrement per slice and per call) was 46 % of an
# evaluation's time (perf, straight-accel-dry). Without it the function cannot allocate: the caller gives
# ``scratch`` (:data:`SCRATCH` floats). See docs/decisions.md, "The hot path without reference counting".
@nb.njit(cache=False, _nrt=False)
def plant_into(t, y, u, p, dy, out, scratch, outputs, tyres):
    """Derivatives ``dy`` and plant outputs ``out`` at ``(t, y)`` with the controllers' signals ``u``, its work
    array ``scratch`` given by the caller; the outputs ``out`` are written only when ``outputs`` is non-zero (the
    steps need the derivatives alone, and the outputs' slip angles cost five ``atan2`` an evaluation).
    ``outputs`` is a float, not a bool: numba compiles a separate specialisation for each literal
    ``True``/``False`` a caller passes, and the plant twice cost 5–8 s of cold start. ``tyres`` is the tyre
    kernel's number (:data:`.tire.KERNELS`), a compile-time constant: each compiled module (:mod:`.compiled`)
    passes its own, so the MF 5.2 twin compiles none of the MF 6 kernels."""
    nb.literally(tyres)
    vx = y[S.VX]
    vy = y[S.VY]
    r = y[S.YAW_RATE]
    n_m = layout.n_motors(p)
    mf_in = scratch[W.MF_IN:W_END.MF_IN]
    mf_out = scratch[W.MF_OUT:W_END.MF_OUT]
    fxb = scratch[W.FXB:W_END.FXB]
    fyb = scratch[W.FYB:W_END.FYB]
    fhub = scratch[W.FHUB:W_END.FHUB]
    hub_v = scratch[W.HUB_V:W_END.HUB_V]
    fz = scratch[W.FZ:W_END.FZ]
    fs = scratch[W.FS:W_END.FS]
    wheel_torque = scratch[W.WHEEL_TORQUE:W_END.WHEEL_TORQUE]
    f_tilt = scratch[W.F_TILT:W_END.F_TILT]
    spring_rate = scratch[W.SPRING_RATE:W_END.SPRING_RATE]
    r_eff = scratch[W.R_EFF:W_END.R_EFF]
    r_arm = scratch[W.R_ARM:W_END.R_ARM]
    f_arb = scratch[W.F_ARB:W_END.F_ARB]
    m_arb_axle = scratch[W.M_ARB_AXLE:W_END.M_ARB_AXLE]
    lanes_in = scratch[W.LANES_IN:W_END.LANES_IN]
    lanes_out = scratch[W.LANES_OUT:W_END.LANES_OUT]
    cos_w = scratch[W.COS_W:W_END.COS_W]
    sin_w = scratch[W.SIN_W:W_END.SIN_W]
    vx_w = scratch[W.VX_W:W_END.VX_W]
    vy_w = scratch[W.VY_W:W_END.VY_W]
    slip_w = scratch[W.SLIP_W:W_END.SLIP_W]
    du_w = scratch[W.DU_W:W_END.DU_W]
    dv_w = scratch[W.DV_W:W_END.DV_W]
    lane_work = scratch[W.LANE_WORK:W_END.LANE_WORK]
    l_in = scratch[W.L_IN:W_END.L_IN]
    l_out = scratch[W.L_OUT:W_END.L_OUT]
    moments = scratch[W.MOMENTS:W_END.MOMENTS]
    relax_out = scratch[W.RELAX_OUT:W_END.RELAX_OUT]
    mf_off = int(p[P.MF_OFF])
    coeffs = p[mf_off:]
    lane_coeffs = p[int(p[P.LANES_OFF]):]
    moments_on = p[P.MOMENTS_ON] > 0.5
    mz_sum = 0.0  # the tyres' aligning moments on the body's yaw
    steer_torque = 0.0
    work = 0.0
    diss = 0.0
    # the rear housing's wind-up (issue 24): the links' torque t_link on the housing's pitch relative to the body;
    # the rear wheels' drive and brake torques react on the housing, whose rate the drive lines and brakes see
    i_wu = layout.windup_state(p)
    windup_rate = 0.0
    t_link = 0.0
    housing = 0.0  # sum of the torques on the housing (drive reactions, brakes, links)
    if i_wu > 0:
        windup_rate = y[i_wu + 1]
        rel_rate = windup_rate - y[S.PITCH_RATE]
        t_link = p[P.WINDUP_K] * (y[i_wu] - y[S.PITCH]) + p[P.WINDUP_C] * rel_rate
        housing = -t_link
        diss += p[P.WINDUP_C] * rel_rate * rel_rate
        # the links pass the couple to the body as their force pair (below), not onto its pitch: the power of the
        # torque at the body's pitch rate is theirs
        work -= t_link * y[S.PITCH_RATE]

    # ---- steering ------------------------------------------------------------------------
    delta = y[S.STEER]
    d_left, d_right = chassis.ackermann(p, delta)

    # ---- suspension, anti-roll, radial tyres -------------------------------------------------
    m_arb = suspension.antiroll(p, y, f_arb, m_arb_axle)
    for w in range(4):
        f, d, dd = suspension.spring_force(p, y, w)
        fs[w] = f
        spring_rate[w] = dd
        diss += p[P.C_SUSP + w] * dd * dd
    for w in range(4):
        track = w % 2
        s_road = y[S.DIST] + p[P.ROAD_AHEAD + w]
        zr, slope, beta = effective_road(p, track, s_road)
        dzr = slope * vx
        zw, vw = suspension.unsprung_at_tire(p, y, w)
        e = zr - zw
        de = dzr - vw
        f_total, f_spring = tire.vertical(p, w, e, de)
        fz[w] = f_total
        work += f_total * dzr
        # tilted contact (issue 24): the force normal to the effective road plane has a component −F_z β along the
        # road, on the wheel centre; its power at the centre's velocity is the road's work against the climb
        f_tilt[w] = -f_total * beta if p[P.TILT] > 0.5 else 0.0
        diss += (f_total - f_spring) * de
        deflection = p[P.FZ0 + w] / p[P.KT + w] + e
        r_eff[w], r_arm[w] = tire.radii(p, w, deflection)
        if outputs != 0.0:
            out[O.TIRE_DEFLECTION + w] = deflection

    # ---- tyres, wheels, drive lines -------------------------------------------------------
    # in two passes around one four-wheel Magic Formula call (tire.forces4): its atan/sin/cos run four at a time
    for w in range(4):
        delta_w = 0.0
        if p[P.STEERED + w] > 0.5:
            delta_w = d_left if w % 2 == 0 else d_right
        c, s = tire.steer_rotation(delta_w)
        vxw, vyw = tire.contact_velocity(p, y, w, c, s)
        n_t = p[P.N_TIRES + w]
        sk, sa = tire.relaxation(p, fz[w] / n_t, mf_in, mf_out, coeffs, p[P.HUB_K + w] / n_t, lane_coeffs, relax_out)
        u_c = y[S.TIRE_U + w]  # contact deflections
        v_c = y[S.TIRE_V + w]
        slip_v = y[S.OMEGA + w] * r_eff[w] - vxw
        du, dv = tire.slip_rates(p, u_c, v_c, sk, sa, slip_v, vxw, vyw)
        dy[S.TIRE_U + w] = du
        dy[S.TIRE_V + w] = dv
        cos_w[w], sin_w[w], vx_w[w], vy_w[w], slip_w[w], du_w[w], dv_w[w] = c, s, vxw, vyw, slip_v, du, dv
        lanes_in[w] = u_c / sk  # kappa
        lanes_in[4 + w] = v_c / sa  # tan α (forces4 takes the atan, four at a time)
    tire.tyres(tyres, p, fz, lanes_in, lanes_out, moments, vx_w, l_in, l_out, lane_work, mf_in, mf_out, coeffs,
               lane_coeffs)
    for w in range(4):
        c, s, vxw, vyw, slip_v, du, dv = cos_w[w], sin_w[w], vx_w[w], vy_w[w], slip_w[w], du_w[w], dv_w[w]
        omega = y[S.OMEGA + w]
        on_housing = i_wu > 0 and w >= 2
        omega_h = omega - windup_rate if on_housing else omega  # the wheel's speed relative to its bearings
        fx = lanes_out[w]
        fy = lanes_out[4 + w]
        if fz[w] > 0.0:
            dfx, dfy = tire.low_speed_damping(p, w, vxw, du, dv)
            fx += dfx
            fy += dfy
        diss += fx * slip_v - fy * vyw
        fxb[w] = fx * c - fy * s + f_tilt[w]
        fyb[w] = fx * s + fy * c
        if f_tilt[w] != 0.0:
            work += f_tilt[w] * (vx - r * p[P.WY + w] + y[S.HUB_V + w])
        # wheel spin, driven by the drive lines of the wheel's motors
        t_shaft = 0.0
        if p[P.DRIVEN + w] > 0.5:
            for j in range(n_m):
                if layout.motor_wheel(p, j) != w:
                    continue
                m = layout.motor_row(p, j)
                i_tw = layout.twist(p, j)
                i_ro = layout.rotor(p, j)
                i_tq = layout.torque(p, j)
                dtw, dom, dtq, t_j, mesh_loss = drive.rates(p, m, y[i_tw], y[i_ro], y[i_tq], omega_h,
                                                             u[layout.signal(p, MOTOR_COMMAND, j)])
                if on_housing:  # the stator and the gears' reaction: −T_shaft − J_m Ω̇_m (Ω_m the absolute speed)
                    housing -= t_j + p[m + M.J_ROTOR] * dom
                t_shaft += t_j
                diss += mesh_loss
                dy[i_tw] = dtw
                dy[i_ro] = dom
                dy[i_tq] = dtq
                work += y[i_tq] * y[i_ro]
                rel = y[i_ro] / p[m + M.RATIO] - omega_h
                diss += p[m + M.D_SHAFT] * rel * rel
                if outputs != 0.0:
                    out[layout.motor_output(p, 0, j)] = y[i_tq]
                    out[layout.motor_output(p, 1, j)] = y[i_tq] * p[m + M.RATIO]
                    out[layout.motor_output(p, 2, j)] = y[i_tq] / p[m + M.KT_MOTOR]
        t_brake = brakes.friction_torque(p, y[S.BRAKE + w], omega_h)
        if on_housing:
            housing -= t_brake
        r_l = r_arm[w]
        mz_w = 0.0
        if moments_on:
            # the file's M_y (negative rolling forwards) turned with the spin as the coefficient's is; M_z on the
            # body (a steered wheel's through the steering, which holds it). Its power M_z r is booked as the road's
            # work: the contact's spin slip is not a state, so its dissipation cannot be told from it, and M_z r
            # changes sign where the trail does
            t_roll = moments[4 + w] * brakes.sat(omega / p[P.OMEGA_EPS])
            mz_w = moments[w]
            mz_sum += mz_w
            work += mz_w * r
            if p[P.STEERED + w] > 0.5:
                steer_torque += mz_w
        else:
            t_roll = -p[P.F_RR] * fz[w] * r_l * brakes.sat(omega / p[P.OMEGA_EPS])
        diss -= t_brake * omega_h + t_roll * omega
        dy[S.OMEGA + w] = (t_shaft + t_brake + t_roll - r_l * fx) / p[P.J_WHEEL + w]
        # F_x acts on the loaded radius, the slip is measured on the effective one: the power F_x ω (R_e − R_l) of
        # the tread's in-plane shear (not a state of the ring) is booked as work (zero when one radius is used)
        work += fx * omega * (r_eff[w] - r_l)
        dy[S.BRAKE + w] = (u[U.FRICTION + w] - y[S.BRAKE + w]) / p[P.TAU_B]
        wheel_torque[w] = t_shaft + t_brake
        # the rear links' force pair (anti-squat): up on the body, down on the axle, at the spring; its power on the
        # spring's extension rate is the links' work (their kinematics are not states of the twin)
        f_link = suspension.link_force(p, w, fx, r_l, t_link)
        if f_link != 0.0:
            fs[w] += f_link
            work += f_link * spring_rate[w]
        # wheel-centre compliance
        hub_v[w] = y[S.HUB_V + w]
        fhub[w] = p[P.HUB_K + w] * y[S.HUB_X + w] + p[P.HUB_C + w] * hub_v[w]
        diss += p[P.HUB_C + w] * hub_v[w] * hub_v[w]
        if outputs != 0.0:
            out[O.WHEEL_TORQUE + w] = wheel_torque[w]
            out[O.FX + w] = fx
            out[O.FY + w] = fy
            out[O.FZ + w] = fz[w]
            out[O.SLIP + w] = slip_v / max(abs(vxw), p[P.V_LOW])
            out[O.SLIP_ANGLE + w] = math.atan2(vyw, max(abs(vxw), p[P.V_LOW]))
            out[O.SLIDING_VELOCITY + w] = -slip_v
            out[O.MZ + w] = mz_w
            out[O.MY + w] = t_roll

    if i_wu > 0:
        # Ω̇_m computed above is the rotor's absolute acceleration; its state is the speed relative to the stator
        windup_acc = housing / p[P.WINDUP_I]
        dy[i_wu] = windup_rate
        dy[i_wu + 1] = windup_acc
        for j in range(n_m):
            if layout.motor_wheel(p, j) >= 2:
                dy[layout.rotor(p, j)] -= windup_acc

    # ---- chassis ------------------------------------------------------------------------------
    dvx, dvy, dr, ax, ay = chassis.planar(p, vx, vy, r, fxb, fyb, fhub, hub_v, mz_sum)
    drag = p[P.RHO_CDA] * vx * abs(vx)
    diss += drag * vx
    for w in range(4):
        dy[S.HUB_X + w] = hub_v[w]
        dy[S.HUB_V + w] = chassis.hub_acceleration(p, w, fxb[w], fhub[w], ax)
    ddh, ddth, ddphi = chassis.ride(p, fs, m_arb, y[S.PITCH], y[S.ROLL], ax, ay)
    ms_h = p[P.SPRUNG_MASS] * p[P.H_SPRUNG]
    work += -ms_h * ax * y[S.PITCH_RATE] + ms_h * ay * y[S.ROLL_RATE]
    psi = y[S.YAW]
    dy[S.X] = vx * math.cos(psi) - vy * math.sin(psi)
    dy[S.Y] = vx * math.sin(psi) + vy * math.cos(psi)
    dy[S.YAW] = r
    dy[S.VX] = dvx
    dy[S.VY] = dvy
    dy[S.YAW_RATE] = dr
    dy[S.HEAVE] = y[S.HEAVE_RATE]
    dy[S.HEAVE_RATE] = ddh
    dy[S.PITCH] = y[S.PITCH_RATE]
    dy[S.PITCH_RATE] = ddth
    dy[S.ROLL] = y[S.ROLL_RATE]
    dy[S.ROLL_RATE] = ddphi
    for k in range(4):
        dy[S.ZU + k] = y[S.WU + k]
    suspension.unsprung_accelerations(p, fz, fs, f_arb, m_arb_axle, dy)
    dy[S.STEER] = (u[U.STEER_CMD] - delta) / p[P.TAU_STEER]
    dy[S.DIST] = vx
    dy[S.WORK] = work
    dy[S.DISSIPATED] = diss
    if outputs != 0.0:
        out[O.SIDESLIP] = math.atan2(vy, max(abs(vx), p[P.V_LOW]))
        out[O.STEER_ANGLE] = delta
        out[O.STEER_TORQUE] = steer_torque


@nb.njit(cache=False, _nrt=False)
def events(t, y, p, g):
    """Event 0: the bus comes to rest (``vx`` falls through ``V_STOP``), when the scenario asks."""
    g[0] = y[S.VX] - p[P.V_STOP] if p[P.STOP_ON] > 0.5 else 1.0


@nb.njit(cache=False)
def energy(y, p):
    """Mechanical energy of the twin (J), zero at rest in static equilibrium on a flat road.

    Planar kinetic (body, wheel centres, yaw), spin (wheels, rotors), ride kinetic, gravity,
    suspension springs with preload, anti-roll bars, radial tyre springs, hub and drive-line springs.
    The ride coupling's destabilising gravity terms ``−½ m_s g h_s (θ² + φ²)`` are included."""
    g = p[P.G]
    vx = y[S.VX]
    e = 0.5 * p[P.MASS_BODY] * vx * vx + 0.5 * p[P.MASS] * y[S.VY] ** 2 + 0.5 * p[P.IZ] * y[S.YAW_RATE] ** 2
    for w in range(4):
        e += 0.5 * p[P.HUB_M + w] * (vx + y[S.HUB_V + w]) ** 2 + 0.5 * p[P.HUB_K + w] * y[S.HUB_X + w] ** 2
        e += 0.5 * p[P.J_WHEEL + w] * y[S.OMEGA + w] ** 2
    i_wu = layout.windup_state(p)
    windup_rate = y[i_wu + 1] if i_wu > 0 else 0.0
    for j in range(layout.n_motors(p)):
        m = layout.motor_row(p, j)
        spin = y[layout.rotor(p, j)] + (windup_rate if layout.motor_wheel(p, j) >= 2 else 0.0)  # absolute
        e += 0.5 * p[m + M.J_ROTOR] * spin ** 2 + 0.5 * p[m + M.C_SHAFT] * y[layout.twist(p, j)] ** 2
    if i_wu > 0:
        e += 0.5 * p[P.WINDUP_I] * windup_rate ** 2 + 0.5 * p[P.WINDUP_K] * (y[i_wu] - y[S.PITCH]) ** 2
    ms = p[P.SPRUNG_MASS]
    e += 0.5 * ms * y[S.HEAVE_RATE] ** 2 + 0.5 * p[P.IY] * y[S.PITCH_RATE] ** 2 + 0.5 * p[P.IX] * y[S.ROLL_RATE] ** 2
    e += ms * g * y[S.HEAVE] - 0.5 * ms * g * p[P.H_SPRUNG] * (y[S.PITCH] ** 2 + y[S.ROLL] ** 2)
    e += suspension.unsprung_energy(p, y)
    for w in range(4):
        f, d, dd = suspension.spring_force(p, y, w)
        e += 0.5 * p[P.K_SUSP + w] * d * d - p[P.FS0 + w] * d
        s_road = y[S.DIST] + p[P.ROAD_AHEAD + w]
        zr = effective_road(p, w % 2, s_road)[0]
        zw, vw = suspension.unsprung_at_tire(p, y, w)
        e += tire.radial_energy(p, w, zr - zw)
    e += suspension.antiroll_energy(p, y)
    return e
