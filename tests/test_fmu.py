"""FMU export: every model kind and law family, validated by FMPy and simulated by FMPy (Model Exchange with
its CVode, Co-Simulation with the FMU's own solver), against ``tractionosc simulate`` of the same file."""

from __future__ import annotations

import shutil
import subprocess
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import numpy as np
import pytest

from tractionosc.fmu import export_fmu
from tractionosc.simulate.config import load_simulation
from tractionosc.simulate.engine import simulate

from .conftest import assert_one_line_error

fmpy = pytest.importorskip("fmpy", reason="FMPy is the reference importer (pip install -e '.[test]')")
from fmpy import read_model_description, simulate_fmu  # noqa: E402
from fmpy.validation import validate_fmu  # noqa: E402

EX = Path(__file__).resolve().parents[1] / "examples"
DRIVE = """
[model]
type = "{type}"
sprung_mass = "4 t"
wheel_mass = 400.0
stiffness = "1000 kN/m"
damping = 2000.0
wheel_inertia = 30.0
rotor_inertia = 70.0
shaft_stiffness = 1.2e5
shaft_damping = 50.0
radius = "470 mm"
motor_torque = {torque}
[friction]
{friction}
[initial]
V1 = "18 km/h"
V2 = "18 km/h"
omega_k = 10.4
omega_m = 10.4
[run]
t_end = {t_end}
sample_rate = 1000.0
"""
RATIONAL = 'law = "rational"\nmu_p = 0.8\ns_p = 0.1\nfz = "30 kN"'
BELT = """
[model]
type = "belt-oscillator"
mass = 1.0
stiffness = 1.0
belt_speed = {speed}
[friction]
{friction}
[initial]
x = {x0}
[run]
t_end = {t_end}
sample_rate = 100.0
{run}
"""
CASES = {
    # exact stick-slip (state events) on the shipped example, 100 s of stick-slip cycles
    "belt-coulomb-exact": "@belt-coulomb.toml",
    "belt-stribeck-poly": "@belt-stribeck.toml",
    "brusselator-system-file": "@brusselator.toml",
    "belt-coulomb-regularised": BELT.format(speed=0.2, x0=1.0, t_end=60.0, run='stick_slip = "regularised"',
                                            friction='law = "coulomb"\nstatic = 1.0\nkinetic = 0.6'),
    "belt-expression-exact": BELT.format(speed=0.2, x0=1.0, t_end=50.0, run="", friction=(
        'law = "expression"\nkinetic = "Fc + (Fs - Fc)*exp(-v/vs) + c*v"\nstatic = 1.5\n'
        "[friction.parameters]\nFc = 1.0\nFs = 1.5\nvs = 0.05\nc = 0.4")),
    "belt-stribeck-exp": BELT.format(speed=0.3, x0=0.5, t_end=50.0, run="", friction=(
        'law = "stribeck-exp"\nFs = 1.5\nFc = 1.0\nvs = 0.1\ndelta = 2.0\nsigma2 = 0.4')),
    # LuGre's bristle state is stiff: the reference run tightens the engine's tolerance (see validation.md)
    "belt-lugre": BELT.format(speed=0.1, x0=0.5, t_end=20.0, run="rtol = 1e-11\natol = 1e-13", friction=(
        'law = "lugre"\nsigma0 = 1e5\nsigma1 = 316.0\nsigma2 = 0.4\nFc = 1.0\nFs = 1.5\nvs = 0.01')),
    "traction-stribeck": "@traction-stribeck.toml",
    "traction-magic-formula": DRIVE.format(type="traction", torque=3000.0, t_end=5.0, friction=(
        'law = "pacejka"\ntir = "CityBus_Pac02Tire.tir"')),
    "braking-rational": DRIVE.format(type="braking", torque=-2000.0, t_end=5.0, friction=RATIONAL),
    # ends at the terminal event wheel_lock (3.567 s), where the braking slip's 1/V2 makes the model singular
    "complex-braking-wheel-lock": "@braking-complex.toml",
    "locked-wheel-coulomb-exact": """
[model]
type = "locked-wheel"
sprung_mass = "4 t"
wheel_mass = 400.0
stiffness = "1000 kN/m"
damping = 2000.0
[friction]
law = "coulomb"
static = "12 kN"
kinetic = "9 kN"
[initial]
V1 = "18 km/h"
V2 = "18 km/h"
[run]
t_end = 3.0
sample_rate = 1000.0
""",
}
TOLERANCE = 1e-6  # max |FMU − engine| over the run, relative to the state's largest magnitude


