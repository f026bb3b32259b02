"""The assembled bus twin: physics checks of SPEC §6 / issue 5 item 6 and the §9.1 schema."""

import math

import numpy as np

from tractionosc.errors import UserInputError
import pytest

from tractionosc.bus.layout import S, WHEELS
from tractionosc.bus.modes import modes
from tractionosc.bus.scenario import parse_scenario, scenario_ids
from tractionosc.bus.twin import BusTwin
from tractionosc.laws.pacejka.magic_formula import MagicFormulaTire
from tractionosc.simulate.solvers import SolverError

G = 9.80665


def _scenario(**parts):
    raw = {"scenario": {"id": "test", "t_end": "5 s", "road_profile": "flat"}}
    for key, value in parts.items():
        raw.setdefault(key, {}).update(value)
    return parse_scenario(raw, source="test")


def _energy_residual(twin, y):
    """|ΔE − (W − D)| / (Σ|ΔW| + Σ|ΔD|), computed here from the energy function and the two accumulators."""
    e = twin.energy(y)
    work = y[:, S.WORK] - y[0, S.WORK]
    diss = y[:, S.DISSIPATED] - y[0, S.DISSIPATED]
    throughput = np.abs(np.diff(y[:, S.WORK])).sum() + np.abs(np.diff(y[:, S.DISSIPATED])).sum()
    residual = np.abs((e - e[0]) - (work - diss)).max() / throughput
    assert twin.power_balance(y)["power_balance_residual"] == pytest.approx(residual)
    return residual


@pytest.mark.parametrize("sid", scenario_ids())
def test_power_balance_closes_over_every_scenario(sid):
    """Motor, road and coupling work = Δ(kinetic + potential) + dissipation, to far better than 1 %, with the
    mechanisms of issue 24 off (on, as the preset has them: the next test)."""
    from tractionosc.params.schema import MECHANISMS_OFF

    twin = BusTwin.from_scenario(sid, overrides=MECHANISMS_OFF)
    t, y, stats, status, wall = twin.integrate()
    assert np.all(np.isfinite(y))
    assert _energy_residual(twin, y) < 1e-3


#: Every mechanism of issue 24, on (as the preset has them; stated here so that the test holds if the preset changes).
MECHANISMS_ON = {"mechanisms.tilted_contact": True, "mechanisms.enveloping": True, "road.coherence": "isotropic",
                 "mechanisms.load_dependent_radius": True, "mechanisms.anti_squat": True, "mechanisms.axle_windup": True}


@pytest.mark.parametrize("sid", scenario_ids())
def test_power_balance_closes_with_every_mechanism_on(sid):
    """Issue 24: the tilted contact's work (−F_z β at the wheel centre's velocity) and the enveloped road's in the
    balance, to 1e-4 in every scenario."""
    twin = BusTwin.from_scenario(sid, overrides=MECHANISMS_ON)
    t, y, stats, status, wall = twin.integrate()
    assert np.all(np.isfinite(y))
    assert _energy_residual(twin, y) < 1e-4


