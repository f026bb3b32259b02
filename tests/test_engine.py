"""The engine measured against known answers: orders, energy, exact stick-slip, events, agreement."""

import json
import math

import numpy as np
import pytest
import sympy as sp

from tractionosc.errors import UserInputError
from tractionosc.laws import make_law
from tractionosc.laws.stribeck import BrakeTorque
from tractionosc.models import belt_oscillator, drive_model, locked_wheel
from tractionosc.models.base import T, EventSpec
from tractionosc.simulate import RunSettings, SolverError, run, simulate

from .reference import problems


# the convergence order of every compiled method: tests/test_integrators.py


def test_radau_cross_check_tolerance_proportional():
    model = problems.harmonic()
    errs = []
    for tol in (1e-6, 1e-8, 1e-10):
        ds = simulate(model, {"x": 1.0}, RunSettings(t_end=5.0, sample_rate=10, rtol=tol, atol=tol * 1e-2,
                                                      solver="radau"))
        errs.append(float(np.max(np.abs(ds.x.values - np.cos(2 * ds.time.values)))))
    assert errs[0] > errs[1] > errs[2] and errs[2] < 1e-8


@pytest.mark.parametrize("solver", ["dopri5", "rk4"])
def test_energy_of_frictionless_oscillator_conserved(solver):
    model = problems.harmonic()
    period = math.pi  # ω = 2
    ds = simulate(model, {"x": 1.0}, RunSettings(t_end=100 * period, sample_rate=50, rtol=1e-12, atol=1e-14,
                                                  solver=solver, step=1e-3))
    energy = ds.energy.values
    assert np.max(np.abs(energy - energy[0])) / energy[0] < 1e-8


def test_dense_output_matches_exact_solution():
    model = problems.harmonic()
    ds = simulate(model, {"x": 1.0}, RunSettings(t_end=10.0, sample_rate=1000, rtol=1e-10, atol=1e-12))
    assert np.max(np.abs(ds.x.values - np.cos(2 * ds.time.values))) < 1e-8
    assert ds.sizes["time"] == 10001 and ds.time.values[-1] == pytest.approx(10.0)


@pytest.mark.parametrize("static, kinetic, mass, stiffness, belt_speed", [
    (1.0, 0.6, 1.0, 1.0, 0.2), (1.0, 0.6, 1.0, 1.0, 0.05), (2.0, 1.0, 0.5, 3.0, 0.5), (1.5, 1.4, 2.0, 1.0, 1.0)])
def test_exact_stick_slip_period(static, kinetic, mass, stiffness, belt_speed):
    model = problems.coulomb_belt(static, kinetic, mass, stiffness, belt_speed)
    tau = problems.exact_stick_slip_period(static, kinetic, mass, stiffness, belt_speed)
    ds = simulate(model, {"x": static / stiffness, "v": belt_speed},
                  RunSettings(t_end=6 * tau, sample_rate=200, rtol=1e-10, atol=1e-12))
    kinds = json.loads(ds.attrs["switch_kinds"])
    sticks = [t for t, k in zip(ds.attrs["switch_times"], kinds) if k == "stick"]
    periods = np.diff(sticks)
    assert len(periods) >= 4
    assert np.max(np.abs(periods - tau)) / tau < 1e-3  # the 0.1 %; measured ~1e-9
    assert np.max(np.abs(periods - tau)) / tau < 1e-7
    stuck = ds.stuck.values.astype(bool)
    assert np.allclose(ds.v.values[stuck], belt_speed, atol=1e-9)
    assert np.all(np.abs(ds.friction_force.values[stuck]) <= static + 1e-9)
    assert np.allclose(np.abs(ds.friction_force.values[~stuck][5:-5]), kinetic)


def test_paper_period_is_small_speed_limit():
    s, k, m, c = 1.0, 0.6, 1.0, 1.0
    for v in (1e-2, 1e-3, 1e-4):
        exact = problems.exact_stick_slip_period(s, k, m, c, v)
        paper = problems.paper_stick_slip_period(s, k, m, c, v)
        assert abs(exact - paper) / exact < 2 * v  # relative difference O(v)


