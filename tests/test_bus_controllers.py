"""Controllers as parts: the conformance every controller passes, the chain, open and closed loop.

Adding a controller is one module in ``tractionosc/bus/controllers`` and one line in :data:`CASES`: a scenario
in which it acts, and settings under which it must let everything through unchanged.
"""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest

from tractionosc.bus import controllers
from tractionosc.bus.controllers import optional_names, parse_table, registry
from tractionosc.bus.layout import MOTOR_COMMAND, S, U, signal
from tractionosc.bus.scenario import load_scenario, parse_scenario
from tractionosc.bus.twin import BusTwin
from tractionosc.errors import UserInputError

#: one line per optional controller: (a scenario where it acts, settings under which it passes everything through)
CASES = {
    "traction_control": ("tcs-slip", {"method": "threshold", "gain": 1e-300}),  # 1 - 1e-300 x rounds to 1
    "speed_limiter": ("straight-accel-dry", {"max_speed": "60 m/s"}),  # the run stays below 59 m/s
    "active_damping": ("turn-accel-dry", {"gain": 0.0}),
    "regen_limiter": ("turn-regen-ice", {"min_amplitude": "1e6 rad/s"}),  # never confirms a zone
    "driver_response": ("urban-route", {"response_time": 0.0}),  # no lag: the PI's pedals as they are
    "drivability_filter": ("straight-accel-dry", {"time_constant": 0.0}),  # the pedal as it is
}


def test_every_optional_controller_has_a_conformance_line():
    assert set(CASES) == set(optional_names())
    assert {m.ROLE for m in registry().values()} <= {"first", "optional", "last"}
    assert [n for n, m in registry().items() if m.ROLE == "first"] == ["driver"]
    assert [n for n, m in registry().items() if m.ROLE == "last"] == ["powertrain"]


def _twin(sid, controllers):
    sc = dataclasses.replace(load_scenario(sid), controllers=parse_table(controllers, "test"))
    return BusTwin.from_scenario(sc)


def _envelope(twin, j, omega_m, command):
    """The motor's envelope at ``omega_m``, computed here from the parameter set (not from the compiled code)."""
    spec = twin.params.values.motor_specs()[j].motor
    w = abs(omega_m)
    if command * omega_m >= 0:
        limit = min(spec.peak_torque, spec.peak_power / w) if w > 0 else spec.peak_torque
        if w > spec.max_speed:
            limit *= max(0.0, (1.05 * spec.max_speed - w) / (0.05 * spec.max_speed))
    else:
        limit = min(spec.regen_torque, spec.regen_power / w) if w > 0 else spec.regen_torque
    return limit


@pytest.mark.parametrize("name", sorted(registry()))
def test_conformance(name):
    check_conformance(name, CASES.get(name))


def check_conformance(name, case):
    """Finite at standstill; the motor commands stay inside the envelope over random operating points (a sampled
    controller's unit ticking there); an optional controller with its pass-through settings changes nothing, and
    switched off is not in the chain. ``case``: its line of :data:`CASES` (None for the driver and the
    powertrain, which are always in the chain)."""
    sid, passive = case if case is not None else ("straight-accel-dry", None)
    twin = _twin(sid, {name: {}} if case is not None else {})
    assert name in twin.chain
    cm = twin.compiled()
    n = twin.layout.n_states
    # at standstill, full pedal: everything finite
    y = twin.y0.copy()
    y[S.VX] = 0.0
    y[S.OMEGA:S.OMEGA + 4] = 0.0
    y[twin.layout.motor_slice("ROTOR")] = 0.0
    dy = np.empty(n)
    cm.rhs(1.0, y, twin.p, dy)
    u = cm.signals(1.0, y, twin.p)
    assert np.all(np.isfinite(dy)) and np.all(np.isfinite(u))
    # random operating points (a sampled controller's unit ticking a few times there): the commands respect the
    # envelope
    rng = np.random.default_rng(7)
    memory = twin.memory.copy()
    for _ in range(200):
        y = twin.y0.copy()
        y[S.VX] = rng.uniform(-2, 25)
        y[S.OMEGA:S.OMEGA + 4] = y[S.VX] / 0.466 * rng.uniform(0.0, 3.0, 4)
        y[twin.layout.motor_slice("ROTOR")] = rng.uniform(-100, 1300, twin.layout.n_motors)
        y[twin.layout.motor_slice("TORQUE")] = rng.uniform(-500, 500, twin.layout.n_motors)
        t = rng.uniform(0, twin.scenario.t_end)
        for tick in range(3):
            cm.ecu(t, y, twin.p, memory)
            assert np.all(np.isfinite(y)) and np.all(np.isfinite(memory))
        u = cm.signals(t, y, twin.p)
        assert np.all(np.isfinite(u))
        for j in range(twin.layout.n_motors):
            command = u[signal(twin.p, MOTOR_COMMAND, j)]
            omega_m = y[twin.layout.state_index("ROTOR", j)]
            assert abs(command) <= _envelope(twin, j, omega_m, command) * (1 + 1e-12) + 1e-9
        assert np.all(u[U.FRICTION:U.FRICTION + 4] >= 0)
    if passive is None:
        return
    # pass-through settings: the same run as without the controller (one with states to 2 % of each quantity's
    # scale: its states join the step-size control's error norm, and a sampled one's clock ends the steps on its
    # ticks; a wheel spinning on snow, tcs-slip without traction control, amplifies that to 1.6 % of the torque)
    active = twin.run()
    quiet_twin = _twin(sid, {name: passive})
    quiet = quiet_twin.run()
    off = _twin(sid, {name: False})
    assert name not in off.chain
    off_ds = off.run()
    stateful = bool(controllers.registry()[name].STATES)  # the module's registry: a test may extend it
    if stateful:  # a run that ends at standstill (turn-regen-ice) may stop a sample earlier or later
        assert abs(quiet.sizes["time"] - off_ds.sizes["time"]) <= 2
    common = min(quiet.sizes["time"], off_ds.sizes["time"])
    for var in ("wheel_torque", "wheel_speed", "vx"):
        if stateful:
            scale = float(np.abs(off_ds[var].values).max())
            np.testing.assert_allclose(quiet[var].values[:common], off_ds[var].values[:common], rtol=0,
                                       atol=2e-2 * scale, err_msg=var)
        else:
            assert np.array_equal(quiet[var].values, off_ds[var].values), var
    k = min(active.sizes["time"], off_ds.sizes["time"])
    assert not np.allclose(active["wheel_torque"].values[:k], off_ds["wheel_torque"].values[:k], rtol=0, atol=100.0)