def test_the_mechanisms_change_the_run_and_off_they_do_not():
    """All off (MECHANISMS_OFF: the twin the regression pin holds), the mechanisms' own parameters change nothing;
    each one switched on alone changes the run."""
    from tractionosc.params.schema import MECHANISMS_OFF

    base = BusTwin.from_scenario("straight-accel-dry", t_end=6.0, overrides=MECHANISMS_OFF)
    off = BusTwin.from_scenario("straight-accel-dry", t_end=6.0, overrides=dict(MECHANISMS_OFF, **{
        "mechanisms.enveloping_spacing": "0.5 m", "road.coherence_decay": 3.0, "mechanisms.windup_stiffness": 1e7,
        "mechanisms.rear_instant_centre_height": "0.5 m"}))
    np.testing.assert_array_equal(base.integrate()[1], off.integrate()[1])
    for key in ("mechanisms.tilted_contact", "mechanisms.enveloping", "mechanisms.load_dependent_radius",
                "mechanisms.anti_squat"):
        on = BusTwin.from_scenario("straight-accel-dry", t_end=6.0, overrides=dict(MECHANISMS_OFF, **{key: True}))
        assert not np.allclose(on.integrate()[1][-1], base.integrate()[1][-1], rtol=1e-9, atol=0), key
    links = dict(MECHANISMS_OFF, **{"mechanisms.anti_squat": True})
    rigid = BusTwin.from_scenario("straight-accel-dry", t_end=6.0, overrides=links)
    wound = BusTwin.from_scenario("straight-accel-dry", t_end=6.0, overrides=dict(links, **{"mechanisms.axle_windup": True}))
    y_rigid, y_wound = rigid.integrate()[1], wound.integrate()[1]
    assert y_wound.shape[1] == y_rigid.shape[1] + 2
    assert not np.allclose(y_wound[-1, :S.MOTORS], y_rigid[-1, :S.MOTORS], rtol=1e-9, atol=0)


@pytest.mark.parametrize("load", [0.5, 1.0, 1.5])
def test_rolling_and_loaded_radius_follow_the_file_formula(load):
    """MF-Tyre 5.2 / PAC2002 effective rolling radius R0 − ρ_Fz0 (D atan(B ρ_d) + F ρ_d) at three loads (the .tir's
    [VERTICAL] read here independently), the loaded radius R0 − ρ; off, both are rolling_radius."""
    from tractionosc.bus import tire
    from tractionosc.data import tire_path
    from tractionosc.laws.pacejka.tir import read_tir

    twin = BusTwin.from_scenario("straight-accel-dry", overrides={"mechanisms.load_dependent_radius": True})
    tir = read_tir(tire_path(twin.params.values.tire.tir_file))
    b, d, f, fnom = (float(tir.get("VERTICAL", k)) for k in ("BREFF", "DREFF", "FREFF", "FNOMIN"))
    cz = twin.params.values.tire.vertical_stiffness
    r0 = twin.params.values.tire.unloaded_radius
    rho = load * fnom / cz
    r_e, r_l = tire.radii(twin.p, 2, rho)
    rho0 = fnom / cz
    assert r_e == pytest.approx(r0 - rho0 * (d * math.atan(b * rho / rho0) + f * rho / rho0), rel=1e-14)
    assert r_l == pytest.approx(r0 - rho, rel=1e-14)
    assert r_e < r0
    if load >= 1.0:  # from the nominal load on, between the loaded and the free radius (the fit's initial slope
        assert r_l < r_e  # D_reff B_reff = 1.75 puts it below the loaded one at light loads, as MF's fits do)
    assert tire.radii(twin.p, 2, -0.01) == (r0, r0)  # off the road
    off = BusTwin.from_scenario("straight-accel-dry", overrides={"mechanisms.load_dependent_radius": False})
    assert tire.radii(off.p, 2, rho) == (off.params.values.tire.rolling_radius,) * 2


def test_static_equilibrium_gives_the_table_2_axle_loads():
    twin = BusTwin.from_scenario(_scenario(scenario={"t_end": "20 s"}))
    y0 = twin.y0.copy()
    y0[S.HEAVE] = 0.02  # released from 2 cm above equilibrium, body pitched and rolled
    y0[S.PITCH] = 0.005
    y0[S.ROLL] = -0.004
    t, y, *_ = twin.integrate(y0=y0)
    out = twin.dataset(t, y, np.zeros(4, int), 0, 0.0)
    fz = out["fz"].values[-1]
    vehicle = twin.params.values.vehicle
    assert fz[0] + fz[1] == pytest.approx(vehicle.front_axle_load * G, rel=1e-4)
    assert fz[2] + fz[3] == pytest.approx(vehicle.rear_axle_load * G, rel=1e-4)
    assert fz[0] == pytest.approx(fz[1], rel=1e-4) and fz[2] == pytest.approx(fz[3], rel=1e-4)
    assert abs(y[-1, S.HEAVE]) < 1e-4 and abs(y[-1, S.VX]) < 1e-4  # at rest, up to a µm/s tyre-carcass sway