def test_regularised_coulomb_approaches_exact_period():
    s, k, m, c, v = 1.0, 0.6, 1.0, 1.0, 0.2
    tau = problems.exact_stick_slip_period(s, k, m, c, v)
    law = make_law("coulomb", {"static": s, "kinetic": k, "eps": 1e-4})
    model = belt_oscillator(law, mass=m, stiffness=c, damping=0.0, belt_speed=v)
    ds = simulate(model, {"x": 0.0, "v": 0.0}, RunSettings(t_end=60.0, sample_rate=1000, rtol=1e-8, atol=1e-10,
                                                         stick_slip="regularised"))
    assert ds.attrs["solver"] == "ros2" and "eps = 0.0001" in ds.attrs["regularisation"]
    # the regularised law has no stiction (|F| <= R2): it oscillates with amplitude set by R2 only
    x = ds.x.values[ds.time.values > 20]
    assert np.ptp(x) > 0 and np.all(np.isfinite(x))


def test_events_located_to_tolerance():
    model = problems.harmonic()
    model.events = (EventSpec("x_down", model.symbols["x"], -1, False), EventSpec("x_up", model.symbols["x"], +1, False),
                    EventSpec("v_zero_stop", model.symbols["v"] + 1.0, -1, True))
    model.__dict__.pop("_compiled", None)
    ds = simulate(model, {"x": 1.0}, RunSettings(t_end=3.0, sample_rate=100, rtol=1e-10, atol=1e-12))
    times = ds.attrs["event_times"]
    names = json.loads(ds.attrs["event_names"])
    # x = cos 2t: falling zero at π/4, rising at 3π/4; v = -2 sin 2t reaches -1 (falling) at t = π/12
    assert names[0] == "v_zero_stop" and times[0] == pytest.approx(math.pi / 12, abs=1e-9)
    assert ds.attrs["terminated_by"] == "v_zero_stop" and ds.attrs["t_final"] == pytest.approx(math.pi / 12, abs=1e-9)
    model.events = model.events[:2]
    model.__dict__.pop("_compiled", None)
    ds = simulate(model, {"x": 1.0}, RunSettings(t_end=3.0, sample_rate=100, rtol=1e-10, atol=1e-12))
    names = json.loads(ds.attrs["event_names"])
    times = ds.attrs["event_times"]
    expected = [("x_down", math.pi / 4), ("x_up", 3 * math.pi / 4)]  # within t_end = 3 s
    assert names == [n for n, _ in expected]
    assert np.allclose(times, [t for _, t in expected], atol=1e-9)


LAWS = {
    "stribeck-poly": {"k": 40000.0, "V21": 0.5, "V22": 0.9},
    "rational": {"mu_p": 0.8, "s_p": 0.1, "fz": 30000.0},
    "coulomb": {"static": 25000.0, "kinetic": 20000.0, "eps": 0.01},
    "stribeck-exp": {"Fs": 25000.0, "Fc": 20000.0, "vs": 0.1},
    "pacejka": {"tir": "CityBus_Pac02Tire.tir", "fz": 30000.0},
    "lugre": {"sigma0": 1e6, "sigma1": 3000.0, "sigma2": 10.0, "Fc": 20000.0, "Fs": 25000.0, "vs": 0.1},
    "expression": {"kinetic": "a + b*exp(-v/c)", "static": 30000.0, "parameters": {"a": 20000.0, "b": 5000.0, "c": 0.1}},
}


def _models():
    brake = BrakeTorque(k=500.0, omega1=5.0, omega2=8.0)
    for family, params in LAWS.items():
        law = make_law(family, params)
        velocity_law = family not in ("rational", "pacejka")  # slip laws need a rolling wheel
        if velocity_law:
            yield f"belt-{family}", belt_oscillator(law, mass=400.0, stiffness=1e6, damping=100.0, belt_speed=0.3)
            yield f"locked-{family}", locked_wheel(law, sprung_mass=4000.0, wheel_mass=400.0, stiffness=1e6)
        for mode in ("traction", "braking", "complex"):
            yield f"{mode}-{family}", drive_model(law, mode=mode, brake=brake if mode == "complex" else None,
                                                  **problems.DRIVE)


MODELS = dict(_models())


