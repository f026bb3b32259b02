"""Calibration to reported features (issue 12, item 4): targets files, their residuals, the fit, the calibrated
preset over its prior."""

from __future__ import annotations

import json
import math

import pytest

from tractionosc.studies.targets import FeatureTarget, evaluate, feature, load_targets, shipped_targets
from tractionosc.errors import UserInputError
from tractionosc.params import load_parameters

from .conftest import assert_one_line_error

CALIBRATED_KEYS = {"drive.shaft_stiffness", "drive.rotor_inertia", "drive.shaft_damping",
                   "tire.longitudinal_stiffness", "tire.vertical_stiffness", "tire.vertical_damping",
                   "suspension.rear_axle_mass"}
#: Free in the targets file but not written: the paper's statements do not change with them (issue 24, item 4).
UNCONSTRAINED_KEYS = {"mechanisms.rear_instant_centre_height", "mechanisms.rear_instant_centre_ahead",
                      "mechanisms.windup_stiffness"}


def test_the_shipped_targets_are_the_papers_statements_with_sources():
    assert "klimov-2023" in shipped_targets()
    tg = load_targets("klimov-2023")
    assert {t.scenario for t in tg.targets} == {"straight-accel-dry", "constant-pedal", "turn-accel-dry",
                                                "turn-accel-ice", "accel-complex-brake"}
    assert all(t.source.startswith("Klimov 2023") for t in tg.targets)
    assert {key for key, *_ in tg.free} == CALIBRATED_KEYS | UNCONSTRAINED_KEYS
    assert all(why.startswith("estimate") for *_, why in tg.free)
    peak = next(t for t in tg.targets if t.id == "straight-torque-peak")
    assert (peak.low, peak.high, peak.tolerance, peak.after) == (6.0, 7.0, 0.5, 2.0)


def test_residual_is_zero_inside_linear_or_logarithmic_outside_and_saturated():
    lin = FeatureTarget("a", "constant-pedal", "peak_frequency", "motor_torque.RL", 6.0, 7.0, tolerance=0.5)
    assert lin.residual(6.5) == 0.0 and lin.residual(6.0) == 0.0
    assert lin.residual(7.25) == pytest.approx(3 * math.tanh(0.5 / 3))
    assert lin.residual(5.5) == pytest.approx(-3 * math.tanh(1 / 3))
    assert lin.residual(100.0) == pytest.approx(3.0, abs=1e-9) and lin.residual(float("nan")) == 3.0
    log = FeatureTarget("b", "turn-accel-ice", "band_p2p_max", "wheel_torque.RL", 4000.0, 6000.0, factor=1.5)
    assert log.residual(9000.0) == pytest.approx(3 * math.tanh(1 / 3))  # one factor of 1.5 above the range
    assert log.residual(4000 / 1.5 ** 2) == pytest.approx(-3 * math.tanh(2 / 3))


TARGET = """
[[target]]
id = "t"
scenario = "constant-pedal"
quantity = "peak_frequency"
channel = "motor_torque.RL"
range = ["6 Hz", "7 Hz"]
tolerance = "0.5 Hz"
"""


@pytest.mark.parametrize("edit, needle", [
    (lambda s: s + 'colour = "red"\n', "target[0]: unknown key 'colour'"),
    (lambda s: s.replace('quantity = "peak_frequency"', 'quantity = "mean"'), "unknown quantity 'mean'"),
    (lambda s: s.replace('"motor_torque.RL"', '"torque"'), "target[0].channel"),
    (lambda s: s.replace('range = ["6 Hz", "7 Hz"]', 'range = ["7 Hz", "6 Hz"]'), "LOW 7 > HIGH 6"),
    (lambda s: s.replace('range = ["6 Hz", "7 Hz"]', 'range = ["6 N*m", "7 Hz"]'), "target[0].range"),
    (lambda s: s + "factor = 2\n", "give one of 'tolerance'"),
    (lambda s: s.replace('tolerance = "0.5 Hz"', "factor = 1"), "a number > 1"),
    (lambda s: s.replace('"constant-pedal"', '"no-such-scenario"'), "no-such-scenario"),
    (lambda s: s + 'after = "5 s"\nbefore = "2 s"\n', "before 2 s is not after 5 s"),
    (lambda s: s.replace("[[target]]", "[[targets]]"), "unknown key 'targets'"),
    (lambda s: s + '[free."drive.shaft_stiffness"]\nrange = "1e5"\n', "free.drive.shaft_stiffness"),
])
def test_bad_targets_files_name_the_file_and_the_field(tmp_path, edit, needle):
    path = tmp_path / "t.toml"
    path.write_text(edit(TARGET))
    with pytest.raises(UserInputError) as info:
        load_targets(path)
    assert str(path) in str(info.value) and needle in str(info.value), str(info.value)


