"""Each subsystem of the bus twin alone, on a rig, against a known answer (SPEC §6).

The compiled subsystem functions are called directly and integrated with SciPy, so a wrong sign or
factor inside one of them shows here rather than somewhere in a 55-state vehicle.
"""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq
from scipy.signal import find_peaks

from tractionosc.bus import brakes, chassis, drive, suspension, tire
from tractionosc.bus.layout import M, P, S, motor_row
from tractionosc.bus.twin import BusTwin
from tractionosc.laws.pacejka.magic_formula import MagicFormulaTire

G = 9.80665


@pytest.fixture(scope="module")
def twin():
    return BusTwin.from_scenario("straight-accel-dry", overrides={"road.mu": 0.8})


@pytest.fixture(scope="module")
def p(twin):
    return twin.p


def _m(p):
    """Row of the first motor (the paper's rear-left drive) in the motor table."""
    return motor_row(p, 0)


def _coeffs(p):
    return p[int(p[P.MF_OFF]):]


# ---- drive line on a locked wheel ------------------------------------------------------------
def test_drive_line_free_vibration_on_a_locked_wheel(p):
    """θ̇ = ω_m/i, J_m ω̇_m = −T_shaft/i: a damped oscillator with ω_n² = c_m/(J_m i²)."""
    q = p.copy()
    q[_m(q) + M.ETA_GEAR] = 1.0  # the classic lossless two-mass oscillator
    p = q

    def f(t, s):
        d_twist, d_omega, *_ = drive.rates(p, _m(p), s[0], s[1], 0.0, 0.0, 0.0)
        return [d_twist, d_omega]

    sol = solve_ivp(f, (0, 2.0), [0.01, 0.0], rtol=1e-10, atol=1e-12, dense_output=True, max_step=1e-3)
    t = np.linspace(0, 2.0, 200001)
    twist = sol.sol(t)[0]
    peaks, _ = find_peaks(twist)
    period = np.diff(t[peaks]).mean()
    j_eq = p[_m(p) + M.J_ROTOR] * p[_m(p) + M.RATIO] ** 2
    wn = math.sqrt(p[_m(p) + M.C_SHAFT] / j_eq)
    zeta = p[_m(p) + M.D_SHAFT] / (2 * math.sqrt(p[_m(p) + M.C_SHAFT] * j_eq))
    assert 2 * math.pi / period == pytest.approx(wn * math.sqrt(1 - zeta**2), rel=1e-4)
    decrement = np.log(twist[peaks[0]] / twist[peaks[1]])
    assert decrement == pytest.approx(2 * math.pi * zeta / math.sqrt(1 - zeta**2), rel=1e-3)


def test_motor_envelope_and_regeneration_limits(p):
    base = p[_m(p) + M.P_PEAK] / p[_m(p) + M.T_PEAK]
    assert drive.traction_limit(p, _m(p), 0.0) == p[_m(p) + M.T_PEAK]
    assert drive.traction_limit(p, _m(p), base) == pytest.approx(p[_m(p) + M.T_PEAK])
    for w in (1.2 * base, 2 * base, 0.99 * p[_m(p) + M.W_MAX]):
        assert drive.traction_limit(p, _m(p), w) * w == pytest.approx(p[_m(p) + M.P_PEAK])
    assert drive.traction_limit(p, _m(p), 1.06 * p[_m(p) + M.W_MAX]) == 0.0
    assert drive.regen_limit(p, _m(p), 0.0) == 0.0  # no regeneration at standstill
    assert drive.regen_limit(p, _m(p), 0.5 * p[_m(p) + M.W_FADE]) == pytest.approx(0.5 * p[_m(p) + M.T_REGEN])
    assert drive.regen_limit(p, _m(p), 3 * base) * 3 * base == pytest.approx(p[_m(p) + M.P_REGEN])


