"""Parameter files: the ebus-18t preset holds Table 2 exactly; loading refuses anything unclear."""

import pytest

from tractionosc.errors import UserInputError
from tractionosc.params import build_parameters, load_parameters, preset_names, read_toml
from tractionosc.params.loader import PRESET_PACKAGE


def test_preset_holds_table_2():
    v = load_parameters("ebus-18t").values.vehicle
    assert (v.mass, v.front_axle_load, v.rear_axle_load) == (18000.0, 6400.0, 11600.0)
    assert (v.length, v.width, v.height) == (12.35, 2.55, 2.77)
    assert (v.wheelbase, v.front_track, v.rear_track) == (6.17, 2.12, 1.845)
    p = load_parameters("ebus-18t").values
    assert p.tire.size == "275/70 R22.5"
    assert p.suspension.front_type.startswith("independent") and "pneumatic" in p.suspension.rear_type


@pytest.mark.parametrize("preset", ["ebus-18t", "ebus-18t-calibrated", "ebus-18t-mf62"])
def test_every_value_has_a_source(preset):
    pset = load_parameters(preset)
    for row in pset.rows():
        if row["key"] in ("name", "description"):
            continue
        assert row["source"].startswith(("Klimov 2023", "estimate", "published", "computed", "Project Chrono", "numerical",
                                         "arbitrary", "measured", "identified by calibrate")), row


def test_frozen():
    v = load_parameters("ebus-18t").values.vehicle
    with pytest.raises(Exception):
        v.mass = 1.0  # type: ignore[misc]


def test_required_override_keys_exist():
    keys = {"vehicle.mass": "19 t", "tire.vertical_stiffness": "800 kN/m", "drive.shaft_stiffness": 1.5e5,
            "road.mu": 0.35, "road.iso8608_class": "b", "road.seed": 7}
    p = load_parameters("ebus-18t", keys).values
    assert p.vehicle.mass == 19000.0
    assert p.vehicle.front_axle_load + p.vehicle.rear_axle_load == pytest.approx(19000.0)
    assert p.tire.vertical_stiffness == 800e3 and p.road.iso8608_class == "B" and p.road.seed == 7


def test_an_axle_load_set_alone_carries_the_mass_with_it():
    ps = load_parameters("ebus-18t", {"vehicle.rear_axle_load": "13 t"})
    v = ps.values.vehicle
    assert (v.front_axle_load, v.rear_axle_load, v.mass) == (6400.0, 13000.0, 19400.0)
    assert "axle load set" in ps.sources["vehicle.mass"]
    both = load_parameters("ebus-18t", {"vehicle.rear_axle_load": "13 t", "vehicle.mass": "19.4 t"}).values.vehicle
    assert both.mass == 19400.0 and both.rear_axle_load == 13000.0


def _raw():
    from importlib import resources
    import tomllib

    return tomllib.loads((resources.files(PRESET_PACKAGE) / "ebus-18t.toml").read_text())


@pytest.mark.parametrize("mutate, key, needle", [
    (lambda r: r["vehicle"].update(colour="red"), "vehicle.colour", "unknown key"),
    (lambda r: r["vehicle"].pop("wheelbase"), "vehicle.wheelbase", "missing key"),
    (lambda r: r["vehicle"].update(mass={"value": "-1 kg"}), "vehicle.mass", "> 0"),
    (lambda r: r["vehicle"].update(mass={"value": "18 m"}), "vehicle.mass", "not a mass"),
    (lambda r: r["road"].update(mu=0.0), "road.mu", "> 0"),
    (lambda r: r["road"].update(iso8608_class="Q"), "road.iso8608_class", "A, B, C"),
    (lambda r: r["tire"].update(size="big"), "tire.size", "275/70 R22.5"),
    (lambda r: r["vehicle"].update(front_axle_load=64000), "vehicle", "differs from mass"),
    (lambda r: r["motor"].update(max_speed="100 rpm"), "motor", "base speed"),
    (lambda r: r["vehicle"].update(mass={"value": 1, "sauce": "x"}), "vehicle.mass", "unknown key"),
    (lambda r: r.update(vehicle=3), "vehicle", "expected a table"),
    (lambda r: r["traction_control"].update(enabled="maybe"), "traction_control.enabled", "true or false"),
])
def test_bad_values_name_file_key_and_range(mutate, key, needle):
    raw = _raw()
    mutate(raw)
    with pytest.raises(UserInputError) as info:
        build_parameters(raw, origin="bus.toml")
    text = info.value.one_line()
    assert text.startswith(f"bus.toml: {key}"), text
    assert needle in text, text


def test_bad_overrides():
    for key in ("vehicle.nope", "vehicle", "vehicle.mass.x", "nope.mass"):
        with pytest.raises(UserInputError):
            load_parameters("ebus-18t", {key: 1})


def test_files_and_presets(tmp_path):
    assert "ebus-18t" in preset_names()
    with pytest.raises(UserInputError, match="no preset or file"):
        load_parameters("ebus-99t")
    bad = tmp_path / "bad.toml"
    bad.write_text("[vehicle\nmass = 1")
    with pytest.raises(UserInputError, match="TOML syntax error"):
        read_toml(bad)
    with pytest.raises(UserInputError, match="not found"):
        read_toml(tmp_path / "missing.toml")
    good = tmp_path / "bus.toml"
    from importlib import resources

    good.write_text((resources.files(PRESET_PACKAGE) / "ebus-18t.toml").read_text().replace('"18000 kg"', '"18.5 t"')
                    .replace('"6400 kg"', '"6900 kg"'))
    assert load_parameters(good).values.vehicle.mass == 18500.0


def test_toml_round_trip():
    import tomllib

    pset = load_parameters("ebus-18t")
    data = tomllib.loads(pset.to_toml())
    assert data["vehicle"]["mass"] == 18000.0 and data["tire"]["rear_dual"] is True
