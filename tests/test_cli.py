"""CLI: every verb has --help, data verbs have --json, user errors are one line and exit status 2."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

from .conftest import TIRES, assert_one_line_error

VERBS = [[], ["reproduce"], ["params"], ["params", "show"], ["laws"], ["laws", "list"], ["laws", "plot"],
         ["tire"], ["tire", "show"], ["tire", "eval"], ["tire", "plot"], ["simulate"], ["sweep"], ["analyze"],
         ["hopf"], ["cycles"]]


@pytest.mark.parametrize("verb", VERBS, ids=lambda v: " ".join(v) or "root")
def test_help_on_every_verb(cli, verb):
    result = cli(*verb, "--help")
    assert result.code == 0 and "Usage:" in result.out


def test_version(cli):
    from tractionosc import __version__

    result = cli("--version")
    assert result.code == 0 and result.out.strip() == f"tractionosc {__version__}"


MF62 = "bus_mf62.tir"  # shipped, synthetic


def test_tire_eval_json_grid(cli):
    result = cli("tire", "eval", TIRES[1], "--fz", "30000", "--kappa", "-0.2:0.2:5", "--alpha", "0:0.1:3", "--json")
    assert result.code == 0, result.err
    rows = json.loads(result.out)
    from tractionosc.laws.pacejka.evaluate import OUTPUTS

    # an MF 5.2 file: no pressure column; every output of the model on every row
    assert len(rows) == 15 and set(rows[0]) == {"fz", "kappa", "alpha", "gamma", "vx", "phit", *OUTPUTS}
    assert rows[0]["kappa"] == -0.2 and rows[0]["alpha"] == 0.0 and rows[1]["alpha"] == 0.05
    from tractionosc.laws import MagicFormulaTire

    fx, fy = MagicFormulaTire(TIRES[1]).forces(0.1, 0.05, 0.0, 30000.0)
    row = next(r for r in rows if r["kappa"] == pytest.approx(0.1) and r["alpha"] == pytest.approx(0.05))
    assert row["fx"] == pytest.approx(float(fx)) and row["fy"] == pytest.approx(float(fy))


def test_tire_eval_defaults_and_options(cli):
    rows = json.loads(cli("tire", "eval", TIRES[1], "--fz", "20000", "--json").out)
    assert len(rows) == 1 and rows[0]["kappa"] == 0.0 and rows[0]["alpha"] == 0.0
    iced = json.loads(cli("tire", "eval", TIRES[1], "--fz", "35000", "--kappa", "0.15", "--mu-road", "0.35",
                          "--gamma", "0.01", "--json").out)
    assert abs(iced[0]["fx"]) < 0.36 * 35000


def test_tire_show_json(cli, tir_path):
    data = json.loads(cli("tire", "show", tir_path, "--json").out)
    assert {"nominal_load_N", "peak_mu_x", "peak_mu_y", "slip_stiffness_x_N", "cornering_stiffness_N_per_rad",
            "unloaded_radius_m", "relaxation_length_x_m"} <= set(data)


def test_params_show(cli):
    result = cli("params", "show", "ebus-18t", "--json")
    data = json.loads(result.out)
    assert data["vehicle"]["mass"] == {"value": 18000.0, "unit": "kg", "source": "Klimov 2023, Table 2: GVW"}
    table = cli("params", "show", "ebus-18t")
    assert table.code == 0 and "vehicle.wheelbase" in table.out


def test_laws_list_json(cli):
    data = json.loads(cli("laws", "list", "--json").out)
    assert len(data) == 8 and {"V21", "V22", "k"} <= set(next(d for d in data if d["family"] == "stribeck-poly")["parameters"])


def test_plots_are_written(cli, tmp_path):
    out = tmp_path / "f.png"
    r = cli("laws", "plot", "stribeck-poly", "-p", "V21=0.5 m/s", "-p", "V22=0.8", "--range", "-2", "2", "--out", out)
    assert r.code == 0, r.err
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    out2 = tmp_path / "e.png"
    r = cli("laws", "plot", "expression", "-p", "kinetic=a + b*v", "-p", "parameters.a=1", "-p", "parameters.b=2",
            "--out", out2)
    assert r.code == 0, r.err and out2.exists()
    out3 = tmp_path / "t.png"
    assert cli("tire", "plot", TIRES[0], "--load", "20000", "--out", out3).code == 0 and out3.exists()


@pytest.mark.parametrize("args", [
    ["nonsense"],
    ["tire", "show", "missing.tir"],
    ["tire", "eval", TIRES[1], "--pressure", "8 bar"],  # an MF 5.2 file has no pressure model
    ["tire", "eval", MF62, "--pressure", "-1 bar"],
    ["tire", "eval", MF62, "--pressure", "800 kg"],
    ["tire", "eval", MF62, "--phit", "3"],  # beyond 1/R0
    ["tire", "eval", TIRES[1], "--phit", "0.1"],  # no [TURNSLIP_COEFFICIENTS]
    ["tire", "eval", MF62, "--fz", "0:1e5:2000", "--kappa", "0:1:2000"],  # 4e6 points
    ["tire", "eval", MF62, "--speed", "0"],
    ["tire", "eval", MF62, "--out", "table.xlsx"],
    ["tire", "eval", TIRES[1], "--fz", "abc"],
    ["tire", "eval", TIRES[1], "--fz", "-5"],
    ["tire", "eval", TIRES[1], "--fz", "nan"],
    ["tire", "eval", TIRES[1], "--fz", "1", "--kappa", "0:1"],
    ["tire", "eval", TIRES[1], "--fz", "1", "--kappa", "0:1:0"],
    ["tire", "eval", TIRES[1], "--fz", "1", "--kappa", "a:b:c"],
    ["tire", "eval", TIRES[1], "--fz", "1", "--mu-road", "-1"],
    ["tire", "eval", TIRES[1], "--fz", "1", "--bogus"],
    ["tire", "plot", TIRES[1], "--load", "-3"],
    ["params", "show", "nope"],
    ["params", "show", "ebus-18t", "--set", "vehicle.mass=-3"],
    ["params", "show", "ebus-18t", "--set", "vehicle.mass"],
    ["params", "show", "ebus-18t", "--set", "vehicle.colour=red"],
    ["params", "show", "ebus-18t", "--set", "road.mu=2 m/s"],
    ["laws", "plot", "nope"],
    ["laws", "plot", "stribeck-poly", "-p", "V22=0.1"],
    ["laws", "plot", "stribeck-poly", "-p", "colour=1"],
    ["laws", "plot", "stribeck-poly", "--range", "2", "1"],
    ["laws", "plot", "expression", "-p", "kinetic=__import__('os')"],
])
def test_user_errors_are_one_line_exit_2(cli, args, tmp_path):
    result = cli(*args)
    assert_one_line_error(result)


def test_bad_tir_file_through_cli(cli, tmp_path):
    bad = tmp_path / "bad.tir"
    bad.write_text("[MODEL]\nPROPERTY_FILE_FORMAT = 'PAC2002'\n")
    result = cli("tire", "show", bad)
    assert_one_line_error(result)
    assert str(bad) in result.err


def test_installed_entry_point_runs():
    """The console script, as a user runs it: a clean error in a separate process."""
    proc = subprocess.run([sys.executable, "-m", "tractionosc", "tire", "show", "nowhere.tir"],
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2 and proc.stderr.count("\n") == 1 and "Traceback" not in proc.stderr


def test_figures_are_written_in_the_format_their_suffix_names(cli, tmp_path):
    """``--plot p.jpg`` wrote PNG bytes under a .jpg name; the suffix now chooses the format."""
    magic = {".png": b"\x89PNG", ".jpg": b"\xff\xd8\xff", ".svg": b"<?xml", ".pdf": b"%PDF"}
    for suffix, head in magic.items():
        out = tmp_path / f"law{suffix}"
        assert cli("laws", "plot", "coulomb", "--out", out).code == 0
        assert out.read_bytes().startswith(head), suffix
