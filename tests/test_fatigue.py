"""Fatigue (issue 28): rainflow counting, S–N curves, Miner's rule and `tractionosc damage`, against known
answers (ASTM E1049's example, a sine's damage-equivalent range, a two-block Miner sum, a constant torque's
revolutions) and against two independent libraries (rainflow: ASTM E1049; fatpack: the four-point method)."""

from __future__ import annotations

import json
import math
from collections import Counter

import numpy as np
import pytest

from tractionosc.fatigue.damage import DamageAccumulator, aligned_edges, history_damage
from tractionosc.fatigue.rainflow import RainflowCounter, count_cycles
from tractionosc.fatigue.sn import inverse_life
from tractionosc.params.schema import FatigueComponent

from .conftest import assert_one_line_error

ASTM = np.array([-2.0, 1.0, -3.0, 5.0, -1.0, 3.0, -4.0, 4.0, -2.0])  # ASTM E1049-85 Fig. 6 (rainflow example)


def component(**kw) -> FatigueComponent:
    base = dict(description="test", method="rainflow", reference_load=1000.0, reference_cycles=1e6, exponent=5.0)
    return FatigueComponent(**{**base, **kw})


def _by_range(c) -> dict:
    out = Counter()
    for r, n in zip(c.range, c.count):
        out[float(r)] += float(n)
    return dict(out)


def torque_log(n, fs=1000.0, seed=0, mean=2000.0):
    """Shaped like a real log: a kN·m mean, a 6.5 Hz oscillation from the first sample, noise, jittered stamps."""
    rng = np.random.default_rng(seed)
    t = np.cumsum(rng.uniform(0.8, 1.2, n)) / fs
    x = mean + 300 * np.sin(2 * np.pi * 6.5 * t) + 50 * rng.standard_normal(n)
    return t, x


def test_astm_e1049_example_counts_exactly():
    c = count_cycles(ASTM)
    assert _by_range(c) == {3.0: 0.5, 4.0: 1.5, 6.0: 0.5, 8.0: 1.0, 9.0: 0.5}  # ASTM E1049-85 Table 4


@pytest.mark.parametrize("walk", [False, True], ids=["white", "random-walk"])
def test_cycles_equal_the_astm_library_cycle_for_cycle(walk):
    rainflow = pytest.importorskip("rainflow")
    rng = np.random.default_rng(3)
    for _ in range(200):
        x = rng.standard_normal(int(rng.integers(2, 500)))
        x = np.cumsum(x) if walk else x
        c = count_cycles(x, chunk=int(rng.integers(1, 60)))
        ours = sorted(zip(np.round(c.range, 10), np.round(c.mean, 10), c.count))
        ref = sorted((round(r, 10), round(m, 10), n) for r, m, n, _, _ in rainflow.extract_cycles(x))
        assert ours == ref


def test_full_cycles_and_residue_equal_fatpack():
    fatpack = pytest.importorskip("fatpack")
    rng = np.random.default_rng(4)
    _, x = torque_log(20_000, seed=4)
    x = x + rng.standard_normal(x.size)  # no plateaus
    counter = RainflowCounter()
    full = counter.feed(x)
    rev = x[np.r_[0, np.flatnonzero(np.diff(np.sign(np.diff(x))) != 0) + 1, x.size - 1]]
    cyc, res = fatpack.find_rainflow_cycles(rev)
    assert np.array_equal(np.column_stack([full.start, full.end]), cyc)
    counter.finish()
    assert np.array_equal(counter.residue, res)


def test_counting_in_chunks_equals_counting_whole():
    t, x = torque_log(300_000, seed=5)
    whole = count_cycles(x)
    for chunk in (1, 7, 1000, 65_536):
        parts = count_cycles(x[:20_000] if chunk == 1 else x, chunk=chunk)
        ref = count_cycles(x[:20_000]) if chunk == 1 else whole
        for f in ("start", "end", "count"):
            assert np.array_equal(getattr(parts, f), getattr(ref, f))
    comp = component(method="ldd", reference_load=5000.0, exponent=6.61, knee_cycles=5e7)
    omega = np.full(x.size, 20.0)
    a = history_damage("r", comp, x, t, omega=omega, chunk=x.size)
    b = history_damage("r", comp, x, t, omega=omega, chunk=4096)
    assert np.array_equal(a.matrix, b.matrix)
    assert np.allclose(a.ldd, b.ldd, rtol=1e-12)
    assert a.damage == pytest.approx(b.damage, rel=1e-12)
    assert a.equivalent_range == pytest.approx(b.equivalent_range, rel=1e-12)
    assert a.revolutions == pytest.approx(b.revolutions, rel=1e-12)