def test_steady_cornering_matches_the_single_track_reference():
    """30 km/h on a 100 m circle (a_y 0.69 m/s²): δ = L/R + (m_f/C_f − m_r/C_r) a_y, β = b/R − m_r a_y/C_r."""
    sc = _scenario(scenario={"t_end": "40 s", "initial_speed": "30 km/h"},
                   driver={"mode": "speed", "table": [["0 s", "30 km/h"], ["40 s", "30 km/h"]]},
                   path={"segments": [{"straight": "5 m"}, {"radius": "100 m", "angle": "400 deg"}]},
                   parameters={"traction_control.enabled": False})
    twin = BusTwin.from_scenario(sc)
    ds = twin.run()
    late = ds["time"].values > 30
    v = ds["vx"].values[late].mean()
    r = ds["yaw_rate"].values[late].mean()
    radius = v / r
    assert radius == pytest.approx(100.0, rel=0.01)  # the driver holds the path
    bp = twin.params.values
    tire = MagicFormulaTire(bp.tire.tir_file, mu_road=bp.road.mu)
    c_front = 2 * abs(tire.slip_stiffness(bp.vehicle.front_axle_load * G / 2)[1])
    c_rear = 4 * abs(tire.slip_stiffness(bp.vehicle.rear_axle_load * G / 4)[1])
    ay = v * r
    L = bp.vehicle.wheelbase
    b = L * bp.vehicle.front_axle_load / bp.vehicle.mass
    delta_ref = L / radius + (bp.vehicle.front_axle_load / c_front - bp.vehicle.rear_axle_load / c_rear) * ay
    beta_ref = b / radius - bp.vehicle.rear_axle_load * ay / c_rear
    assert ds["steer_angle"].values[late].mean() == pytest.approx(delta_ref, rel=0.02)
    assert ds["sideslip"].values[late].mean() == pytest.approx(beta_ref, abs=0.1 * abs(beta_ref) + 5e-4)


def test_standstill_start_and_stop_run_clean():
    sc = _scenario(scenario={"t_end": "12 s", "stop_at_standstill": True, "road_profile": "iso8608"},
                   driver={"table": [["0 s", 1.0, 0.0], ["4 s", 1.0, 0.0], ["4.2 s", 0.0, 0.6], ["12 s", 0.0, 0.6]]})
    twin = BusTwin.from_scenario(sc)
    t, y, stats, status, wall = twin.integrate()
    assert status == 1 and np.all(np.isfinite(y))  # came to rest: the standstill event ended the run
    # the last sample is the last one before the standstill event (0.05 m/s): at most one sample's change above it
    assert y[:, S.VX].max() > 3.0 and abs(y[-1, S.VX]) < 0.05 + np.abs(np.diff(y[:, S.VX])).max()


def test_regenerative_braking_on_ice_locks_the_inner_rear_wheel_first():
    """Klimov 2023 Figs. 13-15: in a left turn on ice the inner (left) rear wheel locks before the outer."""
    ds = BusTwin.from_scenario("turn-regen-ice").run()
    slip = ds["slip"].values
    t = ds["time"].values
    locked = slip < -0.8
    t_rl = t[np.argmax(locked[:, 2])] if locked[:, 2].any() else np.inf
    t_rr = t[np.argmax(locked[:, 3])] if locked[:, 3].any() else np.inf
    assert np.isfinite(t_rl) and t_rl < t_rr
    # regeneration fades at standstill: a locked wheel may spring back on the drive line, never spin backwards
    omega = ds["wheel_speed"].values
    assert np.all(np.isfinite(omega)) and omega.min() > -1.0 and omega[t > t_rr + 1.0, 2:].mean() > -0.1


