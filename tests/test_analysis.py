"""Hopf analysis against textbook systems and derived formulas; limit cycles; reductions; Bendixson."""

import math

import numpy as np
import pytest

from tractionosc.analysis.bendixson import slice_divergence
from tractionosc.analysis.cycles import continue_cycles, shoot
from tractionosc.analysis.hopf import SymbolicDerivatives, find_hopf, follow_equilibria
from tractionosc.analysis.reduced import reduce_drive
from tractionosc.errors import UserInputError
from tractionosc.laws import make_law
from tractionosc.models import belt_oscillator, drive_model
from tractionosc.models.system import build_system
from tractionosc.simulate import RunSettings, simulate


def system(eqs, params, states=("x", "y")):
    return build_system({"system": {"name": "s", "states": list(states)}, "parameters": params, "equations": eqs},
                        source="test.toml")


VDP = system({"x": "y", "y": "-x + (mu - x**2)*y"}, {"mu": -0.5})
RAYLEIGH = system({"x": "y", "y": "-x + (mu - y**2)*y"}, {"mu": -0.5})
BRUSSELATOR = system({"x": "A - (B + 1)*x + x**2*y", "y": "B*x - x**2*y"}, {"A": 1.0, "B": 1.0})


@pytest.mark.parametrize("model, param, low, high, guess, at, l1", [
    (VDP, "mu", -0.5, 0.5, None, 0.0, -0.25),
    (RAYLEIGH, "mu", -0.5, 0.5, None, 0.0, -0.75),
    (BRUSSELATOR, "B", 1.0, 3.0, {"x": 1.0, "y": 1.0}, 2.0, -0.5),
])
def test_textbook_first_lyapunov_coefficients(model, param, low, high, guess, at, l1):
    points, _ = find_hopf(model, param, low, high, guess=guess)
    assert len(points) == 1
    h = points[0]
    assert h.value == pytest.approx(at, abs=1e-9)
    assert h.omega == pytest.approx(1.0, rel=1e-9)
    assert h.l1 == pytest.approx(l1, rel=1e-9)
    assert h.l1_gh == pytest.approx(l1, rel=1e-9)  # Guckenheimer–Holmes: l1 = 2a
    assert h.criticality == "supercritical"


@pytest.mark.parametrize("sigma", [1.0, -1.0, 0.3])
def test_normal_form_sign_and_size(sigma):
    """ẋ = μx − y + σx r², ẏ = x + μy + σy r²: G&H a = σ, so l1 = 2σ (sub- for σ > 0)."""
    model = system({"x": f"mu*x - y + {sigma}*x*(x**2 + y**2)", "y": f"x + mu*y + {sigma}*y*(x**2 + y**2)"},
                   {"mu": -0.3})
    h = find_hopf(model, "mu", -0.3, 0.3)[0][0]
    assert h.l1 == pytest.approx(2 * sigma, rel=1e-9) and h.l1_gh == pytest.approx(2 * sigma, rel=1e-9)
    assert h.criticality == ("subcritical" if sigma > 0 else "supercritical")


def _stribeck_third(k, v1, v2, v):
    g1 = (v1**2 + v2**2) / (3 * v1**2 * v2**2)
    g2 = 1 / (5 * v1**2 * v2**2)
    return k * (-6 * g1 + 60 * g2 * v**2)


@pytest.mark.parametrize("k, v1, v2, m, c", [(3.0, 1.0, 2.0, 1.0, 1.0), (40.0, 0.5, 0.9, 2.0, 50.0),
                                            (1.0, 2.0, 4.0, 0.5, 8.0)])
def test_stribeck_belt_hopf_where_F_prime_vanishes(k, v1, v2, m, c):
    """Hopf points at F'(v_b) = 0, i.e. v_b = V21 and V22; l1 = f'''ω/(4(1 + ω²)), f''' = −F'''/m (Kuznetsov's
    formula by hand for A = [[0, 1], [−ω², 0]], docs/validation.md); both supercritical: F'''(V21), F'''(V22) > 0."""
    law = make_law("stribeck-poly", {"k": k, "V21": v1, "V22": v2})
    model = belt_oscillator(law, mass=m, stiffness=c, damping=0.0, belt_speed=0.3 * v1)
    points, _ = find_hopf(model, "belt_speed", 0.3 * v1, 1.5 * v2, guess={"x": float(law(0.3 * v1)) / c})
    assert [h.value for h in points] == pytest.approx([v1, v2], rel=1e-9)
    w2 = c / m
    for h, v in zip(points, (v1, v2)):
        f3 = -_stribeck_third(k, v1, v2, v) / m
        assert h.omega == pytest.approx(math.sqrt(w2), rel=1e-9)
        assert h.l1 == pytest.approx(f3 * math.sqrt(w2) / (4 * (1 + w2)), rel=1e-7)
        assert h.criticality == "supercritical"


