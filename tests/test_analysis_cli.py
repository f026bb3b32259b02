"""CLI of the analysis: hopf, cycles, analyze, and system files everywhere; bad files get one line."""

import json

import pytest
import xarray as xr

from .conftest import assert_one_line_error

BRUSSELATOR = """
[system]
name = "brusselator"
states = ["x", "y"]
[parameters]
A = 1.0
B = 2.0
[equations]
x = "A - (B + 1)*x + x**2*y"
y = "B*x - x**2*y"
[guess]
x = 1.0
y = 2.0
[run]
t_end = 20.0
sample_rate = 50.0
"""


@pytest.fixture
def system_file(tmp_path):
    path = tmp_path / "bru.toml"
    path.write_text(BRUSSELATOR)
    return path


def test_hopf_json(cli, system_file):
    result = cli("hopf", system_file, "--param", "B", "--range", "1", "3", "--json")
    assert result.code == 0, result.err
    rows = json.loads(result.out)
    assert len(rows) == 1 and set(rows[0]) == {"param", "value", "omega", "l1", "criticality", "state"}
    assert rows[0]["param"] == "B" and rows[0]["value"] == pytest.approx(2.0, abs=1e-9)
    assert rows[0]["l1"] == pytest.approx(-0.5, rel=1e-8) and rows[0]["criticality"] == "supercritical"
    assert rows[0]["state"] == pytest.approx({"x": 1.0, "y": 2.0})


def test_cycles_and_simulate_use_the_same_file(cli, system_file, tmp_path):
    result = cli("cycles", system_file, "--param", "B", "--range", "1.5", "2.5", "--max-points", "15", "--json")
    assert result.code == 0, result.err
    branches = json.loads(result.out)
    assert branches[0]["cycles"] and all(c["stable"] for c in branches[0]["cycles"])
    out = tmp_path / "b.nc"
    assert cli("simulate", system_file, "--out", out, "--t-end", "5").code == 0
    with xr.open_dataset(out) as ds:
        assert set(ds.data_vars) >= {"x", "y"} and ds.sizes["time"] == 251


BAD = {
    "no system": "[parameters]\nA = 1.0\n",
    "bad state": BRUSSELATOR.replace('states = ["x", "y"]', 'states = ["x", "__class__"]'),
    "missing equation": BRUSSELATOR.replace('y = "B*x - x**2*y"\n', ""),
    "hostile": BRUSSELATOR.replace('"B*x - x**2*y"', '"().__class__.__bases__"'),
    "unknown name": BRUSSELATOR.replace('"B*x - x**2*y"', '"C*x"'),
    "param clash": BRUSSELATOR.replace("B = 2.0", "B = 2.0\nx = 3.0"),
    "bad value": BRUSSELATOR.replace("A = 1.0", 'A = "one"'),
    "unknown section": BRUSSELATOR + "\n[extra]\nq = 1\n",
    "bad guess": BRUSSELATOR.replace("x = 1.0\ny = 2.0", "z = 1.0"),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_system_files(cli, tmp_path, case):
    path = tmp_path / "s.toml"
    path.write_text(BAD[case])
    result = cli("hopf", path, "--param", "B", "--range", "1", "3")
    assert_one_line_error(result)
    assert "s.toml" in result.err


def test_bad_arguments(cli, system_file):
    assert_one_line_error(cli("hopf", system_file, "--param", "Q", "--range", "1", "3"))
    assert_one_line_error(cli("hopf", system_file, "--param", "B", "--range", "3", "1"))
    assert_one_line_error(cli("cycles", system_file, "--param", "B", "--range", "1", "3", "--max-points", "0"))
    assert_one_line_error(cli("hopf", system_file, "--param", "B"))


@pytest.mark.slow
def test_analyze_json(cli):
    result = cli("analyze", "--json")
    assert result.code == 0, result.err
    rows = json.loads(result.out)
    assert len(rows) == 10
    for r in rows:
        assert r["classification"] in ("zero", "sign-constant", "sign-variable")
        assert r["paper_excitation"] in ("none", "soft", "hard", "conservative")
        assert r["excitation"] in ("none", "soft", "hard", "conservative")
        assert isinstance(r["limit_cycle_simulated"], bool) and isinstance(r["agrees"], bool)
        assert all({"param", "value"} <= set(h) for h in r["hopf"])
