"""Every law: its SymPy, NumPy and compiled forms agree; its defining properties hold; bad parameters fail clearly."""

import math

import numpy as np
import pytest
import sympy as sp

from tractionosc.errors import UserInputError
from tractionosc.laws import (LAWS, Coulomb, LuGre, RationalAdhesion, StribeckExponential, StribeckPolynomial,
                              make_law)
from tractionosc.laws.base import LawDomainError
from tractionosc.laws.stribeck import BrakeTorque

FAMILIES = sorted(LAWS)


def test_all_eight_families_registered():
    assert set(FAMILIES) == {"coulomb", "stribeck-poly", "stribeck-exp", "rational", "pacejka", "lugre",
                             "brake-poly", "expression"}


def _sample_points(law, n=9):
    rng = np.random.default_rng(1)
    lo, hi = law.example_range
    pts = [np.linspace(lo, hi, n) + 1e-3 * (hi - lo)]  # avoid exactly 0 (sign conventions at 0 differ)
    if len(law.variables) == 2:  # LuGre: (v, z)
        pts.append(rng.uniform(-2e-5, 2e-5, n))
    return pts


@pytest.mark.parametrize("family", FAMILIES)
def test_symbolic_numeric_and_compiled_forms_agree(family):
    law = make_law(family, LAWS[family].example)
    expr = law.expression()
    syms = list(law.variable_symbols().values())
    points = _sample_points(law)
    numeric = np.asarray(law(*points), dtype=float)
    for i in range(len(points[0])):
        args = [float(p[i]) for p in points]
        symbolic = float(expr.subs(dict(zip(syms, args))).evalf(30))
        compiled = law.compiled(*args)
        assert symbolic == pytest.approx(numeric[i], rel=1e-10, abs=1e-12)
        assert compiled == pytest.approx(numeric[i], rel=1e-10, abs=1e-12)


# LuGre is dynamic (its steady state is tested below); the Magic Formula has shifts SHx, SVx, so is not odd.
@pytest.mark.parametrize("family", [f for f in FAMILIES if f not in ("lugre", "pacejka")])
def test_odd_laws_are_odd(family):
    law = make_law(family, LAWS[family].example)
    lo, hi = law.example_range
    x = np.linspace(1e-3, hi, 50)
    np.testing.assert_allclose(law(-x), -law(x), rtol=1e-12, atol=1e-14)


class TestStribeckPolynomial:
    law = StribeckPolynomial(k=2.0, V21=0.7, V22=1.3)

    def test_extrema_at_V21_and_V22(self):
        v = sp.Symbol("v", real=True)
        expr = self.law.expression()
        d = sp.diff(expr, self.law.variable_symbols()["v"])
        assert float(d.subs(self.law.variable_symbols()["v"], 0.7)) == pytest.approx(0, abs=1e-12)
        assert float(d.subs(self.law.variable_symbols()["v"], 1.3)) == pytest.approx(0, abs=1e-12)
        vv = np.linspace(0, 2, 400001)
        f = self.law(vv)
        assert vv[np.argmax(f[vv < 1.0])] == pytest.approx(0.7, abs=1e-4)
        assert vv[vv > 1.0][np.argmin(f[vv > 1.0])] == pytest.approx(1.3, abs=1e-4)

    def test_closed_forms_of_erratum_1_and_2(self):
        law = self.law
        # F'(V) = k (V² − V21²)(V² − V22²)/(V21² V22²), exactly, with the parameters as symbols
        expr = law.expression(substitute=False)
        syms = law.parameter_symbols()
        v = law.variable_symbols()["v"]
        closed = syms["k"] * (v**2 - syms["V21"] ** 2) * (v**2 - syms["V22"] ** 2) / (syms["V21"] ** 2 * syms["V22"] ** 2)
        assert sp.simplify(sp.diff(expr, v) - closed) == 0
        vv = np.linspace(-2, 2, 11)
        np.testing.assert_allclose(law.derivative(vv),
                                   [float(sp.diff(law.expression(), v).subs(v, x)) for x in vv], rtol=1e-12, atol=1e-12)
        assert law(law.V22) == pytest.approx(law.force_at_minimum, rel=1e-12)
        assert law.discriminant == pytest.approx(((1.3**2 - 0.7**2) / (0.7**2 * 1.3**2)) ** 2, rel=1e-12)
        assert law.g1 == pytest.approx((0.7**2 + 1.3**2) / (3 * 0.7**2 * 1.3**2))
        assert law.g2 == pytest.approx(1 / (5 * 0.7**2 * 1.3**2))

    def test_positive_for_positive_speed_iff_condition(self):
        ok = StribeckPolynomial(k=1, V21=1, V22=math.sqrt(5) * 0.999)
        assert np.all(ok(np.linspace(1e-6, 10, 10001)) > 0)
        with pytest.raises(LawDomainError, match="sqrt\\(5\\)"):
            StribeckPolynomial(k=1, V21=1, V22=math.sqrt(5) * 1.001)

    @pytest.mark.parametrize("k, v1, v2, field", [(1, 1, 1, "V22"), (1, 2, 1, "V22"), (1, 0, 1, "V21"),
                                                    (1, -1, 1, "V21"), (0, 1, 2, "k"), (1, 1, 3, "V22")])
    def test_validity_check(self, k, v1, v2, field):
        with pytest.raises(LawDomainError) as info:
            StribeckPolynomial(k=k, V21=v1, V22=v2)
        assert info.value.field == field
        assert "sqrt(5)" in info.value.one_line()  # the allowed range is stated