def test_residue_stays_small_on_a_stationary_log():
    counter = RainflowCounter()
    for seed in range(20):
        counter.feed(torque_log(100_000, seed=seed)[1])
        assert counter.residue.size < 100


@pytest.mark.parametrize("k", [3.0, 5.0, 8.0])
def test_sine_damage_equivalent_range_is_twice_the_amplitude(k):
    n_cycles, amplitude = 500, 700.0
    t = np.linspace(0, n_cycles, 200 * n_cycles + 1)
    x = 3000 + amplitude * np.sin(2 * np.pi * t)
    res = history_damage("s", component(exponent=k), x, t, reference_cycles=n_cycles)
    assert res.equivalent_range == pytest.approx(2 * amplitude, rel=1e-3)  # the half cycles at the ends: 1/500


def test_two_block_miner_sum_in_closed_form():
    comp = component(reference_load=2000.0, reference_cycles=1e5, exponent=4.0)
    n1, n2, r1, r2 = 300, 2000, 1500.0, 800.0
    block = lambda r, n: np.tile([0.0, r], n)  # noqa: E731 (n full cycles of range r about r/2)
    x = np.concatenate([block(r1, n1), block(r2, n2), [0.0]])
    res = history_damage("b", comp, x, np.arange(x.size, dtype=float))
    closed = n1 / (1e5 * (2000 / r1) ** 4) + n2 / (1e5 * (2000 / r2) ** 4)
    # the one range between the blocks (r1 -> 0 -> r2) closes as a cycle of r1 or leaves a half cycle: 1/n1
    assert res.damage == pytest.approx(closed, rel=2e-3)


def test_knee_cutoff_haibach_and_miner():
    ld = 1000.0 * (1e6 / 1e7) ** (1 / 5)  # the knee's load
    loads = np.array([0.5 * ld, ld, 2 * ld])
    cut = inverse_life(component(knee_cycles=1e7, beyond_knee="cutoff"), loads)
    hai = inverse_life(component(knee_cycles=1e7, beyond_knee="haibach"), loads)
    mnr = inverse_life(component(knee_cycles=1e7, beyond_knee="miner"), loads)
    assert cut[0] == 0.0 and cut[1] == pytest.approx(1e-7) and cut[2] == pytest.approx(2 ** 5 / 1e7)
    assert hai[0] == pytest.approx(0.5 ** 9 / 1e7) and hai[2] == cut[2]
    assert mnr[0] == pytest.approx(0.5 ** 5 / 1e7)


def test_constant_torque_gives_revolutions_and_bearing_life_in_closed_form():
    """ISO 281: L10 = (C / P)^3 1e6 revolutions; constant P, so the damage is revolutions / L10."""
    comp = component(method="ldd", reference_load=25_000.0, exponent=3.0, speed_ratio=22.63)
    t = np.linspace(0, 100, 10_001)
    torque = np.full(t.size, 2000.0)
    torque[::2] += 1e-6  # not constant (a history needs a cycle); the damage unchanged to 1e-9
    omega = np.full(t.size, 2 * np.pi * 5)  # 5 wheel rev/s
    res = history_damage("bearing", comp, torque, t, omega=omega, speed=np.full(t.size, 14.0))
    assert res.revolutions == pytest.approx(500.0, rel=1e-12)
    assert res.damage == pytest.approx(500 * 22.63 / ((25_000 / 2000) ** 3 * 1e6), rel=1e-6)
    assert res.damage_per_km == pytest.approx(res.damage / 1.4, rel=1e-9)
    assert res.damage_by_sign["negative"] == 0.0
    assert res.ldd.sum() == pytest.approx(500.0)


def test_ldd_keeps_the_two_signs_apart():
    edges = aligned_edges(-3.2, 7.9, 10)
    assert 0.0 in edges and edges[0] <= -3.2 and edges[-1] >= 7.9
    comp = component(method="ldd", reference_load=5000.0, exponent=6.61)
    t = np.linspace(0, 20, 4001)
    torque = np.where(t < 10, 3000.0, -1500.0) + 10 * np.sin(40 * t)
    res = history_damage("g", comp, torque, t, omega=np.full(t.size, 10.0))
    assert res.damage_by_sign["positive"] > 0 and res.damage_by_sign["negative"] > 0
    ratio = res.damage_by_sign["positive"] / res.damage_by_sign["negative"]
    assert ratio == pytest.approx(2 ** 6.61, rel=0.02)