# ---- wheel on a drum ----------------------------------------------------------------------------
def test_wheel_on_a_drum_reaches_the_magic_formula_slip(p, twin):
    """A driven rear wheel on a drum at V: steady state r Fx(κ) = T, with κ the MF root of the file."""
    w, V, fz, torque = 2, 10.0, 50_000.0, 6_000.0
    coeffs = _coeffs(p)
    mf_in, mf_out = np.empty(4), np.empty(2)
    r = p[P.R_ROLL]
    n = p[P.N_TIRES + w]
    sk, sa = tire.relaxation(p, fz / n, mf_in, mf_out, coeffs)

    def f(t, s):
        omega, u = s
        du, _ = tire.slip_rates(p, u, 0.0, sk, sa, omega * r - V, V, 0.0)
        fx, _ = tire.forces(p, w, u / sk, 0.0, fz, mf_in, mf_out, coeffs)
        return [(torque - r * fx) / p[P.J_WHEEL + w], du]

    sol = solve_ivp(f, (0, 5.0), [V / r, 0.0], method="LSODA", rtol=1e-9, atol=1e-12)
    kappa = sol.y[1, -1] / sk
    mf = MagicFormulaTire(twin.params.values.tire.tir_file, mu_road=0.8)
    expected = brentq(lambda k: n * float(mf.fx(k, 0.0, 0.0, fz / n)) - torque / r, 0.0, 0.3)
    assert kappa == pytest.approx(expected, rel=1e-6)
    # and the wheel turns at ω r = V (1 + κ): the transient slip is the ISO slip in steady state
    assert sol.y[0, -1] * r == pytest.approx(V * (1 + expected), rel=1e-6)


def test_contact_deflection_relaxes_over_the_relaxation_length(p):
    """u̇ = v_s − |V| u/σ with a constant slip velocity: u reaches 1 − 1/e of σ v_s/V after σ/V."""
    sk, V, vs = 0.6, 12.0, 0.3
    sol = solve_ivp(lambda t, s: [tire.slip_rates(p, s[0], 0.0, sk, 0.5, vs, V, 0.0)[0]], (0, sk / V), [0.0],
                    rtol=1e-11, atol=1e-14)
    assert sol.y[0, -1] == pytest.approx(sk * vs / V * (1 - math.exp(-1)), rel=1e-7)
    # at standstill the deflection holds: a braked wheel keeps its force
    assert tire.slip_rates(p, 0.01, 0.002, sk, 0.5, 0.0, 0.0, 0.0) == (0.0, 0.0)


def test_right_side_tyres_mirror_the_lateral_force(p):
    coeffs = _coeffs(p)
    mf_in, mf_out = np.empty(4), np.empty(2)
    fx_l, fy_l = tire.forces(p, 0, 0.05, 0.04, 30_000.0, mf_in, mf_out, coeffs)
    fx_r, fy_r = tire.forces(p, 1, 0.05, -0.04, 30_000.0, mf_in, mf_out, coeffs)
    assert fx_r == pytest.approx(fx_l)
    assert fy_r == pytest.approx(-fy_l)
    assert fy_l < 0  # ISO: a positive slip angle (contact moving left) gives a force to the right
    assert tire.forces(p, 0, 0.1, 0.0, 0.0, mf_in, mf_out, coeffs) == (0.0, 0.0)  # no load, no force


# ---- quarter car on a road ---------------------------------------------------------------------
def _quarter_car(p, road, rate):
    """Front-left corner: body share m_b = F_s0/g on the air spring, unsprung mass on the tyre."""
    w = 0
    mb = p[P.FS0 + w] / G
    mu = p[P.M_U]  # the front axle is independent: the corner's own mass

    def f(t, s):
        y = np.zeros(S.SIZE)
        y[S.HEAVE], y[S.HEAVE_RATE], y[S.ZU], y[S.WU] = s
        fs, _, _ = suspension.spring_force(p, y, w)
        fz, _ = tire.vertical(p, w, road(t) - s[2], rate(t) - s[3])
        return [s[1], (fs - mb * G) / mb, s[3], (fz - fs - mu * G) / mu]

    return f, mb, mu


@pytest.mark.parametrize("freq", [1.0, 7.0])
def test_quarter_car_transmissibility_matches_the_linear_transfer_function(p, freq):
    amp, w = 1e-3, 2 * math.pi * freq
    f, mb, mu = _quarter_car(p, lambda t: amp * math.sin(w * t), lambda t: amp * w * math.cos(w * t))
    t_end = 12.0
    sol = solve_ivp(f, (0, t_end), [0, 0, 0, 0], rtol=1e-9, atol=1e-12, dense_output=True, max_step=0.002)
    t = np.linspace(t_end - 4.0, t_end, 40001)
    body = sol.sol(t)[0]
    ks, cs, kt, ct = p[P.K_SUSP], p[P.C_SUSP], p[P.KT], p[P.CT]
    M = np.diag([mb, mu])
    K = np.array([[ks, -ks], [-ks, ks + kt]])
    C = np.array([[cs, -cs], [-cs, cs + ct]])
    x = np.linalg.solve(-w**2 * M + 1j * w * C + K, np.array([0, kt + 1j * w * ct]))
    assert (body.max() - body.min()) / 2 == pytest.approx(abs(x[0]) * amp, rel=0.01)