def test_brake_law_same_family():
    law = BrakeTorque(k=3.0, omega1=10.0, omega2=15.0)
    w = np.linspace(0, 20, 200001)
    m = law(w)
    assert w[np.argmax(m[w < 12.5])] == pytest.approx(10.0, abs=1e-3)
    assert w[w > 12.5][np.argmin(m[w > 12.5])] == pytest.approx(15.0, abs=1e-3)
    with pytest.raises(LawDomainError):
        BrakeTorque(k=3.0, omega1=10.0, omega2=25.0)


def test_rational_peak():
    law = RationalAdhesion(mu_p=0.85, s_p=0.12, fz=1000.0)
    assert law.mu(0.12) == pytest.approx(0.85, rel=1e-14)
    assert law.mu(-0.12) == pytest.approx(-0.85, rel=1e-14)
    s = np.linspace(0, 2, 2000001)
    assert s[np.argmax(law.mu(s))] == pytest.approx(0.12, abs=1e-6)
    assert law(0.12) == pytest.approx(850.0)
    with pytest.raises(LawDomainError):
        RationalAdhesion(mu_p=0.8, s_p=0.0)


def test_regularised_coulomb_tends_to_exact():
    v = np.array([-0.3, -0.05, -0.01, 0.01, 0.05, 0.3])
    errors = []
    for eps in (1e-1, 1e-2, 1e-3, 1e-4):
        for kind in ("tanh", "atan"):
            law = Coulomb(static=1.2, kinetic=1.0, eps=eps, regularisation=kind)
            errors.append((kind, eps, np.max(np.abs(law(v) - law.sliding_force(v)))))
    for kind in ("tanh", "atan"):
        errs = [e for k, _, e in errors if k == kind]
        assert all(b < a for a, b in zip(errs, errs[1:]))  # monotone convergence
        assert errs[-1] < 1e-2
    # the stated tanh bound 2 exp(-2|v|/eps)
    law = Coulomb(static=1.2, kinetic=1.0, eps=1e-2)
    assert np.all(np.abs(law(v) - law.sliding_force(v)) <= 2 * np.exp(-2 * np.abs(v) / 1e-2) + 1e-15)