def test_features_are_the_numbers_of_the_papers_verdicts():
    """The target quantities and studies/paper.py's §6.2 checks measure the same thing (two implementations)."""
    from tractionosc.runs import twin_run as runs
    from tractionosc.studies import paper

    run = runs.run_one("straight-accel-dry", preset="ebus-18t")
    claim = paper.straight_accel_dry(run)
    tg = FeatureTarget("x", "straight-accel-dry", "peak_frequency", "motor_torque.RL", 6, 7, 0.5, after=2.0)
    assert feature(run, tg) == pytest.approx(claim.numbers["f_torque"], abs=0.26)  # within one PSD bin
    dry = runs.run_one("turn-accel-dry", preset="ebus-18t")
    rms = FeatureTarget("y", "turn-accel-dry", "band_rms_max", "wheel_torque.RL", 400, 625, factor=2,
                        during="turn")
    assert feature(dry, rms) == pytest.approx(paper.turn_accel_dry(dry).numbers["rms_RL"])


def test_calibrate_targets_recovers_a_frequency_made_by_the_twin(tmp_path):
    """Known truth: the straight-acceleration torque peak of the twin with a hidden rotor inertia (0.12 kg·m²:
    5.53 Hz against 5.31 Hz at the preset's 0.15), stated as a 0.1 Hz-wide range; the fit from the preset's inertia
    lands where the twin meets it, and the inertia there is the hidden one within the slope of the feature. On the
    twin with the mechanisms of issue 24 off: with them the peak is the wheel-hub mode's near 9 Hz, which the
    inertia does not move."""
    from tractionosc.params.schema import MECHANISMS_OFF

    from tractionosc.runs import twin_run as runs
    from tractionosc.studies.calibrate import calibrate_targets

    probe = FeatureTarget("p", "straight-accel-dry", "peak_frequency", "motor_torque.RL", 0, 1, 0.5, after=2.0)
    f0 = feature(runs.run_one("straight-accel-dry", dict(MECHANISMS_OFF, **{"drive.rotor_inertia": 0.12})), probe)
    assert 5.45 < f0 < 5.6
    path = tmp_path / "t.toml"
    path.write_text(TARGET.replace('"constant-pedal"', '"straight-accel-dry"')
                    .replace('range = ["6 Hz", "7 Hz"]', f'range = ["{f0 - 0.05} Hz", "{f0 + 0.05} Hz"]')
                    .replace('tolerance = "0.5 Hz"', 'tolerance = "0.1 Hz"\nafter = "2 s"'))
    fit = calibrate_targets(path, ["drive.rotor_inertia=0.1:0.2"], overrides=MECHANISMS_OFF, max_evaluations=25,
                            workers=1)
    (p,) = fit.parameters
    assert p["initial"] == pytest.approx(0.15) and fit.cost_initial > 0.5
    assert fit.cost_final == 0.0 and fit.targets[0]["residual_final"] == 0.0
    assert p["value"] == pytest.approx(0.12, abs=0.01)  # 0.01 kg·m² moves the peak by ~0.05 Hz here
    check = feature(runs.run_one("straight-accel-dry", dict(MECHANISMS_OFF, **{"drive.rotor_inertia": p["value"]})),
                    probe)
    assert abs(check - f0) <= 0.05 + 1e-9