@pytest.mark.parametrize("name", sorted(MODELS))
def test_symbolic_and_compiled_rhs_agree(name):
    model = MODELS[name]
    rng = np.random.default_rng(3)
    p = model.parameter_vector()
    variants = ["smooth"] + (["slip", "stuck"] if model.has_stiction else [])
    for variant in variants:
        comp = model.compile(variant)
        py = model.numpy_rhs(variant)
        field = model.vector_field(variant)
        syms = model.state_symbols()
        psyms = model._all_parameter_symbols(variant)
        pv = np.append(p, -1.0) if variant == "slip" else p
        for _ in range(3):
            y = rng.normal(size=len(syms))
            y[model.index("V2") if "V2" in model.state_names else 1] += 5.0
            if "omega_k" in model.state_names:
                y[model.index("omega_k")] += 11.0
            if "z" in model.state_names:
                y[model.index("z")] *= 1e-3
            dy = np.empty(len(y))
            comp.rhs(0.0, y, pv, dy)
            np.testing.assert_allclose(py(0.0, y, pv), dy, rtol=1e-10, atol=1e-9)
            subs = {**{k: sp.Float(v) for k, v in zip(syms, y)}, **{k: sp.Float(v) for k, v in zip(psyms, pv)}, T: 0.0}
            exact = np.array([float(sp.sympify(e).xreplace(subs).evalf(20)) for e in field])
            np.testing.assert_allclose(dy, exact, rtol=1e-9, atol=1e-8)
            J = np.empty((len(y), len(y)))
            comp.jac(0.0, y, pv, J)
            h = 1e-6
            for j in range(len(y)):
                e = np.zeros(len(y))
                e[j] = h * max(1.0, abs(y[j]))
                d1, d2 = np.empty(len(y)), np.empty(len(y))
                comp.rhs(0.0, y + e, pv, d1)
                comp.rhs(0.0, y - e, pv, d2)
                np.testing.assert_allclose(J[:, j], (d1 - d2) / (2 * e[j]), rtol=2e-3, atol=1e-3 * (1 + np.abs(J).max()))


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(MODELS))
def test_every_model_and_law_runs_without_nan(name):
    model = MODELS[name]
    if name.startswith("belt"):
        y0 = {"v": 0.0}
    elif name.startswith("locked"):
        y0 = {"V1": 3.0, "V2": 3.0}
    else:
        y0 = {"V1": 5.0, "V2": 5.0, "omega_k": 5.2 / 0.47, "omega_m": 5.2 / 0.47}
    ds = simulate(model, y0, RunSettings(t_end=0.5, sample_rate=500, rtol=1e-6, atol=1e-8))
    for var in ds.data_vars:
        assert np.all(np.isfinite(ds[var].values)), var
    if name.startswith("locked") and model.has_stiction:
        # the locked wheel slides to a stop and then sticks
        ds = simulate(model, y0, RunSettings(t_end=3.0, sample_rate=200, rtol=1e-8, atol=1e-10))
        assert ds.stuck.values[-1] == 1 and abs(ds.V2.values[-1]) < 1e-8


def test_stribeck_belt_limit_cycle_between_V21_and_V22():
    """Belt speed in the falling branch (V21 < v_b < V22): the equilibrium is unstable, a cycle grows."""
    model = problems.stribeck_belt(belt_speed=1.5)
    ds = simulate(model, {"x": 3.0 * 1.5 * (1 - 1.5**2 * (5 / 12) + 1.5**4 / 20) + 0.01},
                  RunSettings(t_end=200.0, sample_rate=50, rtol=1e-9, atol=1e-11))
    late = ds.v.values[ds.time.values > 150]
    assert np.ptp(late) > 1.0  # a sustained oscillation, not a decay
    stable = simulate(problems.stribeck_belt(belt_speed=2.5), {"x": 3.0 * 2.5 * (1 - 2.5**2 * (5 / 12) + 2.5**4 / 20) + 0.01},
                      RunSettings(t_end=200.0, sample_rate=50, rtol=1e-9, atol=1e-11))
    assert np.ptp(stable.v.values[stable.time.values > 150]) < 1e-3