def test_accumulator_memory_is_bounded_by_its_histograms():
    acc = DamageAccumulator("s", component(), np.linspace(0, 2000, 33), np.linspace(1000, 3000, 33),
                            aligned_edges(1000, 3000, 32))
    for seed in range(5):
        t, x = torque_log(200_000, seed=seed)
        acc.feed(x, 1e-3)
    res = acc.finish()
    assert res.cycles is None and res.matrix.shape == (32, 32)
    assert res.cycles_counted == pytest.approx(res.matrix.sum())


# ---- the command ---------------------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def bus_run(tmp_path_factory):
    from tractionosc.bus.api import simulate_scenario

    out = tmp_path_factory.mktemp("run") / "bus.nc"
    return out, simulate_scenario("straight-accel-dry", out, t_end=4.0)


def test_every_bus_run_carries_its_damage_per_km(cli, bus_run):
    """The summary, the netCDF attributes and `damage RUN.nc` give the same reducer and shaft damage per km."""
    import xarray as xr

    bus_run, summary = bus_run
    summary = summary["damage_per_km"]
    assert set(summary) == {"RL", "RR"} and set(summary["RL"]) == {"reducer", "shaft"}
    rows = {(r["channel"], r["component"]): r for r in json.loads(cli("damage", bus_run, "--json").out)}
    with xr.open_dataset(bus_run) as ds:
        for w in ("RL", "RR"):
            for c in ("reducer", "shaft"):
                assert ds.attrs[f"damage_per_km_{c}.{w}"] == pytest.approx(summary[w][c], rel=1e-12)
                assert rows[(f"wheel_torque.{w}", c)]["damage_per_km"] == pytest.approx(summary[w][c], rel=1e-12)


def test_suppress_gives_the_damage_off_and_on_and_the_life_factor(cli):
    r = cli("suppress", "straight-accel-dry", "--strategy", "active_damping", "--t-end", "3", "--no-linearise",
            "--json")
    assert r.code == 0, r.err
    for row in json.loads(r.out):
        for c in ("reducer", "shaft"):
            off, on = row[f"damage_per_km_{c}_off"], row[f"damage_per_km_{c}_on"]
            assert off > 0 and on > 0
            assert row[f"life_factor_{c}"] == pytest.approx(off / on, rel=1e-12)


def test_a_design_map_of_damage(cli, tmp_path):
    import xarray as xr

    out = tmp_path / "map.nc"
    r = cli("map", "straight-accel-dry", "--x", "road.mu=0.4,0.8", "--y", "drive.shaft_stiffness=1.2e5",
            "--metric", "damage", "--t-end", "2", "--out", out, "--plot", tmp_path / "m.png", "--json")
    assert r.code == 0, r.err
    data = json.loads(r.out)
    assert data["metric"] == "damage" and len(data["cells"]) == 2
    with xr.open_dataset(out) as ds:
        damage = ds["damage_per_km"].values.ravel()
    assert np.all(damage > 0)
    for cell, d in zip(data["cells"], damage):
        assert cell["value"] == pytest.approx(d) and cell["safe"] == bool(d <= 1e-6)


def test_damage_of_a_bus_run_needs_nothing_else(cli, bus_run, tmp_path):
    r = cli("damage", bus_run[0], "--json", "--plot", tmp_path / "d.png")
    assert r.code == 0, r.err
    rows = json.loads(r.out)
    assert {(x["channel"], x["component"]) for x in rows} == {
        (f"wheel_torque.{w}", c) for w in ("RL", "RR") for c in ("reducer", "shaft", "bearing")}
    for row in rows:
        for key in ("channel", "component", "unit", "exponent", "reference_cycles", "equivalent_range", "damage",
                    "damage_per_km", "damage_per_hour", "cycles", "ldd"):
            assert key in row
        assert row["damage"] > 0 and row["damage_per_km"] > 0
        assert sum(c[2] for c in row["cycles"]) == pytest.approx(row["cycles_counted"])
        assert all(c[2] in (0.5, 1.0) or row["cycles_binned"] for c in row["cycles"])
        assert sum(l[2] for l in row["ldd"]) == pytest.approx(row["revolutions"])
    assert (tmp_path / "d.png").stat().st_size > 10_000