def test_quarter_car_loses_contact_without_pulling(p):
    """A 5 cm road wave at the wheel-hop frequency lifts the tyre: F_z reaches zero, never below."""
    amp, w = 0.05, 2 * math.pi * 7.5
    f, _, _ = _quarter_car(p, lambda t: amp * math.sin(w * t), lambda t: amp * w * math.cos(w * t))
    sol = solve_ivp(f, (0, 3.0), [0, 0, 0, 0], rtol=1e-8, atol=1e-11, max_step=5e-4)
    fz = np.array([tire.vertical(p, 0, amp * math.sin(w * t) - s[2], amp * w * math.cos(w * t) - s[3])[0]
                   for t, s in zip(sol.t, sol.y.T)])
    assert np.all(np.isfinite(sol.y)) and fz.min() == 0.0 and np.mean(fz == 0.0) > 0.05


# ---- chassis under given forces --------------------------------------------------------------------
def test_chassis_steady_turn_and_newton(p):
    m, a, b = p[P.MASS], p[P.WX], -p[P.WX + 2]
    vx, R = 10.0, 50.0
    r = vx / R
    f_total = m * vx * r
    f_front, f_rear = f_total * b / (a + b), f_total * a / (a + b)
    fyb = np.array([f_front / 2, f_front / 2, f_rear / 2, f_rear / 2])
    drag = p[P.RHO_CDA] * vx * vx
    fxb = np.full(4, drag / 4)
    dvx, dvy, dr, ax, ay = chassis.planar(p, vx, 0.0, r, fxb, fyb, fxb.copy(), np.zeros(4))
    assert (dvx, dvy, dr) == pytest.approx((0.0, 0.0, 0.0), abs=1e-12)
    assert ay == pytest.approx(vx * r)
    # a longitudinal push with the wheel centres carried along: the whole mass accelerates at ΣF/m
    fxb = np.full(4, 2000.0)
    ax = np.sum(fxb) / m
    fhub = fxb - p[P.HUB_M:P.HUB_M + 4] * ax
    dvx, *_ = chassis.planar(p, 0.0, 0.0, 0.0, fxb, np.zeros(4), fhub, np.zeros(4))
    assert dvx == pytest.approx(ax)
    assert chassis.hub_acceleration(p, 2, fxb[2], fhub[2], dvx) == pytest.approx(0.0, abs=1e-12)


def test_body_rolls_out_of_a_left_turn_to_the_static_roll_angle(p):
    """With unsprung parts held: (Σ k_i y_i² + K_f + K_r − m_s g h_s) φ = m_s h_s a_y, φ > 0 (left side up)."""
    ay = 2.0
    ms, hs = p[P.SPRUNG_MASS], p[P.H_SPRUNG]
    k_roll = sum(p[P.K_SUSP + w] * p[P.SY + w] ** 2 for w in range(4)) + p[P.ARB] + p[P.ARB + 1]
    phi = ms * hs * ay / (k_roll - ms * G * hs)
    y = np.zeros(S.SIZE)
    y[S.ROLL] = phi
    fs = np.array([suspension.spring_force(p, y, w)[0] for w in range(4)])
    m_arb = suspension.antiroll(p, y, np.zeros(4), np.zeros(2))
    ddh, ddth, ddphi = chassis.ride(p, fs, m_arb, 0.0, phi, 0.0, ay)
    assert phi > 0 and (ddh, ddth, ddphi) == pytest.approx((0, 0, 0), abs=1e-9)
    # the left springs extend: their force on the body drops, the inner wheels unload
    assert fs[0] < p[P.FS0] and fs[2] < p[P.FS0 + 2]


