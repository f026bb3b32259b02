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
    from tractionosc.bus.api import scenario_modes, simulate_scenario, suppress_scenarios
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