def test_a_scenario_chooses_and_sets_its_controllers(tmp_path):
    body = ('[scenario]\nid = "x"\nt_end = "2 s"\n[controllers]\ntraction_control = { slip_threshold = 0.08, '
            'gain = "5" }\n')
    sc = parse_scenario(__import__("tomllib").loads(body), source="x.toml")
    twin = BusTwin.from_scenario(sc)
    from tractionosc.bus.controllers import traction_control as tcs
    from tractionosc.bus.layout import controller_slots

    c = controller_slots(twin.p, twin.chain.index("traction_control"))[0]
    assert (twin.p[c + tcs.Q.THRESHOLD], twin.p[c + tcs.Q.GAIN]) == (0.08, 5.0)
    ds = twin.run()
    assert ds["tcs_factor"].dims == ("time", "motor") and float(ds["tcs_factor"].min()) >= 0.0
    # the preset's enabled = true chooses it; the table switches it off
    off = parse_scenario(__import__("tomllib").loads(body.replace("{ slip_threshold = 0.08, gain = \"5\" }",
                                                                   "false")), source="x.toml")
    assert BusTwin.from_scenario(off).chain == ("driver", "powertrain")


def test_every_chain_runs_on_the_one_compiled_module_its_table_names():
    """The controller table's kind column names each row's controller, in the chain's order, and every chain —
    any combination, any order — shares the one compiled module of its tyre kernel."""
    from tractionosc.bus.controllers import kinds
    from tractionosc.bus.layout import controller_kind
    from tractionosc.bus.compiled import composition_source

    a = _twin("tcs-slip", {"speed_limiter": {}, "active_damping": {}})
    b = _twin("tcs-slip", {"active_damping": {}, "speed_limiter": {}})
    plain = _twin("straight-accel-dry", {"traction_control": False})
    assert a.chain == ("driver", "speed_limiter", "active_damping", "traction_control", "powertrain")
    assert b.chain == ("driver", "active_damping", "speed_limiter", "traction_control", "powertrain")
    for twin in (a, b, plain):
        assert tuple(kinds()[controller_kind(twin.p, k)] for k in range(len(twin.chain))) == twin.chain
    assert a.compiled() is b.compiled() is plain.compiled()
    assert composition_source().count("def signals_into") == 1
    assert all(f"# {name}" in composition_source() for name in kinds())


@pytest.mark.parametrize("table, needle", [
    ('nope = true', "controllers.nope"),
    ('traction_control = 3', "controllers.traction_control"),
    ('traction_control = { slip_threshold = 2.0 }', "controllers.traction_control.slip_threshold"),
    ('traction_control = { nope = 1 }', "controllers.traction_control.nope"),
    ('traction_control = { gain = "3 m" }', "controllers.traction_control.gain"),
])
def test_bad_controller_tables(table, needle):
    import tomllib

    body = f'[scenario]\nid = "x"\nt_end = "2 s"\n[controllers]\n{table}\n'
    with pytest.raises(UserInputError, match=needle.replace(".", r"\.")):
        BusTwin.from_scenario(parse_scenario(tomllib.loads(body), source="x.toml"))