def test_damage_of_a_recording_with_a_duty_file(cli, tmp_path):
    t, x = torque_log(30_000, seed=9)
    speed = np.full(t.size, 10.0)
    csv = tmp_path / "log.csv"
    np.savetxt(csv, np.column_stack([t, x / 1000, speed * 3.6, speed / 0.47 * 60 / (2 * np.pi)]), delimiter=",",
               header="time[s],torque[kNm],v[km/h],n_wheel[rpm]", comments="")
    duty = tmp_path / "duty.toml"
    duty.write_text('[duty]\nspeed = "v"\nrotation = "n_wheel"\n')
    r = cli("damage", csv, "--channel", "torque", "--duty", duty, "--component", "shaft", "--component", "reducer",
            "--exponent", "4", "--reference-cycles", "1e7", "--json")
    assert r.code == 0, r.err
    rows = json.loads(r.out)
    assert [x["component"] for x in rows] == ["shaft", "reducer"]
    assert rows[0]["exponent"] == 4 and rows[0]["reference_cycles"] == 1e7
    distance = rows[0]["distance_m"]
    assert distance == pytest.approx(10.0 * (t[-1] - t[0]), rel=1e-6)  # km/h read as such
    assert rows[1]["revolutions"] == pytest.approx(distance / (2 * math.pi * 0.47), rel=1e-6)  # rpm read as such
    assert rows[0]["cycles_binned"]  # thousands of distinct noisy cycles: the matrix's cells


@pytest.mark.parametrize("case", ["not-torque", "zero-exponent", "negative-exponent", "sn-without-units",
                                  "too-short", "no-component", "ldd-without-rotation", "bad-duty-key"])
def test_bad_damage_input_is_one_clear_error(cli, tmp_path, case):
    csv = tmp_path / "log.csv"
    n = 2 if case == "too-short" else 2000
    t, x = torque_log(n)
    np.savetxt(csv, np.column_stack([t, x, np.full(n, 10.0)]), delimiter=",", header="time,torque[N*m],v[m/s]",
               comments="")
    sn = tmp_path / "sn.toml"
    sn.write_text('[fatigue.shaft]\ndescription = "s"\nmethod = "rainflow"\nreference_load = 7000\n'
                  'reference_cycles = 1e6\nexponent = 8\n')
    duty = tmp_path / "duty.toml"
    duty.write_text('[duty]\nsped = "v"\n')
    args = {"not-torque": ["--channel", "v", "--component", "shaft"],
            "zero-exponent": ["--channel", "torque", "--exponent", "0"],
            "negative-exponent": ["--channel", "torque", "--exponent", "-3"],
            "sn-without-units": ["--channel", "torque", "--sn", sn],
            "too-short": ["--channel", "torque", "--component", "shaft", "--exponent", "3"],
            "no-component": ["--channel", "torque", "--component", "gearbox"],
            "ldd-without-rotation": ["--channel", "torque", "--component", "reducer"],
            "bad-duty-key": ["--channel", "torque", "--duty", duty]}[case]
    plot = tmp_path / "out.png"
    r = cli("damage", csv, *args, "--plot", plot)
    assert_one_line_error(r)
    assert not plot.exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["duty.toml", "log.csv", "sn.toml"]


def test_the_libraries_agree_on_the_projects_own_run(bus_run):
    """Issue 28: the two libraries and ours on a bus run's wheel torque — the same cycles (ASTM: rainflow; the
    full cycles and residue: fatpack), hence the same damage-equivalent range."""
    rainflow = pytest.importorskip("rainflow")
    fatpack = pytest.importorskip("fatpack")
    import xarray as xr

    with xr.open_dataset(bus_run[0]) as ds:
        x = ds["wheel_torque"].sel(wheel="RL").values.astype(float)
    ours = count_cycles(x, chunk=97)
    ref = sorted((round(r, 6), round(m, 6), n) for r, m, n, _, _ in rainflow.extract_cycles(x))
    assert sorted(zip(np.round(ours.range, 6), np.round(ours.mean, 6), ours.count)) == ref
    counter = RainflowCounter()
    first = counter.feed(x)
    last = counter.finish()  # the last point is a reversal to fatpack too: it may close one more cycle
    full = [(a, b) for a, b, n in zip(np.r_[first.start, last.start], np.r_[first.end, last.end],
                                      np.r_[first.count, last.count]) if n == 1.0]
    keep = np.r_[True, np.diff(x) != 0]  # fatpack's reversals need the plateaus out
    y = x[keep]
    rev = y[np.r_[0, np.flatnonzero(np.diff(np.sign(np.diff(y))) != 0) + 1, y.size - 1]]
    cyc, res = fatpack.find_rainflow_cycles(rev)
    assert np.array_equal(np.array(full), cyc)
    assert np.array_equal(counter.residue, res)
    k = 8.0
    del_ours = (np.sum(ours.count * ours.range ** k) / 1e6) ** (1 / k)
    del_ref = (sum(n * r ** k for r, _, n in ref) / 1e6) ** (1 / k)
    assert del_ours == pytest.approx(del_ref, rel=1e-9)
