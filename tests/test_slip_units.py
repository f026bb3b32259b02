"""Slip definitions of SPEC §1 and quantity parsing at the boundary."""

import numpy as np
import pytest

from tractionosc import slip
from tractionosc.errors import UserInputError
from tractionosc.units import to_si


def test_slip_definitions_and_conversions():
    r, v = 0.5, 10.0
    omega = np.array([18.0, 20.0, 22.0, 30.0])  # braking, free rolling, driving, spinning
    k = slip.kappa(omega, r, v)
    np.testing.assert_allclose(k, (omega * r - v) / v)
    sb = slip.braking_slip(omega, r, v)
    st = slip.traction_slip(omega, r, v)
    np.testing.assert_allclose(sb, (v - omega * r) / v)
    np.testing.assert_allclose(st, (v - omega * r) / (omega * r))
    np.testing.assert_allclose(slip.kappa_to_braking(k), sb)
    np.testing.assert_allclose(slip.braking_to_kappa(sb), k)
    np.testing.assert_allclose(slip.kappa_to_traction(k), st)
    np.testing.assert_allclose(slip.traction_to_kappa(st), k)
    assert k[2] > 0 and sb[0] > 0 and st[2] < 0  # signs as documented
    np.testing.assert_allclose(slip.sliding_velocity(v, omega, r), v - omega * r)


def test_slip_is_finite_at_standstill_and_lock():
    for f in (slip.kappa, slip.braking_slip, slip.traction_slip):
        values = f(np.array([0.0, 0.0, 1.0]), 0.5, np.array([0.0, 1.0, 0.0]))
        assert np.all(np.isfinite(values))
    assert slip.kappa(0.0, 0.5, 10.0) == pytest.approx(-1.0)  # locked wheel
    assert np.isinf(slip.kappa_to_traction(-1.0))


def test_transient_slip_relaxes_to_steady_slip():
    from scipy.integrate import solve_ivp

    r, v, omega, sigma = 0.5, 5.0, 11.0, 0.8
    sol = solve_ivp(lambda t, y: [slip.transient_slip_rate(y[0], omega, r, v, sigma)], (0, 3.0), [0.0],
                    rtol=1e-10, atol=1e-12)
    assert sol.y[0, -1] == pytest.approx(slip.kappa(omega, r, v), rel=1e-6)
    # at standstill the rate is finite (no division by the speed)
    assert np.isfinite(slip.transient_slip_rate(0.1, 0.0, r, 0.0, sigma))


@pytest.mark.parametrize("text, kind, expected", [
    ("70 km/h", "speed", 70 / 3.6), ("2000 rpm", "angular_speed", 2000 * 2 * np.pi / 60),
    ("275 mm", "length", 0.275), ("18 t", "mass", 18000.0), ("1.2e5 N*m/rad", "torsional_stiffness", 1.2e5),
    ("125 kW", "power", 125e3), ("2 ms", "time", 2e-3), ("3", "length", 3.0), (4, "force", 4.0),
    ("0.15 kg*m**2", "inertia", 0.15), ("750 kN/m", "stiffness", 750e3), ("2550 mm", "length", 2.55),
])
def test_quantities_convert_once_to_si(text, kind, expected):
    assert to_si(text, kind) == pytest.approx(expected, rel=1e-12)


@pytest.mark.parametrize("value, kind", [("70 km/h", "mass"), ("3 furlongs per", "length"), (True, "length"),
                                         (float("nan"), "length"), ("inf m", "length"), ([1], "length"),
                                         ("x" * 200, "length"), ("__import__('os')", "length")])
def test_bad_quantities_refused(value, kind):
    with pytest.raises(UserInputError) as info:
        to_si(value, kind, field="vehicle.x", source="bus.toml")
    assert info.value.one_line().startswith("bus.toml: vehicle.x: ")