def run_file(tmp_path: Path, case: str) -> Path:
    text = CASES[case]
    if text.startswith("@"):
        return EX / text[1:]
    path = tmp_path / f"{case}.toml"
    path.write_text(text)
    return path


def reference(path: Path):
    cfg = load_simulation(path)
    return cfg, simulate(cfg.model, cfg.initial, cfg.settings)


def max_relative_error(res, ds, names, t_stop: float) -> dict[str, float]:
    t = ds["time"].values
    keep = t <= min(t_stop, float(res["time"][-1])) + 1e-12
    out = {}
    for name in names:
        fmu_values = np.interp(t[keep], res["time"], res[name])
        ref = ds[name].values[keep]
        out[name] = float(np.max(np.abs(fmu_values - ref)) / max(np.max(np.abs(ref)), 1e-300))
    return out


@pytest.mark.parametrize("case", sorted(CASES))
def test_fmu_matches_the_engine_in_model_exchange_and_co_simulation(tmp_path, case):
    path = run_file(tmp_path, case)
    fmu = tmp_path / "m.fmu"
    result = export_fmu(path, fmu)
    assert validate_fmu(str(fmu)) == []
    cfg, ds = reference(path)
    states = list(cfg.model.state_names)
    t_end, dt = cfg.settings.t_end, 1.0 / cfg.settings.sample_rate
    for kind, rtol in (("ModelExchange", 1e-11), ("CoSimulation", 1e-11)):
        res = simulate_fmu(str(fmu), fmi_type=kind, stop_time=t_end, output_interval=dt, relative_tolerance=rtol,
                           output=states + list(result.outputs))
        # both end where the engine ends (a terminal event), to the event location's accuracy
        assert res["time"][-1] == pytest.approx(ds.attrs["t_final"], abs=1e-6), kind
        errors = max_relative_error(res, ds, states, ds.attrs["t_final"])
        assert max(errors.values()) < TOLERANCE, (kind, errors)
        for name in result.outputs:  # outputs too, where the engine writes them
            if name in ds and np.max(np.abs(ds[name].values)) > 0:
                err = max_relative_error(res, ds, [name], ds.attrs["t_final"])[name]
                assert err < 1e3 * TOLERANCE, (kind, name, err)


def test_the_exact_switch_sticks_where_the_engine_sticks(tmp_path):
    fmu = tmp_path / "belt.fmu"
    export_fmu(EX / "belt-coulomb.toml", fmu)
    cfg, ds = reference(EX / "belt-coulomb.toml")
    res = simulate_fmu(str(fmu), fmi_type="CoSimulation", stop_time=cfg.settings.t_end, output_interval=1e-3,
                       relative_tolerance=1e-11, output=["x", "v", "stuck"])
    stuck = np.interp(ds["time"].values, res["time"], res["stuck"]) > 0.5
    agree = np.mean(stuck == (ds["stuck"].values == 1))
    assert ds["stuck"].values.mean() > 0.2 and agree > 0.999
    stuck_v = res["v"][res["stuck"] == 1]  # while stuck the mass moves with the belt, exactly
    assert np.max(np.abs(stuck_v - 0.2)) < 1e-9


def test_parameters_are_tunable_and_used(tmp_path):
    fmu = tmp_path / "belt.fmu"
    export_fmu(EX / "belt-coulomb.toml", fmu)
    changed = tmp_path / "faster.toml"
    changed.write_text((EX / "belt-coulomb.toml").read_text().replace("belt_speed = 0.2", "belt_speed = 0.35")
                       .replace("kinetic = 0.6", "kinetic = 0.5"))
    cfg, ds = reference(changed)
    res = simulate_fmu(str(fmu), fmi_type="CoSimulation", stop_time=30.0, output_interval=1e-3,
                       relative_tolerance=1e-11, output=["x", "v"],
                       start_values={"belt_speed": 0.35, "friction.R2": 0.5})
    errors = max_relative_error(res, ds, ["x", "v"], 30.0)
    assert max(errors.values()) < TOLERANCE, errors


