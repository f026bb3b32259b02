"""Issue 29, item 5: the option checks live in the API, so a Python caller gets the command line's one-line error."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from tractionosc import checks
from tractionosc.errors import UserInputError

ROOT = Path(__file__).resolve().parents[1]
RECORDING = ROOT / "src" / "tractionosc" / "data" / "recordings" / "wheel_speeds.csv"


@pytest.mark.parametrize("call, field", [
    (lambda: checks.positive_time(0.0), "--t-end"),
    (lambda: checks.positive_time(math.inf), "--t-end"),
    (lambda: checks.positive_time(True), "--t-end"),  # a boolean is no time
    (lambda: checks.count(0, "--workers"), "--workers"),
    (lambda: checks.count(2.0, "--workers"), "--workers"),
    (lambda: checks.above(1.0, 1.0, "--threshold"), "--threshold"),
    (lambda: checks.above(math.nan, 0.0, "--df"), "--df"),
    (lambda: checks.band((5.0, 3.0)), "--band"),
    (lambda: checks.band((0.0, math.inf)), "--band"),
])
def test_the_shared_checks_refuse_with_the_option_named(call, field):
    with pytest.raises(UserInputError, match=field):
        call()


def test_the_shared_checks_pass_what_is_allowed():
    checks.positive_time(None)
    checks.positive_time(2.5)
    checks.count(None, "--workers")
    checks.count(3, "--workers")
    checks.above(0.25, 0.0, "--df")
    assert checks.band(None) is None and checks.band((3.0, 12.0)) == (3.0, 12.0)


def test_the_recording_functions_check_their_settings():
    from tractionosc.signals.api import compare_files, detect_file, psd_file
    from tractionosc.signals.detect import DetectorSettings

    with pytest.raises(UserInputError, match="--df"):
        psd_file(RECORDING, df=0.0)
    with pytest.raises(UserInputError, match="--band"):
        psd_file(RECORDING, band=(20.0, 2.0))
    with pytest.raises(UserInputError, match="--threshold"):
        detect_file(RECORDING, settings=DetectorSettings(threshold=0.9, low=0.45))
    with pytest.raises(UserInputError, match="--df"):
        compare_files(RECORDING, RECORDING, pairs=[("a", "b")], df=-1.0)


def test_the_run_functions_check_their_settings(tmp_path):
    from tractionosc.bus.api import scenario_modes, simulate_scenario
    from tractionosc.studies.api import suppress_scenarios
    from tractionosc.simulate.api import simulate_file
    from tractionosc.sweeps.maps import design_map

    with pytest.raises(UserInputError, match="--t-end"):
        simulate_file(ROOT / "examples" / "belt-coulomb.toml", tmp_path / "r.nc", t_end=-1.0)
    with pytest.raises(UserInputError, match="--t-end"):
        simulate_scenario("straight-accel-dry", tmp_path / "r.nc", t_end=0.0)
    with pytest.raises(UserInputError, match="--at"):
        scenario_modes("straight-accel-dry", at=math.nan)
    with pytest.raises(UserInputError, match="--t-end"):
        suppress_scenarios(["tcs-slip"], t_end=-2.0)
    with pytest.raises(UserInputError, match="--workers"):
        design_map("straight-accel-dry", "road.mu=0.3:0.9:2", "vehicle.mass=15000:19000:2", workers=0)
    assert not any(tmp_path.iterdir())


def test_the_continuation_checks_its_parameter_and_range():
    from tractionosc.analysis.hopf import find_hopf
    from tractionosc.models.system import load_system

    model, _ = load_system(ROOT / "examples" / "brusselator.toml")
    with pytest.raises(UserInputError, match="--param"):
        find_hopf(model, "no_such_parameter", 1.0, 3.0)
    with pytest.raises(UserInputError, match="--range"):
        find_hopf(model, "B", 3.0, 1.0)



def _stribeck():
    from tractionosc.laws import LAWS, make_law

    return make_law("stribeck-poly", LAWS["stribeck-poly"].example)


def _city_bus(**kw):
    from tractionosc.laws import MagicFormulaTire

    return MagicFormulaTire("CityBus_Pac02Tire.tir", **kw)


def _law_class(name):
    from tractionosc.laws.base import law_class

    return law_class(name, field="FAMILY")


def _plot_law(tmp, *range_):
    from tractionosc.report.figures import plot_law

    return plot_law(_stribeck(), tmp / "l.png", *range_)


def _plot_tire(tmp, loads):
    from tractionosc.report.figures import plot_tire

    return plot_tire(_city_bus(), tmp / "t.png", loads)


@pytest.mark.parametrize("call, field, needle", [
    (lambda tmp: _law_class("nope"), "FAMILY", "stribeck-poly"),
    (lambda tmp: _plot_law(tmp, 2.0, 1.0), "--range", "below"),
    (lambda tmp: _plot_law(tmp, 0.0, math.inf), "--range", "finite"),
    (lambda tmp: _plot_law(tmp, 0.0), "--range", "both"),
    (lambda tmp: _city_bus(mu_road=3.5), "--mu-road", "(0, 3]"),
    (lambda tmp: _city_bus(mu_road=0.0), "--mu-road", "(0, 3]"),
    (lambda tmp: _plot_tire(tmp, [30000.0, -1.0]), "--load", "> 0"),
])
def test_the_law_and_tyre_drawings_check_what_the_cli_once_did(tmp_path, call, field, needle):
    """`laws plot FAMILY --range`, `tire ... --mu-road` and `tire plot --load`: the checks of the API, no file."""
    with pytest.raises(UserInputError) as info:
        call(tmp_path)
    assert info.value.field == field and needle in info.value.one_line()
    assert list(tmp_path.iterdir()) == []
