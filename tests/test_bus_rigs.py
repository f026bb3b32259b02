"""Each subsystem of the bus twin alone, on a rig, against a known answer (SPEC §6).

The rigs of :mod:`tractionosc.bus.rigs` (also ``tractionosc rig ...``) drive the compiled subsystem functions
with SciPy; the remaining tests call single functions (envelope, brakes, chassis) directly. A wrong sign or
factor inside one of them shows here rather than somewhere in a 54-state vehicle.
"""

import math
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from tractionosc.bus import brakes, chassis, drive, rigs, suspension, tire
from tractionosc.errors import UserInputError
from tractionosc.bus.layout import M, P, S, motor_row
from tractionosc.bus.twin import BusTwin

from .conftest import assert_one_line_error

G = 9.80665
FOUR = Path(__file__).resolve().parents[1] / "examples" / "bus-4-hub-motors.toml"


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


# ---- the rigs -----------------------------------------------------------------------------------
@pytest.mark.parametrize("wheel", ["locked", "free"])
def test_drive_line_rings_as_the_two_inertia_oscillator(twin, wheel):
    """θ̇ = ω_m/i − ω_w, J_m ω̇_m = −T_shaft/i (, J_w ω̇_w = T_shaft): ω_n² = c_m/J_eq, ζ = d_m/(2√(c_m J_eq))."""
    res = rigs.drive_line(twin, wheel=wheel)
    err = res.relative_error()
    assert err["frequency_hz"] < 1e-4 and err["log_decrement"] < 1e-3
    if wheel == "free":  # the frequency the metric's band is built on (metrics.free_drive_line_frequency)
        from tractionosc.runs.metrics import free_drive_line_frequency

        delta = res.expected["log_decrement"]
        zeta = delta / math.hypot(2 * math.pi, delta)
        assert res.expected["frequency_hz"] == pytest.approx(free_drive_line_frequency(twin.p) * math.sqrt(1 - zeta**2))


def test_wheel_on_a_drum_reaches_the_magic_formula_slip(twin):
    """A driven rear wheel on a drum at V: steady state r Fx(κ) = T, κ the MF root of the .tir file; the wheel
    turns at ω r = V (1 + κ): the transient slip is the ISO slip in steady state."""
    res = rigs.wheel_drum(twin, wheel="RL", speed=10.0, load=50_000.0, torque=6_000.0)
    assert res.relative_error()["slip"] < 1e-6 and res.relative_error()["wheel_slip"] < 1e-6
    braking = rigs.wheel_drum(twin, wheel="FL", speed=10.0, load=30_000.0, torque=-3_000.0)
    assert braking.measured["slip"] < 0 and braking.relative_error()["slip"] < 1e-6


def test_wheel_held_at_a_slip_gives_the_file_force(twin):
    for slip in (0.02, -0.05, 0.2):
        res = rigs.wheel_drum(twin, wheel="RR", speed=12.0, load=60_000.0, slip=slip)
        assert res.relative_error()["slip"] < 1e-8 and res.relative_error()["fx_N"] < 1e-6


def test_wheel_with_its_drive_on_a_drum(twin):
    """Rotor, reducer, drive line, wheel and tyre on a drum at 8 m/s with a constant air-gap torque:
    steady state T_shaft = η i T_m and r F_x(κ) = T_shaft, κ the Magic Formula root."""
    res = rigs.wheel_drum(twin, wheel="RL", speed=8.0, load=56_000.0, motor_torque=250.0)
    err = res.relative_error()
    assert err["shaft_torque_Nm"] < 1e-6 and err["slip"] < 1e-5 and err["rotor_to_wheel_speed"] < 1e-9
    regen = rigs.wheel_drum(twin, wheel="RR", speed=8.0, load=56_000.0, motor_torque=-200.0)
    assert regen.measured["shaft_torque_Nm"] < 0 and regen.relative_error()["shaft_torque_Nm"] < 1e-6


