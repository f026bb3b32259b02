"""Sweeps: every case validated up front, results independent of the number of workers."""

import pytest
import xarray as xr

from tractionosc.errors import UserInputError
from tractionosc.sweeps import read_summary, run_sweep
from tractionosc.sweeps.sweep_file import load_sweep

from .conftest import assert_one_line_error

BASE = """
[model]
type = "belt-oscillator"
mass = 1.0
stiffness = 1.0
belt_speed = 1.5
[friction]
law = "stribeck-poly"
k = 3.0
V21 = 1.0
V22 = 2.0
[initial]
x = 1.5
[run]
t_end = 60.0
sample_rate = 20.0
"""


def _files(tmp_path, sweep_text):
    (tmp_path / "base.toml").write_text(BASE)
    path = tmp_path / "sweep.toml"
    path.write_text(sweep_text)
    return path


GRID = 'base = "base.toml"\n[grid]\n"model.belt_speed" = [0.8, 1.5, 2.4]\n"friction.V22" = ["1.8 m/s", 2.0]\n'


def test_results_do_not_depend_on_workers(tmp_path):
    plan = load_sweep(_files(tmp_path, GRID + "[sweep]\nsave_runs = true\n"))
    assert len(plan.cases) == 6
    one = read_summary(run_sweep(plan, tmp_path / "one.nc", workers=1))
    two = read_summary(run_sweep(plan, tmp_path / "two.nc", workers=2))
    for a, b in zip(one, two):
        a.pop("wall_seconds"), b.pop("wall_seconds")
        assert a == b
    # a column mixing "1.8 m/s" and 2.0 keeps the values as given, as text
    by_speed = {(r["model.belt_speed"], r["friction.V22"]): r["v_ptp"] for r in one}
    assert by_speed[(1.5, "2.0")] > 1.0 and by_speed[(0.8, "2.0")] < 1e-3 and by_speed[(2.4, "2.0")] < 1e-3
    runs = sorted((tmp_path / "two").glob("case-*.nc"))
    assert len(runs) == 6
    with xr.open_dataset(runs[0]) as ds:
        assert "case 0" in ds.attrs["scenario"] and "x" in ds


def test_case_list(tmp_path):
    text = 'base = "base.toml"\n[[cases]]\n"model.belt_speed" = 1.2\n[[cases]]\n"model.belt_speed" = 1.7\n"initial.x" = 1.0\n'
    plan = load_sweep(_files(tmp_path, text))
    rows = read_summary(run_sweep(plan, tmp_path / "s.nc", workers=1))
    assert [r["model.belt_speed"] for r in rows] == [1.2, 1.7]


@pytest.mark.parametrize("text, needle", [
    ('[grid]\n"model.belt_speed" = [1.0]\n', "missing key 'base'"),
    ('base = "base.toml"\n', "exactly one of"),
    ('base = "base.toml"\n[grid]\n"model.belt_speed" = 1.0\n', "non-empty list"),
    ('base = "base.toml"\n[grid]\n"model.belt_speed" = [1.0, -1.0]\n"model.mass" = [-1.0]\n', "case 0"),
    ('base = "base.toml"\n[grid]\n"friction.V22" = [1.5, 5.0]\n', "case 1"),
    ('base = "base.toml"\n[grid]\n"colour" = [1]\n', "SECTION.KEY"),
    ('base = "base.toml"\n[grid]\n"model.belt_speed" = [1.0]\n[sweep]\nworkers = 0\n', "workers"),
    ('base = "missing.toml"\n[grid]\n"model.belt_speed" = [1.0]\n', "not found"),
])
def test_bad_sweep_files(tmp_path, text, needle):
    with pytest.raises(UserInputError) as info:
        load_sweep(_files(tmp_path, text))
    assert needle in info.value.one_line()


def test_sweep_cli(cli, tmp_path):
    path = _files(tmp_path, GRID)
    result = cli("sweep", path, "--out", tmp_path / "s.nc", "--workers", "2", "--no-progress")
    assert result.code == 0, result.err
    assert (tmp_path / "s.nc").exists()
    assert_one_line_error(cli("sweep", path, "--out", tmp_path / "s.txt"))
    assert_one_line_error(cli("sweep", tmp_path / "nope.toml", "--out", tmp_path / "s.nc"))