def test_damping_moves_hopf_to_F_prime_minus_d():
    law = make_law("stribeck-poly", {"k": 3.0, "V21": 1.0, "V22": 2.0})
    model = belt_oscillator(law, mass=1.0, stiffness=1.0, damping=0.5, belt_speed=0.5)
    points, _ = find_hopf(model, "belt_speed", 0.5, 2.5, guess={"x": float(law(0.5))})
    for h in points:
        v = h.value
        assert 3.0 * (v**2 - 1) * (v**2 - 4) / 4 == pytest.approx(-0.5, abs=1e-8)  # F'(v_b) = −d


@pytest.mark.parametrize("value, tolerance", [(1.999, 0.02), (1.9999, 0.003), (1.001, 0.02), (1.0001, 0.003)])
def test_predicted_amplitude_matches_simulated_cycle(value, tolerance):
    """Just past each Hopf point the simulated cycle's amplitude approaches 2r|q_v|, r = √(−μ/(ω l1)), with a
    relative error ∝ the distance (measured: 12 %, 0.93 %, 0.09 % at 1e-2, 1e-3, 1e-4 from V22)."""
    law = make_law("stribeck-poly", {"k": 3.0, "V21": 1.0, "V22": 2.0})
    model = belt_oscillator(law, mass=1.0, stiffness=1.0, damping=0.0, belt_speed=0.5)
    points, _ = find_hopf(model, "belt_speed", 0.5, 2.5, guess={"x": float(law(0.5))})
    h = min(points, key=lambda p: abs(p.value - value))
    predicted = h.amplitudes(value)["v"]
    t_end = min(20000.0, 40.0 / abs(h.dmu * (value - h.value)))  # forty growth times
    ds = simulate(model, {"x": float(law(value)) + 0.7 * predicted}, RunSettings(t_end=t_end, sample_rate=20.0),
                  parameters={"belt_speed": value})
    late = ds.v.values[ds.time.values > 0.9 * t_end]
    assert np.ptp(late) / 2 == pytest.approx(predicted, rel=tolerance)


def test_vdp_cycles_continued_with_floquet_and_amplitude():
    h = find_hopf(VDP, "mu", -0.5, 0.5)[0][0]
    branch = continue_cycles(VDP, h, -0.5, 0.5, max_points=40)
    assert branch.cycles and not branch.folds
    for c in branch.cycles:
        assert c.stable
        if c.value < 0.02:
            assert c.amplitude["x"] == pytest.approx(2 * math.sqrt(c.value), rel=0.02)
        assert c.period == pytest.approx(2 * math.pi * (1 + c.value**2 / 16), rel=2e-3)  # Lindstedt: T = 2π(1 + μ²/16)


def test_bautin_fold_of_cycles_bounds_bistability():
    """ż = (μ + i)z + z|z|² − z|z|⁴: subcritical at μ = 0; unstable and stable cycles meet at the fold μ = −1/4."""
    model = system({"x": "mu*x - y + x*(x**2 + y**2) - x*(x**2 + y**2)**2",
                    "y": "x + mu*y + y*(x**2 + y**2) - y*(x**2 + y**2)**2"}, {"mu": -0.5})
    h = find_hopf(model, "mu", -0.5, 0.5)[0][0]
    assert h.criticality == "subcritical"
    branch = continue_cycles(model, h, -0.5, 0.5, max_points=150)
    assert branch.folds and branch.folds[0] == pytest.approx(-0.25, abs=5e-3)
    unstable = [c for c in branch.cycles if not c.stable]
    stable = [c for c in branch.cycles if c.stable]
    assert unstable and stable
    for c in branch.cycles:
        r2 = c.amplitude["x"] ** 2
        assert c.value + r2 - r2**2 == pytest.approx(0.0, abs=2e-4)  # on the exact cycle radius
    # stable cycles are the outer ones (r² > 1/2), unstable the inner ones
    assert all(c.amplitude["x"] ** 2 > 0.49 for c in stable) and all(c.amplitude["x"] ** 2 < 0.51 for c in unstable)


def test_shoot_rejects_nonsense():
    with pytest.raises(Exception):
        shoot(VDP, "mu", -0.5, np.array([0.0, 0.0]), 0.0)


