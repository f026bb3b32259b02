"""Calibration of the twin to a road test (issue 12): known truth recovered within its uncertainty, parameters
the recording cannot see reported unidentifiable, the fitted file fed back, bad input refused."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import numpy as np
import pytest

from tractionosc.studies.calibrate import FreeParameter, identifiability
from tractionosc.errors import UserInputError

from .conftest import assert_one_line_error

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def _road_test(tmp_path: Path) -> tuple[Path, dict]:
    from tractionosc.bus import road_test

    return road_test.write(tmp_path / "road.csv", seed=4), road_test.HIDDEN


# ---- identifiability from a Jacobian: the formulas against hand-made cases ---------------------------------
def _free(n):
    return [FreeParameter(f"s.p{i}", 1.0, 0.5, 2.0) for i in range(n)]


def test_standard_errors_of_an_orthogonal_jacobian_are_the_textbook_ones():
    """J = diag(a, b) over m residuals: σ_ln,i = s / |J_ii| with s² = 2 cost / (m − n)."""
    m = 12
    J = np.zeros((m, 2))
    J[0, 0], J[1, 1] = 4.0, 0.5
    cost = 0.5 * 0.01 * (m - 2)  # s² = 0.01
    rows, corr = identifiability(J, cost, _free(2), np.array([2.0, 3.0]))
    assert rows[0]["stderr"] == pytest.approx(2.0 * 0.1 / 4.0) and rows[0]["identifiable"]
    assert rows[1]["stderr"] == pytest.approx(3.0 * 0.1 / 0.5) and rows[1]["identifiable"]
    assert corr[0][1] == pytest.approx(0.0)


def test_a_parameter_without_influence_or_a_correlated_pair_is_not_identifiable():
    rng = np.random.default_rng(0)
    a = rng.normal(size=40)
    J = np.column_stack([a, 2.0 * a + 1e-4 * rng.normal(size=40), np.zeros(40)])
    rows, _ = identifiability(J, 0.01, _free(3), np.ones(3))
    assert not rows[0]["identifiable"] and "correlated with s.p1" in rows[0]["reason"]
    assert not rows[1]["identifiable"] and "correlated with s.p0" in rows[1]["reason"]
    assert not rows[2]["identifiable"] and "do not change with it" in rows[2]["reason"] and rows[2]["stderr"] is None


def test_road_scatter_widens_the_standard_errors():
    J = np.eye(6)[:, :2] * 3.0
    plain, _ = identifiability(J, 0.02, _free(2), np.ones(2))
    deviations = np.random.default_rng(1).normal(scale=0.2, size=(6, 6))
    deviations -= deviations.mean(axis=0)
    wide, _ = identifiability(J, 0.02, _free(2), np.ones(2), deviations)
    assert all(w["stderr"] > p["stderr"] for w, p in zip(wide, plain))


# ---- known truth: a road test made by the twin with hidden values ------------------------------------------
@pytest.mark.slow
def test_calibrate_recovers_hidden_values_within_their_uncertainty(cli, tmp_path):
    """Hidden c_m and tyre longitudinal stiffness, another road, 200 Hz jittered, noise, offsets, rpm and km/h:
    both recovered within two standard errors (errors of four roads: docs/validation-bus.md); the front brake,
    which a straight acceleration never uses, comes back unidentifiable; the file it writes feeds --params."""
    recording, hidden = _road_test(tmp_path)
    out = tmp_path / "fitted.toml"
    res = cli("calibrate", str(recording), "--scenario", "straight-accel-dry", "--t-end", "12",
              "--map", str(EXAMPLES / "road-test-map.toml"), "--free", "drive.shaft_stiffness",
              "--free", "tire.longitudinal_stiffness=0.5e6:2.4e6 N/m", "--free", "brake.front_max_torque",
              "--out", str(out), "--json")
    assert res.code == 0, res.err
    fit = json.loads(res.out)
    by_key = {p["key"]: p for p in fit["parameters"]}
    for key in ("drive.shaft_stiffness", "tire.longitudinal_stiffness"):
        p = by_key[key]
        assert p["identifiable"], p
        assert abs(p["value"] - hidden[key]) <= 2.0 * p["stderr"], p
        assert p["stderr"] < 0.15 * p["value"], p
    brake = by_key["brake.front_max_torque"]
    assert not brake["identifiable"] and brake["stderr"] is None and "do not change" in brake["reason"]
    assert fit["cost_final"] < fit["cost_initial"] and fit["evaluations"] > 3
    assert set(fit["channels"]) == {"wheel_torque.RL", "wheel_torque.RR", "rotor_speed.RL", "wheel_speed.RR"}
    assert {"key", "value", "unit", "initial", "low", "high", "stderr", "identifiable"} <= set(by_key[key])
    from tractionosc.params import load_parameters

    text = out.read_text()
    assert "identified by calibrate from road.csv" in text and "front_max_torque left out" in text
    fitted = load_parameters("ebus-18t", layer=out).values
    assert fitted.drive.shaft_stiffness == pytest.approx(by_key["drive.shaft_stiffness"]["value"], rel=1e-5)
    assert fitted.brake.front_max_torque == 18000.0


# ---- bad input ----------------------------------------------------------------------------------------------
@pytest.mark.parametrize("free, needle", [
    (["nope.key"], "unknown parameter 'nope.key'"),
    (["tire.tir_file"], "not a number"),
    (["drive.shaft_stiffness=2e5:1e5"], "range"),
    (["drive.shaft_stiffness=1e5"], "KEY=LOW:HIGH"),
    (["drive.shaft_stiffness=1 m:2 m"], "--free drive.shaft_stiffness"),
])
def test_calibrate_refuses_bad_free_parameters(cli, free, needle):
    args = ["calibrate", str(EXAMPLES / "road-test-straight-accel.csv"), "--scenario", "straight-accel-dry",
            "--map", str(EXAMPLES / "road-test-map.toml"), "--no-progress"]
    for item in free:
        args += ["--free", item]
    result = cli(*args)
    assert_one_line_error(result)
    assert needle in result.err


def test_calibrate_refuses_a_recording_without_the_twins_channels(cli):
    car = Path(__file__).resolve().parents[1] / "src" / "tractionosc" / "data" / "recordings" / "wheel_speeds.csv"
    result = cli("calibrate", str(car), "--scenario", "straight-accel-dry", "--free", "drive.shaft_stiffness",
                 "--no-progress")
    assert_one_line_error(result)
    assert "no channel the twin has" in result.err and "--map" in result.err


def test_calibrate_refuses_an_output_that_is_not_toml(cli, tmp_path):
    result = cli("calibrate", str(EXAMPLES / "road-test-straight-accel.csv"), "--scenario", "straight-accel-dry",
                 "--free", "drive.shaft_stiffness", "--out", str(tmp_path / "fit.json"), "--no-progress")
    assert_one_line_error(result)
    assert not (tmp_path / "fit.json").exists()


def test_the_shipped_road_test_is_what_its_script_writes(tmp_path):
    """examples/road-test-straight-accel.csv is reproducible from examples/make_road_test.py: to 4 decimals, and
    to 2e-4 of each value, the twin's reproducibility across rounding-level changes of its code (the four-wheel
    Magic Formula, whose vector atan/sin/cos are within 4 ulp of the scalar ones, moved torques by 8.5e-5)."""
    spec = importlib.util.spec_from_file_location("make_road_test", EXAMPLES / "make_road_test.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    made = np.loadtxt(module.main(tmp_path / "again.csv"), delimiter=",", skiprows=1)
    shipped = np.loadtxt(EXAMPLES / "road-test-straight-accel.csv", delimiter=",", skiprows=1)
    assert shipped.shape == made.shape
    np.testing.assert_allclose(made, shipped, rtol=2e-4, atol=2e-3)


def test_no_free_parameter_is_an_error():
    from tractionosc.studies.calibrate import parse_free
    from tractionosc.params import load_parameters

    with pytest.raises(UserInputError, match="no parameter to fit"):
        parse_free([], load_parameters("ebus-18t"))


def test_the_written_parameter_file_cannot_be_injected_by_a_file_name(tmp_path):
    """A recording or targets file whose name holds a newline and a table header (issue 30): the written file
    is read back with the name as one string and no table the fit did not write."""
    from tractionosc.studies.calibrate import Fit, fitted_toml
    from tractionosc.params import load_parameters
    from tractionosc.toml_input import parse_toml

    name = 'run"\n[road]\nmu = 0.01\n#.csv'
    fit = Fit(parameters=[{"key": "drive.shaft_stiffness", "value": 1.3e5, "unit": "N·m/rad", "stderr": 1e3,
                           "identifiable": True, "reason": ""},
                          {"key": "brake.front_max_torque", "value": 1e4, "unit": "N·m", "stderr": 1e9,
                           "identifiable": False, "reason": 'flat\n[road]\nmu = 0.02'}],
              cost_initial=1.0, cost_final=0.5, evaluations=3, objective="spectral shape", channels=["x"])
    text = fitted_toml(fit, str(tmp_path / name))
    data = parse_toml(text, "written")
    assert set(data) == {"drive"}
    assert name in data["drive"]["shaft_stiffness"]["source"]
    (tmp_path / "fitted.toml").write_text(text)
    p = load_parameters("ebus-18t", layer=tmp_path / "fitted.toml")
    assert p.values.road.mu == load_parameters("ebus-18t").values.road.mu
    assert p.values.drive.shaft_stiffness == pytest.approx(1.3e5)


def test_result_metadata_quotes_every_key(tmp_path):
    """A run's parameters attribute is written by tomlkit: a component name that needs quoting round-trips."""
    from tractionosc.params import load_parameters
    from tractionosc.toml_input import parse_toml

    p = load_parameters("ebus-18t")
    again = parse_toml(p.to_toml(), "metadata")
    assert again["fatigue"]["shaft"]["exponent"] == 8.0 and again["drive"]["gear_ratio"] == 22.63