# ---- brakes, regeneration, traction control, driver ------------------------------------------------
def test_blending_splits_the_rear_demand_between_motor_and_friction(p):
    q = p.copy()
    omega_m = 200.0
    available, at_wheel = brakes.regen_available(q, _m(q), omega_m)
    assert at_wheel == pytest.approx(available * q[_m(q) + M.RATIO])
    assert available == drive.regen_limit(q, _m(q), omega_m)
    for pedal in (0.05, 0.5, 1.0):
        fric, regen = brakes.demands(q, brakes.BLENDED, pedal, 2, at_wheel)
        assert fric + regen == pytest.approx(pedal * q[P.TB_MAX + 2])
        assert regen <= at_wheel + 1e-9
    assert brakes.demands(q, brakes.BLENDED, 0.5, 0, 0.0) == (0.5 * q[P.TB_MAX], 0.0)  # an undriven wheel: friction only
    assert brakes.demands(q, brakes.REGEN, 0.5, 2, at_wheel) == (0.0, pytest.approx(0.5 * at_wheel))
    assert brakes.demands(q, brakes.REGEN, 0.5, 0, 0.0) == (0.0, 0.0)
    assert brakes.demands(q, brakes.MECHANICAL, 0.5, 3, at_wheel) == (0.5 * q[P.TB_MAX + 3], 0.0)
    # two motors on a wheel share its regenerative torque in proportion to their limits
    assert brakes.motor_regen(900.0, 100.0, 300.0) == pytest.approx(300.0)
    assert brakes.motor_regen(900.0, 0.0, 0.0) == 0.0
    # friction torque opposes the spin and is continuous through zero
    assert brakes.friction_torque(q, 1000.0, 5.0) == -1000.0
    assert brakes.friction_torque(q, 1000.0, 0.0) == 0.0
    assert brakes.friction_torque(q, 1000.0, -0.5 * q[P.OMEGA_EPS]) == pytest.approx(500.0)


def test_traction_control_cuts_torque_above_the_slip_threshold(twin):
    from tractionosc.bus.controllers import traction_control as tcs
    from tractionosc.bus.layout import controller_slots

    p = twin.p
    c = controller_slots(p, twin.chain.index("traction_control"))[0]
    threshold, gain = p[c + tcs.Q.THRESHOLD], p[c + tcs.Q.GAIN]
    y = twin.y0.copy()
    y[S.OMEGA:S.OMEGA + 4] = 20.0
    assert tcs.factor(p, c, y, 2) == 1.0
    y[S.OMEGA + 2] = 20.0 * (1 + threshold + 0.1)
    assert tcs.factor(p, c, y, 2) == pytest.approx(1 - gain * 0.1)
    y[S.OMEGA + 2] = 20.0 * (1 + threshold + 2 / gain)
    assert tcs.factor(p, c, y, 2) == 0.0  # cut to nothing, never negative


def test_ackermann_turns_the_inner_wheel_more(p):
    d_fl, d_fr = chassis.ackermann(p, 0.1)
    L, track = p[P.WHEELBASE], p[P.WY] - p[P.WY + 1]
    assert d_fl > 0.1 > d_fr > 0
    # both wheels aim at the same turn centre on the rear axle line
    assert L / math.tan(d_fl) + track / 2 == pytest.approx(L / math.tan(d_fr) - track / 2)


# ---- a §2 law in place of the .tir file ----------------------------------------------------------
def test_wheel_on_a_drum_with_a_section_2_law():
    """rational law (eq. 7 corrected) as the tyre: steady state r (F_z/F_z0) F_law(κ) = T."""
    from tractionosc.bus.scenario import parse_scenario
    from tractionosc.laws import make_law

    sc = parse_scenario({"scenario": {"id": "law", "t_end": "1 s", "road_profile": "flat"},
                         "tire_law": {"law": "rational", "mu_p": 0.6, "s_p": 0.08, "fz": "57 kN"}}, source="test")
    twin = BusTwin.from_scenario(sc)
    p = twin.p
    assert p[P.LAW_ON] == 1.0
    w, V, fz, torque = 2, 10.0, 50_000.0, 6_000.0
    coeffs = _coeffs(p)
    mf_in, mf_out = np.empty(4), np.empty(2)
    r = p[P.R_ROLL]
    sk = 0.5

    def f(t, s):
        omega, u = s
        du, _ = tire.slip_rates(p, u, 0.0, sk, 0.5, omega * r - V, V, 0.0)
        fx, _ = tire.forces(p, w, u / sk, 0.0, fz, mf_in, mf_out, coeffs, V)
        return [(torque - r * fx) / p[P.J_WHEEL + w], du]

    sol = solve_ivp(f, (0, 5.0), [V / r, 0.0], method="LSODA", rtol=1e-10, atol=1e-12)
    law = make_law("rational", {"mu_p": 0.6, "s_p": 0.08, "fz": 57_000.0})
    scale = fz / 57_000.0  # the law's own reference load
    expected = brentq(lambda k: scale * float(law(k)) - torque / r, 0.0, 0.08)
    assert sol.y[1, -1] / sk == pytest.approx(expected, rel=1e-5)
    # the friction ellipse removes lateral force at the law's peak
    _, fy_free = tire.forces(p, w, 0.0, 0.05, fz, mf_in, mf_out, coeffs, V)
    _, fy_peak = tire.forces(p, w, 0.08, 0.05, p[P.FZ0 + w], mf_in, mf_out, coeffs, V)
    assert abs(fy_free) > 1000 and abs(fy_peak) < 1e-3 * abs(fy_free)