def test_model_description_names_units_and_structure(tmp_path):
    fmu = tmp_path / "belt.fmu"
    export_fmu(EX / "belt-coulomb.toml", fmu)
    md = read_model_description(str(fmu))
    cfg, ds = reference(EX / "belt-coulomb.toml")
    by_name = {v.name: v for v in md.modelVariables}
    for name in ("x", "v", "friction_force", "relative_velocity", "energy", "stuck"):  # the netCDF names
        assert name in by_name and name in ds
    assert by_name["x"].start == "1.0" and by_name["x"].initial == "exact" and by_name["x"].unit == "m"
    assert by_name["der(v)"].derivative is by_name["v"] and by_name["der(v)"].unit == "m/s**2"
    mass = by_name["mass"]
    assert (mass.causality, mass.variability, mass.unit, mass.start) == ("parameter", "tunable", "kg", "1.0")
    assert by_name["friction.R1"].start == "1.0" and by_name["friction.R1"].unit == "N"
    assert by_name["stuck"].type == "Integer" and by_name["stuck"].variability == "discrete"
    units = {u.name: u.baseUnit for u in md.unitDefinitions}
    assert (units["N"].kg, units["N"].m, units["N"].s) == (1, 1, -2)
    assert {u.variable.name for u in md.outputs} == {"friction_force", "relative_velocity", "energy", "stuck"}
    assert [u.variable.name for u in md.derivatives] == ["der(x)", "der(v)"]
    initial = [u.variable.name for u in md.initialUnknowns]
    assert set(initial) == {"der(x)", "der(v)", "friction_force", "relative_velocity", "energy", "stuck"}
    assert md.numberOfEventIndicators == 2 and md.defaultExperiment.stopTime == "100.0"
    assert md.modelExchange is not None and md.coSimulation is not None
    with zipfile.ZipFile(fmu) as z:
        names = set(z.namelist())
        assert {"modelDescription.xml", "binaries/linux64/belt_oscillator.so", "sources/model.c", "sources/runtime.c",
                "sources/fmi2Functions.h", "sources/LICENSE.txt"} <= names
        assert "x[0]" in z.read("sources/model.c").decode()  # user names never enter the C code
        ET.fromstring(z.read("modelDescription.xml"))


@pytest.mark.skipif(shutil.which("readelf") is None, reason="readelf (binutils) not installed")
def test_the_binary_needs_no_python(tmp_path):
    fmu = tmp_path / "t.fmu"
    export_fmu(run_file(tmp_path, "traction-stribeck"), fmu)
    with zipfile.ZipFile(fmu) as z:
        lib = tmp_path / "lib.so"
        lib.write_bytes(z.read(next(n for n in z.namelist() if n.startswith("binaries/"))))
    needed = subprocess.run(["readelf", "-d", str(lib)], capture_output=True, text=True, check=True).stdout
    libs = {line.split("[")[1].split("]")[0] for line in needed.splitlines() if "(NEEDED)" in line}
    assert libs <= {"libm.so.6", "libc.so.6"} and not any("python" in n for n in libs)


def test_cli_export_fmu(cli, tmp_path):
    out = tmp_path / "b.fmu"
    result = cli("export-fmu", EX / "brusselator.toml", "--out", out, "--json")
    assert result.code == 0, result.err
    import json

    summary = json.loads(result.out)
    assert summary["states"] == ["x", "y"] and summary["parameters"] == ["A", "B"] and out.exists()
    assert summary["stick_slip"] == "smooth law" and summary["interfaces"] == ["ModelExchange", "CoSimulation"]


def test_a_missing_compiler_is_one_line_and_writes_nothing(cli, tmp_path, monkeypatch):
    monkeypatch.setenv("CC", "no-such-compiler")
    out = tmp_path / "b.fmu"
    result = cli("export-fmu", EX / "belt-coulomb.toml", "--out", out)
    assert_one_line_error(result)
    assert "CC" in result.err and not out.exists() and not list(tmp_path.iterdir())


def test_names_and_descriptions_that_xml_or_c_cannot_hold_give_a_well_formed_fmu(tmp_path):
    """A non-ASCII model name becomes an ASCII modelIdentifier; control characters in a description are
    replaced, and modelDescription.xml stays well-formed (issue 30)."""
    src = (EX / "brusselator.toml").read_text(encoding="utf-8")
    text = src.replace('name = "brusselator"', 'name = "Модель\\u0001x"\ndescription = "a\\u0007b\\u001fc <&>"', 1)
    path = tmp_path / "s.toml"
    path.write_text(text, encoding="utf-8")
    fmu = tmp_path / "m.fmu"
    export_fmu(path, fmu)
    with zipfile.ZipFile(fmu) as z:
        root = ET.fromstring(z.read("modelDescription.xml"))
    ident = root.find("ModelExchange").get("modelIdentifier")
    assert ident.isascii() and ident.isidentifier()
    assert validate_fmu(str(fmu)) == []