def test_loss_of_contact_on_a_class_f_road_runs_without_nan():
    sc = _scenario(scenario={"t_end": "4 s", "initial_speed": "40 km/h", "road_profile": "iso8608"},
                   parameters={"road.iso8608_class": "F"}, driver={"table": [["0 s", 0.2, 0.0]]})
    ds = BusTwin.from_scenario(sc).run()
    assert ds["fz"].values.min() == 0.0  # some wheel left the road
    for name in ("fz", "wheel_speed", "wheel_torque", "tire_deflection"):
        assert np.all(np.isfinite(ds[name].values))
    assert ds.attrs["negative_dissipation"] == 0.0 and ds.attrs["power_balance_residual"] < 1e-4


def test_a_class_h_road_at_speed_is_refused_as_outside_the_model():
    """On a class H road at 40 km/h the tyres see up to 2 MN (70× their static load, deflected 0.3 m): the
    transient-slip model with its load-dependent relaxation lengths then makes energy (its dissipation runs
    backwards by two thirds of the throughput), and the body, thrown about, rolls past 20° within about a second
    (refused then, during the run). Such a run is refused, not written."""
    sc = _scenario(scenario={"t_end": "4 s", "initial_speed": "40 km/h", "road_profile": "iso8608"},
                   parameters={"road.iso8608_class": "H"}, driver={"table": [["0 s", 0.2, 0.0]]})
    with pytest.raises(UserInputError, match="made energy|rolls over"):
        BusTwin.from_scenario(sc).run()


def test_reversing_and_braking_to_rest_backwards():
    sc = _scenario(scenario={"t_end": "6 s"},
                   driver={"brake_mode": "mechanical", "table": [["0 s", 0.0, 0.0], ["2 s", 0.0, 0.0],
                                                               ["2.5 s", 0.0, 0.3], ["6 s", 0.0, 0.3]]})
    twin = BusTwin.from_scenario(sc)
    y0 = twin.y0.copy()
    y0[S.VX] = -3.0
    y0[S.OMEGA:S.OMEGA + 4] = -3.0 / twin.params.values.tire.rolling_radius
    y0[twin.layout.motor_slice("ROTOR")] = y0[S.OMEGA + 2] * twin.params.values.drive.gear_ratio
    t, y, *_ = twin.integrate(y0=y0)
    assert np.all(np.isfinite(y))
    assert y[t < 2, S.VX].max() < -2.5 and abs(y[-1, S.VX]) < 0.05 and y[-1, S.X] < y0[S.X] - 5


def test_a_non_finite_state_is_a_solver_error_not_silent_nan():
    twin = BusTwin.from_scenario(_scenario())
    y0 = twin.y0.copy()
    y0[S.TIRE_U + 2] = math.nan
    with pytest.raises(SolverError, match="t = "):
        twin.integrate(y0=y0)


def test_results_follow_the_schema_9_1():
    ds = BusTwin.from_scenario("tcs-slip", t_end=2.0).run()
    assert list(ds["wheel"].values) == list(WHEELS) and list(ds["motor"].values) == ["RL", "RR"]
    assert ds.sizes["time"] == 401 and ds["time"].values[-1] == pytest.approx(2.0)
    scalars = ["vx", "vy", "yaw_rate", "X", "Y", "yaw", "sideslip", "pedal", "brake_pedal", "steer_angle",
               "steer_torque"]
    per_wheel = ["wheel_speed", "wheel_torque", "fx", "fy", "fz", "slip", "slip_angle", "sliding_velocity",
                 "tire_deflection", "abs_wheel_speed", "mz", "my"]
    per_motor = ["motor_torque", "motor_torque_at_wheel", "rotor_speed", "phase_current", "rotor_wheel_speed",
                 "torque_estimate",
                 "tcs_factor", "tcs_measured_slip"]  # outputs of the traction control, a controller of this scenario
    scalars = scalars + ["axle_windup"]  # the rear housing's wind-up (mechanisms.axle_windup, on in the preset)
    assert set(ds.data_vars) == set(scalars + per_wheel + per_motor)
    for name in scalars:
        assert ds[name].dims == ("time",)
    for name in per_wheel:
        assert ds[name].dims == ("time", "wheel")
    for name in per_motor:
        assert ds[name].dims == ("time", "motor")
    for name in ds.data_vars:
        assert ds[name].attrs["units"]
    for key in ("scenario", "parameters", "tractionosc_version", "n_steps_accepted", "n_rhs_evaluations", "solver"):
        assert key in ds.attrs
    assert "[vehicle]" in ds.attrs["parameters"] and ds.attrs["scenario"] == "tcs-slip"
    assert ds.attrs["power_balance_residual"] < 1e-3 and ds.attrs["work_J"] > ds.attrs["mechanical_energy_change_J"] > 0
    # consistency of the outputs with each other
    np.testing.assert_allclose(ds["motor_torque_at_wheel"].values,
                               ds["motor_torque"].values * float(ds.attrs["parameters"].split("gear_ratio = ")[1]
                                                                 .split("\n")[0]), rtol=1e-12)
    sliding = ds["sliding_velocity"].values
    assert np.all(np.isfinite(sliding))