def test_a_speed_law_drives_the_whole_twin():
    from tractionosc.bus.layout import S as St
    from tractionosc.bus.scenario import parse_scenario

    sc = parse_scenario({"scenario": {"id": "law", "t_end": "4 s", "initial_speed": "10 km/h"},
                         "driver": {"table": [["0 s", 0.0, 0.0], ["0.5 s", 0.6, 0.0]]},
                         "tire_law": {"law": "stribeck-poly", "k": 40000.0, "V21": "0.5 m/s", "V22": "0.9 m/s"}},
                        source="test")
    twin = BusTwin.from_scenario(sc)
    t, y, *_ = twin.integrate()
    assert np.all(np.isfinite(y)) and y[-1, St.VX] > 10 / 3.6
    e = twin.energy(y)
    work, diss = y[:, St.WORK] - y[0, St.WORK], y[:, St.DISSIPATED] - y[0, St.DISSIPATED]
    assert abs((e[-1] - e[0]) - (work[-1] - diss[-1])) < 1e-4 * (np.abs(np.diff(y[:, St.WORK])).sum() + diss[-1])


@pytest.mark.parametrize("table, needle", [({"mu_p": 0.6}, "tire_law.law"), ({"law": "brake-poly"}, "tire_law.law"),
                                           ({"law": "nope"}, "tire_law.law"),
                                           ({"law": "rational", "mu_p": -1, "s_p": 0.1}, "tire_law")])
def test_bad_tire_law_tables(table, needle):
    from tractionosc.bus.scenario import parse_scenario
    from tractionosc.errors import UserInputError

    with pytest.raises(UserInputError, match=needle.replace(".", r"\.")):
        parse_scenario({"scenario": {"id": "x", "t_end": "1 s"}, "tire_law": table}, source="f.toml")


def test_reducer_efficiency_follows_the_power_flow(p):
    """Wheel held at a constant speed, constant motor torque: T_shaft = η i T_m when motoring,
    T_shaft = i T_m / η when the wheel drives the motor (regeneration); the loss is P (f − 1) ≥ 0."""
    omega_w = 20.0
    for torque in (300.0, -300.0):
        def f(t, s):
            d_twist, d_omega, *_ = drive.rates(p, _m(p), s[0], s[1], torque, omega_w, torque)
            return [d_twist, d_omega]

        sol = solve_ivp(f, (0, 20.0), [0.0, omega_w * p[_m(p) + M.RATIO]], method="LSODA", rtol=1e-11, atol=1e-12)
        twist, omega_m = sol.y[:, -1]
        t_shaft = drive.shaft_torque(p, _m(p), twist, omega_m, omega_w)
        eta = p[_m(p) + M.ETA_GEAR]
        expected = eta * p[_m(p) + M.RATIO] * torque if torque > 0 else p[_m(p) + M.RATIO] * torque / eta
        assert t_shaft == pytest.approx(expected, rel=1e-6)
        factor, loss = drive.efficiency_factor(p, _m(p), t_shaft, omega_m)
        assert loss == pytest.approx(abs(t_shaft * omega_m / p[_m(p) + M.RATIO]) * (1 - eta) / (eta if torque > 0 else 1.0),
                                     rel=1e-6)
        assert loss > 0