def test_wheel_on_a_drum_with_a_section_2_law():
    """rational law (eq. 7 corrected) as the tyre: steady state r (F_z/F_z0) F_law(κ) = T."""
    from tractionosc.bus.scenario import parse_scenario
    from tractionosc.laws import make_law

    sc = parse_scenario({"scenario": {"id": "law", "t_end": "1 s", "road_profile": "flat"},
                         "tire_law": {"law": "rational", "mu_p": 0.6, "s_p": 0.08, "fz": "57 kN"}}, source="test")
    twin = BusTwin.from_scenario(sc)
    assert twin.p[P.LAW_ON] == 1.0
    res = rigs.wheel_drum(twin, wheel="RL", speed=10.0, load=50_000.0, torque=6_000.0)
    law = make_law("rational", {"mu_p": 0.6, "s_p": 0.08, "fz": 57_000.0})
    expected = brentq(lambda k: 50_000.0 / 57_000.0 * float(law(k)) - 6_000.0 / twin.p[P.R_ROLL], 0.0, 0.08)
    assert res.measured["slip"] == pytest.approx(expected, rel=1e-5)
    assert res.relative_error()["slip"] < 1e-5
    # the friction ellipse removes lateral force at the law's peak
    p = twin.p
    coeffs = _coeffs(p)
    mf_in, mf_out = np.empty(4), np.empty(2)
    _, fy_free = tire.forces(p, 2, 0.0, 0.05, 50_000.0, mf_in, mf_out, coeffs, 10.0)
    _, fy_peak = tire.forces(p, 2, 0.08, 0.05, p[P.FZ0 + 2], mf_in, mf_out, coeffs, 10.0)
    assert abs(fy_free) > 1000 and abs(fy_peak) < 1e-3 * abs(fy_free)


@pytest.mark.parametrize("freq", [1.0, 7.0])
def test_quarter_car_transmissibility_matches_the_linear_transfer_function(twin, freq):
    res = rigs.quarter_car(twin, corner="FL", frequency=freq, amplitude=1e-3)
    assert res.measured["contact_lost_share"] == 0 and res.relative_error()["body_transmissibility"] < 0.01


def test_quarter_car_loses_contact_without_pulling(twin):
    """A 5 cm road wave at the wheel-hop frequency lifts the tyre: F_z reaches zero, never below."""
    res = rigs.quarter_car(twin, corner="FR", frequency=7.5, amplitude=0.05, duration=6.0)
    assert res.measured["min_fz_N"] == 0.0 and res.measured["contact_lost_share"] > 0.05
    assert not res.expected  # no linear reference once the tyre leaves the road


def test_rigs_refuse_what_they_cannot_measure(twin):
    with pytest.raises(UserInputError, match="beam axle"):
        rigs.quarter_car(twin, corner="RL")
    with pytest.raises(UserInputError, match="exactly one"):
        rigs.wheel_drum(twin, torque=100.0, slip=0.1)
    with pytest.raises(UserInputError, match="no motor drives wheel FL"):
        rigs.wheel_drum(twin, wheel="FL", motor_torque=100.0)
    with pytest.raises(UserInputError, match="beyond the tyre's peak"):
        rigs.wheel_drum(twin, wheel="RL", load=10_000.0, torque=50_000.0)
    with pytest.raises(UserInputError, match="--motor"):
        rigs.drive_line(twin, motor="FL")


def test_rig_cli(cli):
    import json

    res = cli("rig", "drive-line", "--wheel", "free", "--json")
    assert res.code == 0, res.err
    free = json.loads(res.out)
    assert free["rig"] == "drive-line" and free["relative_error"]["frequency_hz"] < 1e-4
    res = cli("rig", "wheel-drum", "--motor-torque", "250 N*m", "--speed", "8 m/s", "--load", "56 kN", "--set",
              "road.mu=0.8", "--json")
    assert res.code == 0, res.err
    assert json.loads(res.out)["relative_error"]["shaft_torque_Nm"] < 1e-6
    # the four-motor bus: a front hub motor's stiffer drive line rings higher than a rear one
    front = cli("rig", "drive-line", "--motor", "FL", "--wheel", "free", "--params", FOUR, "--json")
    rear = cli("rig", "drive-line", "--motor", "RL", "--wheel", "free", "--params", FOUR, "--json")
    assert front.code == 0 and rear.code == 0, front.err + rear.err
    assert json.loads(front.out)["measured"]["frequency_hz"] > json.loads(rear.out)["measured"]["frequency_hz"]
    assert_one_line_error(cli("rig", "quarter-car", "--frequency", "7 m"))
    assert_one_line_error(cli("rig", "wheel-drum", "--torque", "1", "--slip", "0.1"))
    text = cli("rig", "quarter-car")
    assert text.code == 0 and "body_transmissibility" in text.out and "expected" in text.out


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


