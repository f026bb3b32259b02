"""CLI of the bus twin: scenarios list, simulate SCENARIO, modes; bad input is one line and exit 2."""

import json

import pytest
import xarray as xr

from tractionosc.bus.scenario import paper_scenario_ids, scenario_ids

PAPER = {"turn-accel-dry", "turn-accel-ice", "turn-regen-ice", "straight-accel-dry", "constant-pedal",
         "accel-complex-brake", "max-accel-slip", "tcs-slip", "urban-route"}
#: issue 25: where the drive has a torque reserve, and the tip-in / tip-out's steps
SUPPRESSION = {"turn-part-pedal-dry", "straight-part-pedal", "tip-in-out-dry"}


def test_scenarios_list_names_every_spec_scenario(cli):
    res = cli("scenarios", "list", "--json")
    assert res.code == 0
    ids = {row["id"] for row in json.loads(res.out)}
    assert ids == PAPER | SUPPRESSION
    assert set(scenario_ids()) == ids
    assert set(paper_scenario_ids()) == PAPER  # the report's runs
    assert cli("scenarios", "list").code == 0


def test_simulate_a_scenario_with_overrides(cli, tmp_path):
    out = tmp_path / "run.nc"
    res = cli("simulate", "turn-accel-dry", "--out", out, "--t-end", "2", "--set", "vehicle.mass=17 t",
              "--set", "road.mu=0.7", "--set", "tire.vertical_stiffness=800 kN/m", "--set", "drive.shaft_stiffness=1.5e5",
              "--set", "road.iso8608_class=B", "--set", "road.seed=4", "--no-progress", "--json")
    assert res.code == 0, res.err
    summary = json.loads(res.out)
    assert summary["t_final"] == pytest.approx(2.0)
    with xr.open_dataset(out) as ds:
        assert ds.attrs["scenario"] == "turn-accel-dry"
        assert "mass = 17000.0" in ds.attrs["parameters"] and "mu = 0.7" in ds.attrs["parameters"]
        assert "vertical_stiffness = 800000.0" in ds.attrs["parameters"]
        assert ds.attrs["road_class"] == "B"
        assert ds["wheel_torque"].attrs["units"] == "N*m"


@pytest.mark.parametrize("args, needle", [
    (["--set", "road.mu=-1"], "road.mu"),
    (["--set", "vehicle.mass=12 m"], "vehicle.mass"),
    (["--set", "road.iso8608_class=Q"], "road.iso8608_class"),
    (["--set", "drive.nope=1"], "drive.nope"),
    (["--t-end", "-3"], "--t-end"),
    (["--t-end", "1e7"], "--t-end"),
    (["--set", "vehicle.mass=2 t"], "unsprung mass"),  # the axles would weigh more than the bus
    (["--set", "vehicle.cg_height=0.05 m"], "vehicle.cg_height"),
])
def test_simulate_bad_input_is_one_line_and_writes_nothing(cli, tmp_path, args, needle):
    out = tmp_path / "run.nc"
    res = cli("simulate", "straight-accel-dry", "--out", out, "--no-progress", *args)
    assert res.code == 2
    assert needle in res.err and len(res.err.strip().splitlines()) == 1 and "Traceback" not in res.err
    assert not out.exists()


@pytest.mark.parametrize("body, needle", [
    ('[scenario]\nid = "x"\nt_end = "5 s"\nspeed = 3\n', "scenario.speed"),
    ('[scenario]\nid = "x"\nt_end = "5 kg"\n', "scenario.t_end"),
    ('[scenario]\nid = "x"\nt_end = "100 h"\n', "scenario.t_end"),
    ('[scenario]\nid = "x"\nt_end = "5 s"\nsample_rate = "1 MHz"\n', "scenario.sample_rate"),
    ('[scenario]\nid = "x"\nt_end = "5 s"\n[driver]\ntable = [["0 s", 2.0, 0.0]]\n', "driver.table[0]"),
    ('[scenario]\nid = "x"\nt_end = "5 s"\n[driver]\ntable = [["1 s", 1.0, 0.0], ["1 s", 1.0, 0.0]]\n', "driver.table"),
    ('[scenario]\nid = "x"\nt_end = "5 s"\n[path]\nsegments = [{ radius = "2 m", angle = "1 rad" }]\n',
     "path.segments[0]"),
    ('[scenario]\nid = "x"\nt_end = "5 s"\n[driver]\nbrake_mode = "magic"\n', "driver.brake_mode"),
    ('[scenario]\nid = "x"\nt_end = "5 s"\n[path]\nsegments = [{ straight = "1e9 m" }]\n', "path.segments"),
    ('[scenario]\nid = "x"\nt_end = "5 s"\n[parameters]\n"tire.nope" = 1\n', "tire.nope"),
    ('[scenario\nid = "x"\n', "TOML"),
])
def test_bad_scenario_files(cli, tmp_path, body, needle):
    path = tmp_path / "bad.toml"
    path.write_text(body)
    out = tmp_path / "run.nc"
    res = cli("simulate", path, "--out", out, "--no-progress")
    if needle == "TOML":  # not parseable: not recognised as a scenario either; the run-file reader names it
        assert res.code == 2 and "bad.toml" in res.err
    else:
        assert res.code == 2 and needle in res.err and "Traceback" not in res.err
    assert not out.exists()