def test_brake_characteristic_of_eq_20():
    """With [brake_law] the friction torque is −T_b M_k(ω)/M_k(ω₁) (eq. 20, corrected), held beyond ω₂."""
    from tractionosc.bus.scenario import parse_scenario
    from tractionosc.laws import make_law

    sc = parse_scenario({"scenario": {"id": "b", "t_end": "1 s", "road_profile": "flat"},
                         "brake_law": {"law": "brake-poly", "k": 2.0, "omega1": "6 rad/s", "omega2": "10 rad/s"}},
                        source="test")
    p = BusTwin.from_scenario(sc).p
    law = make_law("brake-poly", {"k": 2.0, "omega1": 6.0, "omega2": 10.0})
    for w in (0.0, 1.0, 6.0, 8.0, 10.0, -7.0):
        expected = -1000.0 * float(law(w)) / float(law(6.0))
        assert brakes.friction_torque(p, 1000.0, w) == pytest.approx(expected, rel=1e-12, abs=1e-12)
    assert brakes.friction_torque(p, 1000.0, 30.0) == pytest.approx(brakes.friction_torque(p, 1000.0, 10.0))
    assert brakes.friction_torque(p, 1000.0, 6.0) == pytest.approx(-1000.0)  # T_b is the torque at ω₁
    # a braking run with the characteristic closes its power balance
    from tractionosc.bus.layout import S as St

    sc = parse_scenario({"scenario": {"id": "b", "t_end": "6 s", "initial_speed": "30 km/h", "road_profile": "flat"},
                         "driver": {"brake_mode": "mechanical", "table": [["0 s", 0.0, 0.0], ["0.5 s", 0.0, 0.4]]},
                         "brake_law": {"k": 1.0, "omega1": "12 rad/s", "omega2": "20 rad/s"}}, source="test")
    twin = BusTwin.from_scenario(sc)
    t, y, *_ = twin.integrate()
    assert np.all(np.isfinite(y)) and y[-1, St.VX] < y[0, St.VX]
    assert twin.power_balance(y)["power_balance_residual"] < 1e-4


def test_only_eq_20_is_a_brake_law():
    from tractionosc.bus.scenario import parse_scenario
    from tractionosc.errors import UserInputError

    with pytest.raises(UserInputError, match="brake_law.law"):
        parse_scenario({"scenario": {"id": "x", "t_end": "1 s"}, "brake_law": {"law": "coulomb"}}, source="f")
    with pytest.raises(UserInputError, match="omega2"):
        parse_scenario({"scenario": {"id": "x", "t_end": "1 s"},
                        "brake_law": {"k": 1.0, "omega1": 5.0, "omega2": 20.0}}, source="f")


def test_wheel_with_its_drive_on_a_drum(p, twin):
    """Rotor, reducer, drive line, wheel and tyre on a drum at 8 m/s with a constant air-gap torque:
    steady state T_shaft = η i T_m and r F_x(κ) = T_shaft, κ the Magic Formula root."""
    w, V, fz, t_motor = 2, 8.0, 56_000.0, 250.0
    coeffs = _coeffs(p)
    mf_in, mf_out = np.empty(4), np.empty(2)
    r = p[P.R_ROLL]
    sk, sa = tire.relaxation(p, fz / p[P.N_TIRES + w], mf_in, mf_out, coeffs, p[P.HUB_K + w] / p[P.N_TIRES + w])

    def f(t, s):
        twist, omega_m, omega, u = s
        d_twist, d_omega_m, _, t_shaft, _ = drive.rates(p, _m(p), twist, omega_m, t_motor, omega, t_motor)
        du, _ = tire.slip_rates(p, u, 0.0, sk, sa, omega * r - V, V, 0.0)
        fx, _ = tire.forces(p, w, u / sk, 0.0, fz, mf_in, mf_out, coeffs, V)
        return [d_twist, d_omega_m, (t_shaft - r * fx) / p[P.J_WHEEL + w], du]

    omega0 = V / r
    sol = solve_ivp(f, (0, 15.0), [0.0, omega0 * p[_m(p) + M.RATIO], omega0, 0.0], method="LSODA", rtol=1e-10, atol=1e-12)
    twist, omega_m, omega, u = sol.y[:, -1]
    t_shaft = drive.shaft_torque(p, _m(p), twist, omega_m, omega)
    assert t_shaft == pytest.approx(p[_m(p) + M.ETA_GEAR] * p[_m(p) + M.RATIO] * t_motor, rel=1e-6)
    n = p[P.N_TIRES + w]
    mf = MagicFormulaTire(twin.params.values.tire.tir_file, mu_road=0.8)
    kappa = brentq(lambda k: n * float(mf.fx(k, 0.0, 0.0, fz / n)) - t_shaft / r, 0.0, 0.3)
    assert u / sk == pytest.approx(kappa, rel=1e-5)
    assert omega_m == pytest.approx(p[_m(p) + M.RATIO] * omega, rel=1e-9)