def test_reduced_drive_eigenvalues_are_the_full_ones():
    law = make_law("stribeck-poly", {"k": 40000.0, "V21": 0.5, "V22": 0.9})
    full = drive_model(law, mode="traction", sprung_mass=4000.0, wheel_mass=400.0, stiffness=1.0e6, damping=2000.0,
                       wheel_inertia=30.0, rotor_inertia=70.0, shaft_stiffness=1.2e5, shaft_damping=50.0,
                       radius=0.47, motor_torque=3000.0)
    red = reduce_drive(full)
    d = SymbolicDerivatives(red, "motor_torque")
    from tractionosc.analysis.hopf import solve_equilibrium

    p = red.parameter_vector()
    x = solve_equilibrium(d, p, red.initial_vector({"w": 0.1}))
    reduced = np.sort_complex(np.linalg.eigvals(d.jac(x, p)))
    e, de, th, dth, w = x
    V = 5.0
    state = {"x1": e, "V1": V + de, "x2": 0.0, "V2": V, "phi_k": 0.0, "omega_k": (V + w) / 0.47,
             "phi_m": th, "omega_m": (V + w) / 0.47 + dth}
    J = np.array(full.jacobian(substitute=True).xreplace({full.symbols[k]: v for k, v in state.items()}),
                 dtype=float)
    full_eigs = np.linalg.eigvals(J)
    for lam in reduced:
        assert np.min(np.abs(full_eigs - lam)) < 1e-6 * max(1.0, abs(lam))
    # translation, rotation and the speed (the symmetries removed) give a defective triple zero: ~ε^(1/3) apart
    assert np.sum(np.abs(full_eigs) < 1e-4 * np.max(np.abs(full_eigs))) == 3


def test_bendixson_full_sliding_locus_and_discriminant():
    law = make_law("stribeck-poly", {"k": 40000.0, "V21": 0.5, "V22": 0.9})
    model = drive_model(law, mode="traction", sprung_mass=4000.0, wheel_mass=400.0, stiffness=1.0e6,
                        wheel_inertia=30.0, rotor_inertia=70.0, shaft_stiffness=1.2e5, radius=0.47,
                        motor_torque=3000.0)
    s = model.symbols
    slide = np.linspace(0.01, 1.3, 200)
    region = {"V2": np.full_like(slide, 5.0), "omega_k": (5.0 + slide) / 0.47}
    res = slice_divergence(model, "x2", "V2", sliding=s["V2"] - s["omega_k"] * s["radius"], region=region)
    assert res.classification == "sign-variable"
    V21, V22 = s["friction.V21"], s["friction.V22"]
    assert set(res.locus) == {V21, -V21, V22, -V22}
    # erratum 2: D ∝ ((V22² − V21²)/(V21² V22²))², zero only when V21 = V22
    assert res.discriminant.subs({V22: V21}) == 0
    assert float(res.discriminant.subs({V21: 0.5, V22: 0.9, s["friction.k"]: 1.0})) > 0
    body = slice_divergence(model, "x1", "V1", sliding=s["V2"] - s["omega_k"] * s["radius"], region=region)
    assert body.classification == "zero" and body.Q == 0


def test_hopf_input_errors():
    with pytest.raises(UserInputError):
        find_hopf(VDP, "nu", -1, 1)
    with pytest.raises(UserInputError):
        follow_equilibria(VDP, "mu", 1.0, -1.0)


@pytest.mark.slow
def test_conclusions_table():
    from tractionosc.analysis.conclusions import conclusions_table

    rows = conclusions_table()
    assert [r["row"] for r in rows] == list(range(1, 11))
    fields = {"row", "mode", "sliding", "slice", "Q", "classification", "locus", "L_paper", "paper_excitation",
              "paper_verdict", "l1", "hopf", "excitation", "limit_cycle_simulated", "agrees", "why"}
    assert all(fields <= set(r) for r in rows)
    # the paper's Bendixson classifications are reproduced by its own method
    assert [r["classification"] for r in rows] == ["zero", "sign-constant", "sign-constant", "zero", "sign-variable",
                                                   "sign-variable", "sign-constant", "sign-constant", "sign-variable",
                                                   "sign-variable"]
    by_row = {r["row"]: r for r in rows}
    for n in (2, 3, 7, 8):
        assert by_row[n]["excitation"] == "none" and by_row[n]["agrees"]
    for n in (1, 4):
        assert by_row[n]["excitation"] == "none" and not by_row[n]["agrees"] and "erratum 6" in by_row[n]["why"]
    locked = by_row[10]
    assert locked["excitation"] == "soft" and not locked["agrees"] and locked["limit_cycle_simulated"]
    assert [h["value"] for h in locked["hopf"]] == pytest.approx([0.5, 1.0], rel=1e-6)  # V21, V22
    for r in rows:
        assert r["agrees"] == (r["paper_excitation"] == r["excitation"])
        assert r["why"].startswith("agrees" if r["agrees"] else "differs")


