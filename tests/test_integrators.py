"""Every integration method of the table over every model kind — a symbolic model and the bus twin — as diffrax's
``all_ode_solvers`` runs each solver over its tests."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from .reference import problems
from tractionosc.bus.scenario import load_scenario
from tractionosc.bus.twin import BusTwin
from tractionosc.errors import UserInputError
from tractionosc.integrators import INDEX, METHODS, assembly, methods
from tractionosc.models.base import EventSpec
from tractionosc.simulate import RunSettings, simulate
from tractionosc.simulate.solvers import run_segment

NAMES = [m.name for m in METHODS]


def _fixed_steps(model, name, h, t_end=2.0):
    """The harmonic oscillator x'' = −4x from x = 1 at the fixed step ``h``: (error at t_end, the run's stats)."""
    comp = model.compile("smooth")
    out_t, out_y = np.empty(1), np.empty((1, 2))
    seg = run_segment(comp, name, 0.0, t_end, np.array([1.0, 0.0]), model.parameter_vector(), rtol=1e-6,
                      atol=1e-9, max_step=math.inf, fixed_step=h, out_t=out_t, out_y=out_y, sample_dt=1e9, k0=0)
    error = abs(seg.y[0] - math.cos(2.0 * seg.t)) + abs(seg.y[1] + 2.0 * math.sin(2.0 * seg.t))
    return error, seg.stats


def _observed_order(model, name, order):
    hs = [0.004, 0.002, 0.001] if order <= 2 else [0.02, 0.01, 0.005]
    errors = [_fixed_steps(model, name, h)[0] for h in hs]
    return [math.log2(e1 / e2) for e1, e2 in zip(errors, errors[1:])]


def test_the_loop_reads_the_tables_columns():
    """Row i is the loop's copy ``integrate_<name>`` with the row's step in it: the convergence test below finds a
    row whose order is not its step's."""
    text = assembly.loop_source()
    assert tuple(NAMES) == ("dopri5", "rk4", "ros2") and list(INDEX.values()) == list(range(len(METHODS)))
    assert "ORDER = np.array([5.0, 4.0, 2.0])" in text and "PI_BETA = np.array([0.04, 0.0, 0.0])" in text
    assert [m.name for m in METHODS if m.stiff] == ["ros2"] and [m.name for m in METHODS if not m.adaptive] == ["rk4"]


def test_the_shipped_tableaux_meet_their_rows_order_conditions():
    """Butcher's order conditions against known orders: Dormand–Prince 5 with its embedded 4, classical RK4 4;
    Heun's (explicit trapezoid) 2 and Kutta's 3 as references that are not methods of the table; every row of the
    table that is a tableau has the order and stages its conditions give. A tableau whose rows do not sum to its
    nodes is refused."""
    from fractions import Fraction as F

    from tractionosc.integrators.steps import dopri5, rk4
    from tractionosc.integrators.tableau import ExplicitTableau

    dp = dopri5.TABLEAU
    assert (dp.order(), dp.order(dp.embedded_weights()), dp.fsal, dp.stages) == (5, 4, True, 5)
    assert (rk4.TABLEAU.order(), rk4.TABLEAU.fsal, rk4.TABLEAU.stages) == (4, False, 3)
    import importlib

    for row in METHODS:  # every row that is a tableau: its order column is what its conditions give
        tableau = getattr(importlib.import_module(f"tractionosc.integrators.steps.{row.name}"), "TABLEAU", None)
        if tableau is not None:
            assert (tableau.order(), tableau.stages) == (row.order, row.stages), row.name
    heun = ExplicitTableau(c=(F(0), F(1)), a=((F(0), F(0)), (F(1), F(0))), b=(F(1, 2), F(1, 2)))
    kutta = ExplicitTableau(c=(F(0), F(1, 2), F(1)), a=((0, 0, 0), (F(1, 2), 0, 0), (-1, 2, 0)),
                            b=(F(1, 6), F(2, 3), F(1, 6)))
    assert (heun.order(), kutta.order()) == (2, 3)
    with pytest.raises(ValueError, match="sum to c"):
        ExplicitTableau(c=(0, F(1, 2)), a=((0, 0), (F(1, 3), 0)), b=(0, 1))


@pytest.mark.parametrize("name", NAMES)
def test_symbolic_model_converges_at_the_tables_order(name):
    m = methods.method(name)
    observed = _observed_order(problems.harmonic(), name, m.order)
    assert all(abs(o - m.order) < 0.25 for o in observed), observed


@pytest.mark.parametrize("name", NAMES)
def test_evaluations_per_step_are_the_tables(name):
    """At a fixed step there is no starting-step estimate and no rejection: n_f = 1 + evaluations × steps."""
    m = methods.method(name)
    _, stats = _fixed_steps(problems.harmonic(), name, 0.01)
    nfev, accepted, rejected, njac = (int(v) for v in stats)
    assert accepted == 200 and rejected == 0
    assert nfev == 1 + m.evaluations * accepted
    assert njac == (accepted if m.stiff else 0)


@pytest.mark.parametrize("name", NAMES)
def test_symbolic_model_dense_output_and_events(name):
    """Samples on the dense output, a non-terminal event and a terminal one, located on it, for every method."""
    model = problems.harmonic()
    model.events = (EventSpec("x_down", model.symbols["x"], -1, False),
                    EventSpec("v_stop", model.symbols["v"] - 1.0, +1, True))
    settings = RunSettings(t_end=3.0, sample_rate=100, rtol=1e-10, atol=1e-12, solver=name, step=1e-3)
    ds = simulate(model, {"x": 1.0}, settings)
    # x = cos 2t falls through zero at π/4; v = −2 sin 2t rises through +1 at 7π/12 (terminal)
    assert list(ds.attrs["event_times"]) == pytest.approx([math.pi / 4, 7 * math.pi / 12], abs=1e-9)
    assert ds.attrs["terminated_by"] == "v_stop"
    tol = {"dopri5": 1e-9, "rk4": 1e-10, "ros2": 1e-6}[name]
    assert np.max(np.abs(ds.x.values - np.cos(2 * ds.time.values))) < tol


def test_every_method_is_in_the_engine_and_refused_when_unknown():
    for name in NAMES:
        assert RunSettings(t_end=1.0, solver=name).solver == name
    with pytest.raises(UserInputError, match="run.solver"):
        RunSettings(t_end=1.0, solver="euler")


# ---- the bus twin -------------------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def flat_twin():
    """``straight-accel-dry`` on a flat road, its first second: the drive line, the tyres' relaxation, the
    suspension and the control unit's 1 kHz clock (lazy and eager ticks) in one run."""
    sc = dataclasses.replace(load_scenario("straight-accel-dry"), road_profile="flat", t_end=1.0)
    return BusTwin.from_scenario(sc)


@pytest.fixture(scope="module")
def twin_reference(flat_twin):
    t, y, *_ = flat_twin.integrate(rtol=1e-10)
    return t, y


@pytest.mark.slow
@pytest.mark.parametrize("name", NAMES)
def test_bus_twin_runs_every_method_to_the_same_trajectory(name, flat_twin, twin_reference):
    m = methods.method(name)
    t_ref, y_ref = twin_reference
    # a fixed step for a method without an error estimate; a tolerance that a low order meets in ~10^4 steps
    kwargs = {"step": 2e-4} if not m.adaptive else {"rtol": 1e-7 if m.order >= 4 else 1e-5}
    t, y, stats, status, _ = flat_twin.integrate(solver=name, **kwargs)
    assert status == 0 and np.array_equal(t, t_ref)
    scale = np.maximum(np.abs(y_ref).max(axis=0), 1.0)
    assert np.max(np.abs(y - y_ref) / scale) < 1e-4, name
    balance = flat_twin.power_balance(y)
    assert balance["power_balance_residual"] < 1e-4, (name, balance)
    assert (int(stats[3]) > 0) == m.stiff  # the twin's finite-difference Jacobian, only where the method needs it


def test_bus_twin_refuses_an_unknown_method_and_rk4_without_a_step(flat_twin):
    with pytest.raises(UserInputError, match="no solver 'euler'"):
        flat_twin.integrate(solver="euler")
    with pytest.raises(UserInputError, match="fixed step"):
        flat_twin.integrate(solver="rk4")