def test_coulomb_checks():
    with pytest.raises(LawDomainError):
        Coulomb(static=0.5, kinetic=1.0)
    with pytest.raises(LawDomainError):
        Coulomb(static=1.0, kinetic=0.0)
    with pytest.raises(LawDomainError):
        Coulomb(static=1.0, kinetic=0.5, eps=0.0)
    law = Coulomb(static=1.0, kinetic=0.5)
    assert law.can_stick(0.99) and not law.can_stick(1.01)


def test_lugre_steady_state_equals_stribeck_curve():
    lugre = LuGre(sigma0=1e5, sigma1=300.0, sigma2=0.4, Fc=1.0, Fs=1.5, vs=0.01, delta=2.0)
    stribeck = StribeckExponential(Fs=1.5, Fc=1.0, vs=0.01, delta=2.0, sigma2=0.4)
    v = np.concatenate([-np.logspace(-4, 0, 30), np.logspace(-4, 0, 30)])
    z = lugre.steady_bristle(v)
    np.testing.assert_allclose(lugre.bristle_rate(v, z), 0.0, atol=1e-12)
    np.testing.assert_allclose(lugre(v, z), stribeck(v), rtol=1e-12)


def test_lugre_relaxes_to_steady_state():
    from scipy.integrate import solve_ivp

    lugre = LuGre(**LuGre.example)
    v = 0.02
    sol = solve_ivp(lambda t, z: [lugre.compiled_bristle_rate(v, z[0])], (0, 0.05), [0.0], method="Radau",
                    rtol=1e-10, atol=1e-14)
    assert lugre(v, sol.y[0, -1]) == pytest.approx(float(lugre.steady_state(v)), rel=1e-6)


def test_stribeck_exp_values():
    law = StribeckExponential(Fs=2.0, Fc=1.0, vs=0.1, delta=1.0, sigma2=0.5)
    assert law(0.1) == pytest.approx(1 + math.exp(-1) + 0.05)
    assert law(1e-12) == pytest.approx(2.0)
    with pytest.raises(LawDomainError):
        StribeckExponential(Fs=0.5, Fc=1.0, vs=0.1)


def test_expression_law():
    law = make_law("expression", {"kinetic": "Fc + (Fs - Fc)*exp(-v/vs)", "static": 2.0,
                                  "parameters": {"Fc": 1.0, "Fs": 1.5, "vs": 0.1}})
    assert law(0.1) == pytest.approx(1 + 0.5 * math.exp(-1))
    assert law(-0.1) == pytest.approx(-(1 + 0.5 * math.exp(-1)))
    with pytest.raises(UserInputError, match="static"):
        make_law("expression", {"kinetic": "2 + v", "static": 1.0})
    with pytest.raises(UserInputError, match="unknown name"):
        make_law("expression", {"kinetic": "q*v"})
    with pytest.raises(UserInputError, match="reserved"):
        make_law("expression", {"kinetic": "v", "parameters": {"v": 1.0}})


@pytest.mark.parametrize("family, mapping, needle", [
    ("nope", {}, "unknown law"),
    ("coulomb", {"static": 1.0}, "missing key 'kinetic'"),
    ("coulomb", {"static": 1.0, "kinetic": 0.5, "colour": 1}, "unknown key"),
    ("coulomb", {"static": "1 m", "kinetic": 0.5}, "not a force"),
    ("stribeck-poly", {"k": 1, "V21": "2 km/h", "V22": "1 km/h"}, "must exceed"),
    ("stribeck-poly", {"k": 1, "V21": True, "V22": 2}, "boolean"),
    ("rational", {"mu_p": float("nan"), "s_p": 0.1}, "finite"),
])
def test_make_law_errors_name_the_field(family, mapping, needle):
    with pytest.raises(UserInputError) as info:
        make_law(family, mapping, source="run.toml")
    text = info.value.one_line()
    assert text.startswith("run.toml: ")
    assert needle in text


def test_units_accepted_in_law_parameters():
    law = make_law("stribeck-poly", {"k": "1 N*s/m", "V21": "3.6 km/h", "V22": "7.2 km/h"})
    assert law.V21 == pytest.approx(1.0) and law.V22 == pytest.approx(2.0)