def test_the_threshold_traction_control_cuts_torque_above_the_slip_threshold(twin):
    from tractionosc.bus.controllers import traction_control as tcs
    from tractionosc.bus.layout import controller_slots

    p = twin.p
    c = controller_slots(p, twin.chain.index("traction_control"))[0]
    threshold, gain = p[c + tcs.Q.THRESHOLD], p[c + tcs.Q.GAIN]
    y = twin.y0.copy()
    y[S.OMEGA:S.OMEGA + 4] = 20.0
    assert tcs.threshold_factor(p, c, y, 2) == 1.0
    y[S.OMEGA + 2] = 20.0 * (1 + threshold + 0.1)
    assert tcs.threshold_factor(p, c, y, 2) == pytest.approx(1 - gain * 0.1)
    y[S.OMEGA + 2] = 20.0 * (1 + threshold + 2 / gain)
    assert tcs.threshold_factor(p, c, y, 2) == 0.0  # cut to nothing, never negative


def test_ackermann_turns_the_inner_wheel_more(p):
    d_fl, d_fr = chassis.ackermann(p, 0.1)
    L, track = p[P.WHEELBASE], p[P.WY] - p[P.WY + 1]
    assert d_fl > 0.1 > d_fr > 0
    # both wheels aim at the same turn centre on the rear axle line
    assert L / math.tan(d_fl) + track / 2 == pytest.approx(L / math.tan(d_fr) - track / 2)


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





@pytest.mark.parametrize("height,wavelength,grade", [(0.02, 1.0, 0.02), (0.05, 0.5, 0.08), (0.01, 3.0, 0.005)])
def test_cleat_rig_against_the_two_point_follower_and_the_grade(twin, height, wavelength, grade):
    """Issue 24: over a step the effective slope is h/l_s and the ramp l_s (+ the table's own interval); a sine is
    attenuated by |cos(π l_s/λ)|; on a grade the tilted contact adds −Σ F_z β."""
    from tractionosc.bus.rigs import cleat

    r = cleat(twin, height=height, wavelength=wavelength, grade=grade)
    err = r.relative_error()
    assert err["step_effective_slope"] < 1e-12 and err["grade_force"] < 1e-9
    assert err["step_ramp_length"] < 3e-3 and err["wave_attenuation"] < 2e-3
    assert r.expected["grade_force"] == pytest.approx(-grade * twin.params.values.vehicle.mass * 9.80665, rel=0.01)


@pytest.mark.parametrize("deflection", [0.005, 0.015, 0.03])
def test_links_rig_gives_the_anti_squat_pair_and_the_housing_reaction(twin, deflection):
    """Issue 24: the links' vertical force pair F_x tan θ on body and axle (equal and opposite), from the contact
    patch with the torques on the housing, from the wheel centre with them on the body; the difference is the
    wheel torque's reaction on the housing over the links' lever."""
    from tractionosc.bus.rigs import links

    r = links(twin, deflection=deflection)
    assert max(r.relative_error().values()) < 1e-9
    assert r.settings["fx_rear_N"] > 0 and r.measured["housing_pair_on_body"] > 0 > r.measured["body_pair_on_body"]


@pytest.mark.parametrize("torque", [2_000.0, 10_000.0, -8_000.0])
def test_windup_rig_gives_the_reaction_the_load_transfer_and_the_lagrangian_modes(torque):
    """Issue 24: the rear housing's wind-up — the drives' reaction on the housing is −Σ T (Newton's third law for
    the drives as a whole), the static wind-up −Σ T / k holds it and puts Σ T / l_ic on body and axle, and the
    housing's and drive lines' frequencies with the wheels held are the Lagrangian's (energies, not the plant's
    equations)."""
    from tractionosc.bus.rigs import windup

    tw = BusTwin.from_scenario("straight-accel-dry", overrides={"mechanisms.anti_squat": True,
                                                                "mechanisms.axle_windup": True})
    r = windup(tw, torque=torque)
    err = r.relative_error()
    assert max(v for k, v in err.items() if k != "static_residual") < 1e-9
    assert abs(r.measured["static_residual"]) < 1e-9 * abs(torque)
    assert r.measured["housing_reaction"] == pytest.approx(-2 * torque)
    assert 30.0 < r.measured["windup_hz"] < 80.0  # the preset's estimate: well above the 6-7 Hz band
