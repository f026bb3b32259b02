"""``tractionosc simulate``: run files in, netCDF out; bad files get one line, exit 2 and no output."""

import json

import pytest
import xarray as xr

from .conftest import assert_one_line_error

GOOD = """
[model]
type = "belt-oscillator"
mass = 1.0
stiffness = 1.0
damping = 0.0
belt_speed = "0.2 m/s"
[friction]
law = "coulomb"
static = 1.0
kinetic = 0.6
[initial]
x = 1.0
v = 0.2
[run]
t_end = 20.0
sample_rate = 100.0
rtol = 1e-8
atol = 1e-10
solver = "auto"
"""


def _write(tmp_path, text, name="run.toml"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_simulate_writes_netcdf_with_states_and_stuck(cli, tmp_path):
    out = tmp_path / "run.nc"
    result = cli("simulate", _write(tmp_path, GOOD), "--out", out, "--json")
    assert result.code == 0, result.err
    summary = json.loads(result.out)
    assert summary["states"] == ["x", "v"] and summary["samples"] == 2001
    ds = xr.open_dataset(out)
    assert {"x", "v", "stuck", "friction_force"} <= set(ds.data_vars)
    assert ds.x.attrs["units"] == "m" and ds.time.attrs["units"] == "s"
    assert ds.attrs["model"] == "belt-oscillator" and "tractionosc_version" in ds.attrs
    assert '"friction.R1" = 1.0' in ds.attrs["parameters"]
    assert set(ds.stuck.values.tolist()) == {0, 1}
    ds.close()


@pytest.mark.parametrize("model_type, extra", [
    ("traction", {"law": "stribeck-poly", "k": 40000.0, "V21": 0.5, "V22": 0.9}),
    ("braking", {"law": "rational", "mu_p": 0.8, "s_p": 0.1, "fz": "30 kN"}),
    ("complex", {"law": "rational", "mu_p": 0.8, "s_p": 0.1, "fz": "30 kN"}),
])
def test_drive_models_from_files(cli, tmp_path, model_type, extra):
    friction = "\n".join(f"{k} = {json.dumps(v)}" for k, v in extra.items())
    brake = '[brake]\nlaw = "brake-poly"\nk = 500.0\nomega1 = 5.0\nomega2 = 8.0\n' if model_type == "complex" else ""
    torque = "3000.0" if model_type == "traction" else "-2000.0"
    text = f"""
[model]
type = "{model_type}"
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
{brake}
[initial]
V1 = "18 km/h"
V2 = "18 km/h"
omega_k = 10.4
omega_m = 10.4
[run]
t_end = 0.5
sample_rate = 1000.0
"""
    out = tmp_path / "d.nc"
    result = cli("simulate", _write(tmp_path, text), "--out", out)
    assert result.code == 0, result.err
    ds = xr.open_dataset(out)
    assert ds.sizes["time"] == 501 and "omega_m" in ds and float(ds.V1[0]) == pytest.approx(5.0)
    ds.close()


BAD = {
    "unknown section": GOOD + "\n[colour]\nx = 1\n",
    "unknown model key": GOOD.replace("damping = 0.0", "damping = 0.0\ncolour = 1"),
    "missing key": GOOD.replace("stiffness = 1.0\n", ""),
    "bad unit": GOOD.replace('"0.2 m/s"', '"0.2 kg"'),
    "negative mass": GOOD.replace("mass = 1.0", "mass = -1.0"),
    "bad model": GOOD.replace('"belt-oscillator"', '"pendulum"'),
    "bad law": GOOD.replace('"coulomb"', '"glue"'),
    "law domain": GOOD.replace("kinetic = 0.6", "kinetic = 1.6"),
    "stribeck domain": GOOD.replace('law = "coulomb"\nstatic = 1.0\nkinetic = 0.6', 'law = "stribeck-poly"\nk = 1\nV21 = 2\nV22 = 1'),
    "unknown state": GOOD.replace("v = 0.2\n", "w = 0.2\n"),
    "bad solver": GOOD.replace('"auto"', '"euler"'),
    "bad rtol": GOOD.replace("rtol = 1e-8", "rtol = -1"),
    "syntax": GOOD.replace("[run]", "[run"),
    "hostile expression": GOOD.replace('law = "coulomb"\nstatic = 1.0\nkinetic = 0.6',
                                       'law = "expression"\nkinetic = "__import__(\'os\').getcwd()"'),
    "complex without brake": GOOD.replace('"belt-oscillator"', '"complex"'),
    "slip law on belt": GOOD.replace('law = "coulomb"\nstatic = 1.0\nkinetic = 0.6', 'law = "rational"\nmu_p = 0.8\ns_p = 0.1'),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_run_files(cli, tmp_path, case):
    out = tmp_path / "out.nc"
    result = cli("simulate", _write(tmp_path, BAD[case]), "--out", out)
    assert_one_line_error(result)
    assert "run.toml" in result.err
    assert not out.exists() and not list(tmp_path.glob("*.part*"))


def test_bad_arguments(cli, tmp_path):
    assert_one_line_error(cli("simulate", tmp_path / "missing.toml", "--out", tmp_path / "o.nc"))
    assert_one_line_error(cli("simulate", _write(tmp_path, GOOD), "--out", tmp_path / "o.txt"))
    assert_one_line_error(cli("simulate", _write(tmp_path, GOOD), "--out", tmp_path / "o.nc", "--t-end", "-1"))
    assert not (tmp_path / "o.nc").exists()


def test_solver_failure_is_one_line_exit_2_and_no_file(cli, tmp_path):
    text = GOOD.replace('law = "coulomb"\nstatic = 1.0\nkinetic = 0.6', 'law = "expression"\nkinetic = "exp(40*v)"')
    text = text.replace("v = 0.2\n", "v = -1.0\n").replace('"0.2 m/s"', '"1 m/s"')
    out = tmp_path / "f.nc"
    result = cli("simulate", _write(tmp_path, text), "--out", out)
    assert_one_line_error(result)
    assert result.err.startswith("tractionosc: error: solver failed: ") and "t = " in result.err
    assert not out.exists()
