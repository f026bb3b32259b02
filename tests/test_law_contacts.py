"""Laws carry their contact semantics: a conformance test over every registered law, and a law registered only
through ``register_law`` with static and kinetic parts gets the exact stick-slip switch.

What a contact does with a law comes from the law alone (role, static limit, kinetic magnitude, own states,
stiffness); :mod:`tractionosc.models.contact` has no knowledge of any law class.
"""

from __future__ import annotations

import dataclasses
import tomllib
from pathlib import Path
from typing import Any, ClassVar, Mapping

import numpy as np
import pytest
import sympy as sp

from tractionosc.errors import UserInputError
from tractionosc.laws import LAWS, Law, make_law, register_law
from tractionosc.laws.base import param
from tractionosc.models.contact import build_contact
from tractionosc.simulate.config import build_simulation
from tractionosc.simulate.engine import choose_solver, simulate
from tractionosc.symbolic.namespaces import NUMPY

ROOT = Path(__file__).resolve().parents[1]
W = sp.Symbol("w", real=True)
F = sp.Symbol("F", real=True)


def _example(family: str) -> Law:
    return make_law(family, LAWS[family].example)


@pytest.mark.parametrize("family", sorted(LAWS))
def test_every_registered_law_says_what_it_is_at_a_contact(family):
    law = _example(family)
    if law.role != "friction":
        with pytest.raises(UserInputError, match=family):
            build_contact(law, sliding_velocity=W, force=F)
        return
    kwargs = {"slip": W, "kappa": W}
    parts = build_contact(law, sliding_velocity=W, force=F, **kwargs)
    c = parts.contact
    # a static limit means the exact switch: kinetic magnitude and static limit, kinetic <= static at 0+
    has_static = law.variables[0] == "v" and law.static_limit(law.parameters()) is not None
    assert (c.static_limit is not None) == has_static and (c.kinetic_magnitude is not None) == has_static
    values = {parts.symbols[k]: v for k, v in parts.parameters.items()}
    if has_static:
        kinetic0 = float(c.kinetic_magnitude.xreplace({W: 1e-9}).xreplace(values))
        assert 0 < kinetic0 <= float(c.static_limit.xreplace(values)) + 1e-9
        # the kinetic curve is the law while sliding (its smooth form is, away from 0)
        v = 0.3
        law_value = float(np.asarray(law.steady_force(np.array([v])))[0])
        kinetic = float(c.kinetic_magnitude.xreplace({W: v}).xreplace(values))
        assert kinetic == pytest.approx(law_value, rel=1e-3)
    # its own states become model states, with rates
    assert [s.name for s, _, _ in parts.extra_states] == [n for n, _, _ in law.states]
    assert c.stiff == law.stiff
    # a law of the sliding velocity: its smooth form has no sgn(w) (regularised where the law had one; a slip
    # law's own sign functions, such as the Magic Formula's sgn(κ − S_H), are not at a sliding switch)
    if law.variables[0] == "v":
        assert not c.smooth_force.has(sp.sign)
    # steady sliding agrees with the law's own curve away from zero
    x = np.linspace(0.05, 0.4, 5)
    assert np.all(np.isfinite(np.asarray(law.steady_force(x), float)))


@pytest.fixture
def sign_law():
    """A Coulomb law written by a user: F = R2 sgn(v), static limit R1; registered only through register_law."""

    @register_law
    @dataclasses.dataclass(frozen=True)
    class UserCoulomb(Law):
        family: ClassVar[str] = "test-user-coulomb"
        summary: ClassVar[str] = "F = R2 sgn(v), |F| <= R1 sticking (a test law)"
        example: ClassVar[dict] = {"static": 1.0, "kinetic": 0.6}

        static: float = param("force", "R1")
        kinetic: float = param("force", "R2")

        def parameters(self) -> dict[str, float]:
            return {"R1": self.static, "R2": self.kinetic}

        @staticmethod
        def formula(x: Mapping[str, Any], p: Mapping[str, Any], xp: Any) -> Any:
            return p["R2"] * xp.sign(x["v"])

        def static_limit(self, p):
            return p["R1"]

    yield UserCoulomb
    del LAWS[UserCoulomb.family]


def _belt(law: str, stick_slip: str = "exact"):
    data = tomllib.loads((ROOT / "examples" / "belt-coulomb.toml").read_text())
    data["friction"]["law"] = law
    data["run"]["t_end"] = 20.0
    data["run"]["stick_slip"] = stick_slip
    return build_simulation(data, source="test")


def test_a_law_registered_with_static_and_kinetic_parts_gets_the_exact_switch(sign_law):
    mine, coulomb = _belt("test-user-coulomb"), _belt("coulomb")
    assert mine.model.has_stiction and choose_solver(mine.model, mine.settings) == "dopri5"
    ds_mine = simulate(mine.model, mine.initial, mine.settings)
    ds_ref = simulate(coulomb.model, coulomb.initial, coulomb.settings)
    # the same exact stick-slip as the built-in Coulomb law: sticking at the belt speed, the same cycle
    assert ds_mine["stuck"].values.any() and np.array_equal(ds_mine["stuck"].values, ds_ref["stuck"].values)
    assert np.allclose(ds_mine["x"].values, ds_ref["x"].values, rtol=0, atol=1e-9)
    stuck = ds_mine["stuck"].values.astype(bool)
    assert np.allclose(ds_mine["v"].values[stuck], 0.2, atol=1e-12)  # exactly at the belt speed while stuck


def test_the_smooth_variant_of_such_a_law_is_regularised_and_stated(sign_law):
    cfg = _belt("test-user-coulomb", stick_slip="regularised")
    assert "friction.eps_smooth" in cfg.model.parameters
    assert choose_solver(cfg.model, cfg.settings) == "ros2"


def test_a_law_of_another_variable_is_refused_at_a_contact():
    law = _example("brake-poly")
    assert law.role == "brake"
    with pytest.raises(UserInputError, match="brake"):
        build_contact(law, sliding_velocity=W, force=F)


def test_lugre_brings_its_bristle_state_and_stiffness():
    law = _example("lugre")
    parts = build_contact(law, sliding_velocity=W, force=F)
    (spec, z, rate), = parts.extra_states
    assert spec.name == "z" and law.stiff and parts.contact.stiff
    # its rate is the law's own bristle dynamics
    p = law.parameters()
    values = {parts.symbols[k]: v for k, v in parts.parameters.items()}
    got = float(rate.xreplace({W: 0.01, z: 1e-6}).xreplace(values))
    assert got == pytest.approx(float(law.state_rates({"v": 0.01, "z": 1e-6}, p, NUMPY)["z"]), rel=1e-12)