def test_modal_table_names_the_rear_axle_hop():
    """The beam-axle heave on 4 tyres and 2 springs: f_d = sqrt(k/m)(1 − ζ²)^½ / 2π, body held nearly still."""
    twin = BusTwin.from_scenario("straight-accel-dry")
    bp = twin.params.values
    k = 4 * bp.tire.vertical_stiffness + 2 * bp.suspension.rear_stiffness
    c = 4 * bp.tire.vertical_damping + 2 * bp.suspension.rear_damping
    m = bp.suspension.rear_axle_mass
    wn = math.sqrt(k / m)
    zeta = c / (2 * math.sqrt(k * m))
    table = modes(twin, 0.0)
    hop = [md for md in table if md.dominant_states[0] in ("zu_r", "wu_r")]
    assert len(hop) == 1
    assert hop[0].frequency_hz == pytest.approx(wn * math.sqrt(1 - zeta**2) / (2 * math.pi), rel=0.03)
    assert hop[0].damping_ratio == pytest.approx(zeta, rel=0.05)
    # every mode of the vehicle at rest-like rolling is damped
    assert all(md.damping_ratio > -1e-6 for md in table)


def test_a_spinning_wheel_frees_the_drive_line_mode():
    """Full spin (κ ≈ 2 at 2.5 s of max-accel-slip): the tyre no longer holds the wheel and the modal
    table shows the two-inertia drive line, f = sqrt(c_m (1/J_w + 1/(J_m i²)))/2π; gripping, it is lower."""
    from tractionosc.runs.metrics import free_drive_line_frequency, grip_drive_line_frequency

    rigid = BusTwin.from_scenario("max-accel-slip", overrides={"mechanisms.axle_windup": False})
    f_free = free_drive_line_frequency(rigid.p)
    for twin, rel in ((rigid, 0.01), (BusTwin.from_scenario("max-accel-slip"), 0.03)):
        # the housing's wind-up puts its pitch in series with the reducer's reaction: 1.8 % lower
        sliding = modes(twin, 2.5)
        drive = [md for md in sliding if md.frequency_hz > 0 and md.dominant_states[0].startswith("twist")]
        assert len(drive) == 2
        for md in drive:
            assert md.frequency_hz == pytest.approx(f_free, rel=rel)
        assert grip_drive_line_frequency(modes(twin, 0.0)) < 0.5 * f_free