def test_every_slice_of_the_models():
    from tractionosc.analysis.bendixson import slices

    law = make_law("stribeck-poly", {"k": 1.0, "V21": 0.5, "V22": 0.9})
    drive = drive_model(law, sprung_mass=1.0, wheel_mass=1.0, stiffness=1.0, wheel_inertia=1.0, rotor_inertia=1.0,
                        shaft_stiffness=1.0, radius=0.5, motor_torque=0.0)
    assert slices(drive) == [("x1", "V1"), ("x2", "V2"), ("phi_k", "omega_k"), ("phi_m", "omega_m")]
    assert slices(belt_oscillator(law, mass=1.0, stiffness=1.0, belt_speed=0.1)) == [("x", "v")]


def test_the_bus_corner_with_its_tyre_file_self_excites_only_past_the_adhesion_peak():
    """Issue 24, item 2: the preset's rear corner with the .tir Magic Formula at frozen speed. On the rising
    branch every mode is damped; just past the peak the free drive-line mode (rotor against wheel) crosses ζ = 0
    in a supercritical Hopf (soft excitation) at low speed, where the steady slip itself runs away (a real
    eigenvalue > 0); at 15 m/s the tyre's negative damping (∝ 1/V) no longer outweighs the drive line's."""
    from tractionosc.analysis.corner import corner_analysis

    slow, fast = corner_analysis(mus=(0.35,), speeds=(8.0, 15.0))
    assert slow["least_damping_rising"] > 0.05 and slow["largest_real_eigenvalue_falling"] > 0
    first = slow["hopf"][0]
    assert first["criticality"] == "supercritical" and first["l1"] < 0 and first["excitation"] == "soft"
    assert slow["peak_slip"] < first["slip"] < 1.5 * slow["peak_slip"]
    assert 0.95 * slow["free_drive_line_hz"] < first["frequency_hz"] < slow["free_drive_line_hz"]
    assert slow["least_damping_falling"] < 0
    assert fast["hopf"] == [] and fast["least_damping_falling"] >= 0


def test_the_corner_s_cycle_near_its_hopf_point_has_the_amplitude_l1_predicts():
    """hopf and cycles agree on the bus corner: the periodic orbit shot next to the first Hopf point (μ 0.35,
    8 m/s) has the normal form's amplitude √(−μ'δ/l1) and period 2π/ω; it is unstable — the steady slip it
    surrounds runs away (a real multiplier outside the unit circle)."""
    import math

    from tractionosc.analysis.corner import corner_model
    from tractionosc.analysis.cycles import continue_cycles
    from tractionosc.analysis.hopf import find_hopf

    red, info = corner_model(mu=0.35)
    red.parameters["speed"] = 8.0
    per_tyre = info["adhesion_torque_Nm"] / info["tyres"]
    h = find_hopf(red, "motor_torque", 0.02 * per_tyre, 1.3 * per_tyre, guess={"w": 0.01})[0][0]
    cycle = continue_cycles(red, h, 0.02 * per_tyre, 1.3 * per_tyre, max_points=1,
                            first_offset=1e-4 * 1.28 * per_tyre).cycles[0]
    predicted = h.amplitudes(cycle.value)
    for name in ("dth", "w"):
        assert cycle.amplitude[name] == pytest.approx(predicted[name], rel=0.01)
    assert cycle.period == pytest.approx(2 * math.pi / h.omega, rel=1e-3) and not cycle.stable


def test_the_corner_s_zeta_zero_boundary_in_speed():
    """Below the critical speed the drive-line mode is undamped somewhere on the falling branch, above it damped:
    consistent with the Hopf points at 8 m/s and none at 15 m/s."""
    from tractionosc.analysis.corner import critical_speed

    c = critical_speed(mu=0.35, low=5.0, high=20.0, tol=0.25)
    assert c["least_damping_at_low"] < 0 < c["least_damping_at_high"]
    assert 8.0 < c["critical_speed_m_s"] < 15.0


def test_the_corner_s_stability_map_has_its_unstable_tongue_past_the_peak(tmp_path):
    """The map's undamped cells lie past the adhesion peak's slip and below the critical speed; it draws."""
    import numpy as np

    from tractionosc.analysis.corner import corner_map
    from tractionosc.report.corner_figures import plot_corner_map

    m = corner_map(mu=0.35, speeds=(4.0, 18.0))
    undamped = m["damping"] < 0
    assert undamped[0].any() and not undamped[1].any()
    assert np.all(m["slips"][undamped[0]] > m["peak_slip"])
    assert plot_corner_map([m], tmp_path / "map.png").stat().st_size > 10_000