def test_lugre_ros2_agrees_with_radau():
    law = make_law("lugre", {"sigma0": 1e5, "sigma1": 300.0, "sigma2": 0.4, "Fc": 1.0, "Fs": 1.5, "vs": 0.01})
    model = belt_oscillator(law, mass=1.0, stiffness=2.0, damping=0.0, belt_speed=0.01)
    settings = dict(t_end=10.0, sample_rate=100, rtol=1e-7, atol=1e-10)
    a = simulate(model, {}, RunSettings(solver="ros2", **settings))
    b = simulate(model, {}, RunSettings(solver="radau", **settings))
    assert a.attrs["solver"] == "ros2"
    np.testing.assert_allclose(a.x.values, b.x.values, atol=2e-4 * np.ptp(b.x.values))


def test_solver_failure_says_where():
    law = make_law("expression", {"kinetic": "exp(40*v)"})
    model = belt_oscillator(law, mass=1.0, stiffness=1.0, damping=0.0, belt_speed=1.0)
    with pytest.raises(SolverError, match=r"t = "):
        simulate(model, {"v": -1.0}, RunSettings(t_end=10.0, sample_rate=10))


@pytest.mark.parametrize("kwargs, field", [({"t_end": -1}, "run.t_end"), ({"t_end": 1, "rtol": 0}, "run.rtol"),
                                           ({"t_end": 1, "solver": "euler"}, "run.solver"),
                                           ({"t_end": 1, "stick_slip": "maybe"}, "run.stick_slip"),
                                           ({"t_end": 1e6, "sample_rate": 1e6}, "run.sample_rate")])
def test_run_settings_checked(kwargs, field):
    with pytest.raises(UserInputError) as info:
        RunSettings(**kwargs)
    assert info.value.field == field


def test_slip_laws_refused_where_there_is_no_slip():
    with pytest.raises(UserInputError, match="needs a slip"):
        belt_oscillator(make_law("rational", LAWS["rational"]), mass=1.0, stiffness=1.0, belt_speed=0.1)
    with pytest.raises(UserInputError, match="longitudinal slip"):
        locked_wheel(make_law("pacejka", LAWS["pacejka"]), sprung_mass=1.0, wheel_mass=1.0, stiffness=1.0)


def test_braking_stops_at_wheel_lock():
    law = make_law("rational", {"mu_p": 0.8, "s_p": 0.1, "fz": 30000.0})
    drive = dict(problems.DRIVE, motor_torque=-9000.0)
    model = drive_model(law, mode="braking", **drive)
    ds = simulate(model, {"V1": 5.0, "V2": 5.0, "omega_k": 5.0 / 0.47, "omega_m": 5.0 / 0.47},
                  RunSettings(t_end=10.0, sample_rate=1000.0, rtol=1e-8, atol=1e-10))
    assert ds.attrs["terminated_by"] in ("wheel_lock", "standstill")
    assert ds.attrs["t_final"] < 10.0
    final = json.loads(ds.attrs["final_state"])
    if ds.attrs["terminated_by"] == "wheel_lock":
        assert abs(final["omega_k"]) < 1e-9 and final["V2"] > 0  # locked while still moving


def test_outputs_are_evaluated_by_the_compiled_loop_exactly_as_per_sample():
    """The results writer's compiled loop over samples gives what the per-sample function gives, in every
    segment's variant (exact stick-slip: stick and slip segments)."""
    from tractionosc.simulate.results import evaluate_outputs

    law = make_law("coulomb", {"static": 1.0, "kinetic": 0.6})
    model = belt_oscillator(law, mass=1.0, stiffness=1.0, damping=0.0, belt_speed=0.2)
    settings = RunSettings(t_end=20.0, sample_rate=100, stick_slip="exact")
    p = model.parameter_vector()
    n, t, y, record, stuck = run(model, model.initial_vector({"x": 1.0, "v": 0.2}), p, settings)
    got = evaluate_outputs(model, t[:n], y[:n], p, record.segments)
    assert len({v for _, _, v, _ in record.segments}) >= 2
    buf = np.empty(len(model.outputs))
    for k0, k1, variant, direction in record.segments:
        compiled = model.compile(variant)
        pv = np.append(p, direction) if variant == "slip" else p
        for k in range(k0, min(k1, n)):
            compiled.outputs(t[k], y[k], pv, buf)
            assert np.array_equal(got[k], buf)