@pytest.mark.parametrize("sid", ["turn-accel-dry", "turn-regen-ice"])
def test_the_steps_derivatives_are_those_of_the_outputs_pass(sid):
    """The loop's ``rhs`` skips the plant's outputs (``plant_into(..., 0.0)``): its derivatives must be bit for
    bit those of the allocating ``plant``, which writes them, at states of a steered, braking, sliding run (a
    derivative moved inside an ``if outputs`` block would differ), and the outputs of one sample those of the
    compiled loop over samples."""
    twin = BusTwin.from_scenario(sid)
    cm = twin.compiled()
    plant = cm.plant
    t, y, *_ = twin.integrate(t_end=4.0)
    n, n_plant = twin.layout.n_states, twin.layout.n_plant_states
    for k in range(0, len(t), max(1, len(t) // 12)):
        dy_steps = np.empty(n)
        cm.rhs(t[k], y[k], twin.p, dy_steps)
        u = cm.signals(t[k], y[k], twin.p)
        dy_plant = np.empty(n)
        out = np.full(twin.layout.n_outputs, np.nan)
        plant(t[k], y[k], u, twin.p, dy_plant, out)
        np.testing.assert_array_equal(dy_steps[:n_plant], dy_plant[:n_plant])
        one = np.empty(twin.layout.n_outputs)
        cm.outputs(t[k], y[k], twin.p, one)
        assert np.all(np.isfinite(one))
        np.testing.assert_array_equal(twin.outputs(t[k:k + 1], y[k:k + 1])[0], one)


@pytest.mark.parametrize("damping", [False, True], ids=["plain", "active-damping"])
def test_a_15_t_bus_spinning_out_on_ice_runs(damping):
    """Issue 30, item 7: a 15 t bus in the ice turn was refused ("more than 50,000 steps per simulated second
    near t = 7.83 s"). The bus spins out (its body turns round: v_x < 0) while the rear wheels spin; the
    transient-slip deflection sat on its windup stop, whose hard switch made the low-speed carcass damper's force
    jump there and the steps collapse. With the stop's continuous ramp (tire.windup_factor) it runs at the cost
    of a shipped scenario (the 1 kHz control unit's ticks set the floor with active damping on)."""
    twin = BusTwin.from_scenario("turn-accel-ice", overrides={"vehicle.mass": 15000.0,
                                                              "active_damping.enabled": damping})
    ds = twin.run()
    assert ds.attrs["t_final"] == pytest.approx(twin.scenario.t_end)
    assert float(ds["vx"].min()) < 0.0  # the mechanism: the bus turned round
    assert ds.attrs["n_steps_accepted"] / twin.scenario.t_end < 1500
    assert abs(ds.attrs["power_balance_residual"]) < 1e-4


def test_a_bus_that_rolls_over_is_refused_saying_so():
    """A centre of gravity 25 % higher in the full-pedal dry turn rolls the bus over (85° at 8 s, then a
    step-size underflow); the twin refuses the run naming it, and the shipped scenarios stay upright."""
    twin = BusTwin.from_scenario("turn-accel-dry", overrides={"vehicle.cg_height": 1.4375})
    with pytest.raises(UserInputError, match="rolls over"):
        twin.run()


def test_the_uncompiled_twin_gives_the_compiled_right_hand_side():
    """With NUMBA_DISABLE_JIT=1 (benchmarks/bus.py's uncompiled baseline, a debugger's view) the twin builds and its
    right-hand side is the compiled one's."""
    import json
    import os
    import subprocess
    import sys

    code = ("import json, numpy as np\nfrom tractionosc.bus.twin import BusTwin\n"
            "twin = BusTwin.from_scenario('tcs-slip')\ndy = np.empty(twin.y0.size)\n"
            "twin.compiled().rhs(0.5, twin.y0, twin.p, dy)\nprint(json.dumps(dy.tolist()))\n")
    out = subprocess.run([sys.executable, "-c", code], env={**os.environ, "NUMBA_DISABLE_JIT": "1"},
                         capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr[-2000:]
    twin = BusTwin.from_scenario("tcs-slip")
    dy = np.empty(twin.y0.size)
    twin.compiled().rhs(0.5, twin.y0, twin.p, dy)
    np.testing.assert_allclose(json.loads(out.stdout.strip().splitlines()[-1]), dy, rtol=1e-9, atol=1e-9)