def test_closed_loop_modes_see_the_drivers_speed_feedback(cli):
    """urban-route follows a speed with a PI driver. Open loop (pedal held): the speed mode is real and slow,
    drag and rolling resistance only (|λ| ~ 5e-4 /s). Closed loop: the PI with the brake actuator's lag makes it
    a damped oscillation of about 0.5 Hz — the driver's speed loop."""
    from tractionosc.bus.modes import modes

    twin = BusTwin.from_scenario("urban-route")
    open_ = modes(twin, 20.0)
    closed = modes(twin, 20.0, closed_loop=True)
    slow = [m for m in open_ if m.dominant_states[0] == "vx"]
    assert len(slow) == 1 and slow[0].frequency_hz == 0 and abs(slow[0].eigenvalue) < 0.01
    loop = [m for m in closed if m.dominant_states[0] == "vx"]
    assert len(loop) == 1 and 0.2 < loop[0].frequency_hz < 1.0 and 0.3 < loop[0].damping_ratio < 1.0
    # the ride modes hardly feel the speed loop: the pitch couples to the drive force through the rear links'
    # anti-squat pair F_x tan(theta) (7e-4 of its frequency; 1e-6 without the links)
    pitch = [next(m for m in ms if m.dominant_states[0] == "pitch_rate").frequency_hz for ms in (open_, closed)]
    assert pitch[0] == pytest.approx(pitch[1], rel=2e-3)
    res = cli("modes", "urban-route", "--closed-loop", "--json", "--at", "20")
    assert res.code == 0, res.err
    # the preset's traction control runs on the control unit: the closed loop is a sampled-data loop
    assert {r["loop"] for r in json.loads(res.out)} == {"sampled-data"}
    res = cli("modes", "urban-route", "--closed-loop", "--at", "20")
    assert res.out.startswith("modes of the sampled-data loop")
    res = cli("modes", "urban-route", "--closed-loop", "--at", "20", "--set", "traction_control.enabled=false")
    assert res.out.startswith("modes of the closed loop at")


def test_the_speed_limiter_governs_the_bus_at_its_set_speed():
    twin = _twin("straight-accel-dry", {"speed_limiter": {"max_speed": "40 km/h", "band": "2 km/h"}})
    ds = twin.run()
    v = ds["vx"].values
    assert v.max() < 40 / 3.6 and v[-1] > 38 / 3.6 * 0.98  # held just inside the band
    assert float(ds["governor_factor"].values.min()) < 0.5 and ds["governor_factor"].dims == ("time",)


def test_damping_along_the_run_finds_the_loop_the_harmful_damper_destabilises():
    """`modes --along`: the least damped drive-line mode at each point is the modal table's, and with active damping
    fed by the non-collocated wheel speed at a gain past its margin the drive line is undamped (docs/validation-bus.md
    §4: ζ −0.074 at 8,000 N·m·s/rad, 5 s into constant-pedal); the axle modes include the housing's wind-up."""
    from tractionosc.bus.modes import axle_modes, damping_along, drive_damping, modes

    harmful = {"active_damping.enabled": True, "active_damping.signal": "wheel_speed", "active_damping.gain": 8000.0}
    twin = BusTwin.from_scenario("constant-pedal", overrides=harmful, t_end=8.0)
    rows = damping_along(twin, [5.0, 20.0], closed_loop=True)
    assert [r["t"] for r in rows] == [5.0]  # 20 s is past the run's end
    assert rows[0]["drive_line"]["damping_ratio"] < 0
    assert rows[0]["drive_line"]["damping_ratio"] == pytest.approx(drive_damping(modes(twin, 5.0, closed_loop=True)))
    assert rows[0]["vx"] > 5 and len(rows[0]["slip"]) == 2
    calm = BusTwin.from_scenario("constant-pedal", t_end=8.0)
    row = damping_along(calm, [5.0], closed_loop=True)[0]
    assert row["drive_line"]["damping_ratio"] > 0.02
    assert any(m.dominant_states[0].startswith("windup") for m in axle_modes(modes(calm, 5.0, closed_loop=True)))
    assert row["any"]["damping_ratio"] <= min(row["drive_line"]["damping_ratio"], row["axle"]["damping_ratio"])


def test_the_drivers_pedal_lag_keeps_the_regenerative_braking_from_exciting_the_drive_lines():
    """urban-route, 18 s: the speed-following PI brakes the bus from 20 km/h. Reading the body's speed at once, its
    regenerative torque fed the rear drive lines' in-phase mode (closed-loop zeta 0.001 against 0.060 with the
    pedals held); with the driver's 0.2 s response lag (issue 25) it is 0.061. The lag chooses itself in speed
    mode only."""
    from tractionosc.bus.modes import modes

    def in_phase(twin):
        return min(m.damping_ratio for m in modes(twin, 18.0, closed_loop=True, top=40) if 4.5 < m.frequency_hz < 5.5)

    lagged = BusTwin.from_scenario("urban-route", t_end=25.0)
    instant = BusTwin.from_scenario("urban-route", t_end=25.0, overrides={"driver.response_time": 0.0})
    assert "driver_response" in lagged.chain and "driver_response" not in instant.chain
    assert "driver_response" not in BusTwin.from_scenario("straight-accel-dry").chain  # profile mode
    assert in_phase(instant) < 0.01 < 0.05 < in_phase(lagged)