def test_calibrated_preset_is_its_prior_with_the_fitted_values_only():
    prior, calibrated = load_parameters("ebus-18t"), load_parameters("ebus-18t-calibrated")
    a = {r["key"]: r for r in prior.rows()}
    b = {r["key"]: r for r in calibrated.rows()}
    assert a.keys() == b.keys()
    changed = {k for k in a if a[k]["value"] != b[k]["value"]} - {"name", "description"}
    assert changed == CALIBRATED_KEYS
    tg = load_targets("klimov-2023")
    ranges = {key: (lo, hi) for key, lo, hi, _ in tg.free}
    from tractionosc.studies.calibrate import parse_free

    for free in parse_free([f"{k}={lo}:{hi}" for k, (lo, hi) in ranges.items() if k in changed], prior):
        assert free.low <= b[free.key]["value"] <= free.high, free.key
        assert b[free.key]["source"].startswith("identified by calibrate from targets klimov-2023")
    assert all(b[k]["source"] == a[k]["source"] for k in a.keys() - changed - {"name", "description"})


def test_the_calibrated_bus_meets_the_papers_targets_better_than_its_prior():
    from tractionosc.runs import twin_run as runs

    tg = load_targets("klimov-2023")
    cost = {}
    for preset in ("ebus-18t", "ebus-18t-calibrated"):
        rows = evaluate(tg, {sid: runs.run_one(sid, preset=preset) for sid in tg.scenarios()})
        cost[preset] = 0.5 * sum(r["residual"] ** 2 for r in rows)
        residual = {r["id"]: r["residual"] for r in rows}
        if preset == "ebus-18t-calibrated":
            assert residual["constant-pedal-torque-peak"] == 0.0 and residual["constant-pedal-rotor-speed-peak"] == 0.0
    assert cost["ebus-18t-calibrated"] < 0.6 * cost["ebus-18t"]


def test_a_base_chain_lays_files_over_each_other_and_refuses_a_cycle(tmp_path):
    (tmp_path / "mine.toml").write_text('base = "ebus-18t-calibrated"\n[drive]\nshaft_damping = "400 N*m*s/rad"\n')
    p = load_parameters(tmp_path / "mine.toml")
    assert p.values.drive.shaft_damping == 400.0
    assert p.values.drive.rotor_inertia == load_parameters("ebus-18t-calibrated").values.drive.rotor_inertia != \
        load_parameters("ebus-18t").values.drive.rotor_inertia
    (tmp_path / "a.toml").write_text('base = "b.toml"\n')
    (tmp_path / "b.toml").write_text('base = "a.toml"\n')
    with pytest.raises(UserInputError, match="its own base"):
        load_parameters(tmp_path / "a.toml")
    (tmp_path / "c.toml").write_text("base = 3\n")
    with pytest.raises(UserInputError, match="c.toml: base"):
        load_parameters(tmp_path / "c.toml")


def test_cli_calibrate_targets_writes_a_parameter_file_simulate_reads(cli, tmp_path):
    path = tmp_path / "t.toml"
    path.write_text(TARGET.replace('tolerance = "0.5 Hz"', 'tolerance = "0.5 Hz"\nafter = "2 s"'))
    out = tmp_path / "fitted.toml"
    res = cli("calibrate", "--targets", str(path), "--free", "drive.rotor_inertia=0.06:0.2", "--max-evaluations",
              "6", "--out", str(out), "--json")
    assert res.code == 0, res.err
    data = json.loads(res.out)
    assert data["channels"] == ["t"] and data["targets"][0]["id"] == "t"
    assert {"key", "value", "unit", "initial", "low", "high", "stderr", "identifiable"} <= set(data["parameters"][0])
    text = out.read_text()
    assert text.startswith("# written by tractionosc calibrate from t.toml")
    assert ("rotor_inertia = { value" in text) != ("rotor_inertia left out, not identifiable" in text)
    sim = cli("simulate", "constant-pedal", "--params", str(out), "--t-end", "1", "--out", str(tmp_path / "r.nc"))
    assert sim.code == 0, sim.err


@pytest.mark.parametrize("args, needle", [
    (["calibrate"], "nothing to fit to"),
    (["calibrate", "x.csv", "--targets", "klimov-2023"], "not both"),
    (["calibrate", "--targets", "klimov-2023", "--scenario", "tcs-slip"], "--scenario: applies to a recording"),
    (["calibrate", "--targets", "nope.toml"], "nope.toml"),
    (["calibrate", "--targets", "klimov-2023", "--max-evaluations", "1"], "--max-evaluations"),
])
def test_cli_calibrate_targets_refuses_bad_arguments(cli, args, needle):
    res = cli(*args)
    assert_one_line_error(res)
    assert needle in res.err, res.err