def test_modes_json(cli):
    res = cli("modes", "straight-accel-dry", "--json", "--oscillatory")
    assert res.code == 0
    rows = json.loads(res.out)
    assert rows and all(set(r) == {"frequency_hz", "damping_ratio", "dominant_states", "loop", "drive_line"}
                    for r in rows)
    assert any(r["drive_line"] for r in rows) and not all(r["drive_line"] for r in rows)
    assert {r["loop"] for r in rows} == {"open"}
    assert any("rotor_RL" in r["dominant_states"] for r in rows)
    assert cli("modes", "straight-accel-dry", "--at", "99").code == 2
    assert cli("modes", "nope").code == 2


def test_help_on_new_verbs(cli):
    for args in (["scenarios", "--help"], ["scenarios", "list", "--help"], ["modes", "--help"], ["simulate", "--help"]):
        assert cli(*args).code == 0


def test_the_bus_example_runs(cli, tmp_path):
    from pathlib import Path

    example = Path(__file__).resolve().parents[1] / "examples" / "bus-turn-wet.toml"
    out = tmp_path / "wet.nc"
    res = cli("simulate", example, "--out", out, "--t-end", "3", "--no-progress", "--json")
    assert res.code == 0, res.err
    with xr.open_dataset(out) as ds:
        assert ds.attrs["scenario"] == "bus-turn-wet" and float(ds["time"][-1]) == pytest.approx(3.0)
        assert "rational" in ds.attrs["scenario_file"]
    assert cli("modes", example, "--at", "2", "--json").code == 0


def test_scenario_parser_answers_any_table_with_a_user_error_or_a_scenario():
    """Random tables (hypothesis): the parser returns a Scenario or raises UserInputError, nothing else."""
    from hypothesis import given, settings
    from hypothesis import strategies as st

    from tractionosc.bus.scenario import Scenario, parse_scenario
    from tractionosc.errors import UserInputError

    scalars = st.one_of(st.none(), st.booleans(), st.integers(-10, 10**6), st.floats(allow_nan=True),
                        st.sampled_from(["5 s", "10 km/h", "-3 m", "1e400 s", "nan s", "fast", "", "20 Hz", "profile",
                                         "speed", "regen", "flat", "iso8608", "rational"]))
    values = st.recursive(scalars, lambda inner: st.one_of(st.lists(inner, max_size=4),
                                                           st.dictionaries(st.sampled_from(
                                                               ["straight", "radius", "angle", "law", "mu_p", "s_p"]),
                                                               inner, max_size=3)), max_leaves=8)
    section_keys = {"scenario": ["id", "t_end", "initial_speed", "sample_rate", "road_profile", "stop_at_standstill",
                                 "rtol", "max_step", "bogus"],
                    "driver": ["mode", "brake_mode", "table", "bogus"], "path": ["segments", "bogus"],
                    "parameters": ["road.mu", "vehicle.mass", "nope.key"], "tire_law": ["law", "mu_p", "s_p", "fz"],
                    "brake_law": ["law", "k", "omega1", "omega2"]}
    sections = st.fixed_dictionaries({}, optional={
        name: st.one_of(st.dictionaries(st.sampled_from(keys), values, max_size=5), scalars)
        for name, keys in section_keys.items()})

    @settings(max_examples=300, deadline=None)
    @given(sections, st.booleans())
    def check(raw, complete):
        if complete:  # most tables fail on a missing key first; half the cases start from a valid core
            raw = dict(raw)
            given_core = raw.get("scenario")
            raw["scenario"] = {"id": "fuzz", "t_end": "5 s", **(given_core if isinstance(given_core, dict) else {})}
        try:
            assert isinstance(parse_scenario(raw, source="fuzz.toml"), Scenario)
        except UserInputError:
            pass

    check()
