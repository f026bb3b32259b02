"""Sweeps of any target on local processes and Dask, a store that loses nothing (workers and whole sweeps
killed, then resumed), failed cases recorded, and design maps whose linear boundary the simulation confirms."""

from __future__ import annotations

import contextlib
import json
import math
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from tractionosc.sweeps import bus_study, run_file_study, run_study
from tractionosc.sweeps.cases import file_cases, grid_cases, parse_grid
from tractionosc.sweeps.store import CaseStore, read_table

from .conftest import assert_one_line_error
from .test_bad_inputs import time_limit

EX = Path(__file__).resolve().parents[1] / "examples"
SPEEDS = [0.6, 0.9, 1.2, 1.35, 1.5, 1.65, 1.8, 2.1]


def slow_belt(tmp_path: Path) -> Path:
    """The Stribeck belt run over 200,000 s at 1 Hz output: ~1 s per case, long enough to be killed in."""
    text = (EX / "belt-stribeck.toml").read_text().replace("t_end = 200.0", "t_end = 200000.0")
    path = tmp_path / "slow-belt.toml"
    path.write_text(text.replace("sample_rate = 100.0", "sample_rate = 1.0"))
    return path


def without_timing(rows):
    """The rows without the wall-clock column (the one thing that may differ between executors)."""
    return [{k: v for k, v in r.items() if k != "wall_seconds"} for r in rows]


# ---- cases ---------------------------------------------------------------------------------------------
def test_grids_lists_units_and_the_product_order():
    assert parse_grid("road.mu=0.2:0.8:4") == ("road.mu", [0.2, 0.4, 0.6, 0.8])
    assert parse_grid("vehicle.mass=15 t:19 t:3") == ("vehicle.mass", ["15 t", "17 t", "19 t"])
    assert parse_grid("drive.shaft_stiffness=1e5,1.5e5") == ("drive.shaft_stiffness", [100000.0, 150000.0])
    keys, cases = grid_cases(["a=1:2:2", "b=10,20,30"])
    assert keys == ["a", "b"] and [tuple(c.values()) for c in cases] == [
        (1.0, 10.0), (1.0, 20.0), (1.0, 30.0), (2.0, 10.0), (2.0, 20.0), (2.0, 30.0)]


def test_cases_files(tmp_path):
    csv = tmp_path / "c.csv"
    csv.write_text("road.mu,vehicle.mass\n0.3,17 t\n0.8, 19 t\n")
    assert file_cases(csv) == (["road.mu", "vehicle.mass"], [{"road.mu": 0.3, "vehicle.mass": "17 t"},
                                                            {"road.mu": 0.8, "vehicle.mass": "19 t"}])
    toml = tmp_path / "c.toml"
    toml.write_text('[[cases]]\n"road.mu" = 0.3\n[[cases]]\n"road.mu" = 0.5\n"vehicle.mass" = "18 t"\n')
    assert file_cases(toml)[1] == [{"road.mu": 0.3}, {"road.mu": 0.5, "vehicle.mass": "18 t"}]


@pytest.mark.parametrize("args, needle", [
    (["--grid", "road.mu=0.2:0.8"], "LO:HI:N"),
    (["--grid", "road.mu=0.2:0.8:0"], "1 <= N"),
    (["--grid", "vehicle.mass=15 t:19 kg:3"], "same unit"),
    (["--grid", "road.mu=nan:1:3"], "road.mu"),
    (["--grid", "road.mu"], "KEY=LO:HI:N"),
    (["--grid", "no.such_key=1,2"], "no.such_key"),
    (["--grid", "road.mu=0.3,0.5", "--cases", "{ex}/road-test-map.toml"], "not both"),
    ([], "--grid"),
    (["--grid", "road.mu=0.3", "--scheduler", "mpi"], "scheduler"),
    (["--grid", "road.mu=0.3", "--at", "-1"], "--at"),
])
def test_bad_sweep_options_are_one_line(cli, tmp_path, args, needle):
    args = [a.replace("{ex}", str(EX)) for a in args]
    result = cli("sweep", "straight-accel-dry", *args, "--t-end", "1", "--out", tmp_path / "store", "--no-progress")
    assert_one_line_error(result)
    assert needle in result.err and not (tmp_path / "store").exists()


def test_bad_cases_file_names_the_line(cli, tmp_path):
    bad = tmp_path / "c.csv"
    bad.write_text("road.mu\n0.3\nabc\n")
    result = cli("sweep", "straight-accel-dry", "--cases", bad, "--out", tmp_path / "s", "--no-progress")
    assert_one_line_error(result)
    assert "line 3" in result.err


# ---- bus studies ------------------------------------------------------------------------------------------
def test_a_bus_sweep_reports_every_metric_and_records_a_failed_case(cli, tmp_path):
    store = tmp_path / "store"
    result = cli("sweep", "straight-accel-dry", "--grid", "road.mu=0.8,-0.5,0.4", "--t-end", "1.5", "--at", "1",
                 "--out", store, "--json", "--no-progress", "--workers", "2")
    assert result.code == 0, result.err
    rows = json.loads(result.out)
    assert [r["case"] for r in rows] == [0, 1, 2] and [r["road.mu"] for r in rows] == [0.8, -0.5, 0.4]
    assert [r["status"] for r in rows] == ["ok", "failed", "ok"]
    assert "road.mu" in rows[1]["error"] and rows[1]["band_amplitude_RL"] is None
    for r in (rows[0], rows[2]):
        assert r["band_amplitude_RL"] > 0 and r["zones_RL"] == 0 and r["band_amplitude_FL"] is None
        assert 15 < r["final_speed_kmh"] < 40 and abs(r["power_balance_residual"]) < 1e-3
        assert 0 < r["drive_damping"] < 1 and 1 <= r["drive_frequency_hz"] <= 30
        assert r["damage_per_km_reducer_RL"] > 0 and r["damage_per_km_shaft_RR"] > 0  # issue 28
        assert r["damage_per_km_shaft_FL"] is None  # an undriven wheel
    # the drive-line damping is the number `modes` gives for that case
    modes = json.loads(cli("modes", "straight-accel-dry", "--at", "1", "--set", "road.mu=0.4", "--json").out)
    line = [m for m in modes if m["drive_line"]]
    assert min(m["damping_ratio"] for m in line) == pytest.approx(rows[2]["drive_damping"], rel=1e-9)
    assert read_table(store)[1]["status"] == "failed"


def test_the_store_refuses_another_study_and_an_existing_sweep(cli, tmp_path):
    store = tmp_path / "store"
    args = ["sweep", "straight-accel-dry", "--t-end", "0.5", "--out", store, "--no-progress"]
    assert cli(*args, "--grid", "road.mu=0.5").code == 0
    again = cli(*args, "--grid", "road.mu=0.5")
    assert_one_line_error(again)
    assert "--resume" in again.err
    other = cli(*args, "--grid", "road.mu=0.6", "--resume")
    assert_one_line_error(other)
    assert "another study" in other.err and "cases" in other.err


# ---- executors: the same table whatever runs it -------------------------------------------------------------
@pytest.mark.slow
def test_processes_and_dask_give_the_same_table(tmp_path):
    pytest.importorskip("distributed")
    study = run_file_study(EX / "belt-stribeck.toml", ["model.belt_speed"],
                           [{"model.belt_speed": v} for v in SPEEDS])
    tables = {}
    for name, scheduler, workers in (("1 process", "processes", 1), ("2 processes", "processes", 2),
                                     ("Dask 2 workers", "local", 2), ("Dask 1 worker", "local", 1)):
        tables[name] = without_timing(run_study(study, tmp_path / name.replace(" ", "-"), scheduler=scheduler,
                                                workers=workers))
    first = tables["1 process"]
    assert len(first) == len(SPEEDS) and all(r["status"] == "ok" for r in first)
    for name, table in tables.items():
        assert table == first, name  # bit for bit: every float equal


@pytest.mark.slow
def test_a_bus_study_on_dask_matches_local_processes(tmp_path):
    pytest.importorskip("distributed")
    keys, cases = grid_cases(["road.mu=0.4,0.8"])
    study = bus_study("straight-accel-dry", keys, cases, t_end=1.0)
    local = without_timing(run_study(study, tmp_path / "a", workers=2))
    dask = without_timing(run_study(study, tmp_path / "b", scheduler="local", workers=2))
    assert local == dask and all(r["status"] == "ok" for r in local)


# ---- a store that loses nothing --------------------------------------------------------------------------
@pytest.mark.slow
@pytest.mark.parametrize("n_workers", [1, 2])
def test_killing_a_dask_worker_loses_nothing(tmp_path, n_workers):
    # one worker: the scattered study surely dies with it (its nanny restarts the process), so every case left
    # is cancelled by Dask and must be submitted again; two: the case Dask itself reschedules, and sometimes the same
    distributed = pytest.importorskip("distributed")
    study = run_file_study(slow_belt(tmp_path), ["model.belt_speed"], [{"model.belt_speed": v} for v in SPEEDS])
    reference = without_timing(run_study(study, tmp_path / "reference", workers=2))
    cluster = distributed.LocalCluster(n_workers=n_workers, threads_per_worker=1, processes=True,
                                       dashboard_address=None)
    client = distributed.Client(cluster)
    try:
        killed = {}
        store = tmp_path / "store"

        def kill_one_worker():  # once two cases are stored, SIGKILL the process of a worker that is running one
            deadline = time.monotonic() + 120
            while len(CaseStore(store).done()) < 2 and time.monotonic() < deadline:
                time.sleep(0.05)
            pids = client.run(os.getpid)
            address, pid = sorted(pids.items())[0]
            killed["pid"] = pid
            os.kill(pid, signal.SIGKILL)

        killer = threading.Thread(target=kill_one_worker)
        killer.start()
        rows = run_study(study, store, scheduler=cluster.scheduler_address, workers=n_workers)
        killer.join()
        assert "pid" in killed
        with pytest.raises(ProcessLookupError):
            os.kill(killed["pid"], 0)  # the worker really died
        assert without_timing(rows) == reference
    finally:
        client.close()
        cluster.close()


@pytest.mark.slow
def test_killing_the_whole_sweep_then_resuming_computes_only_the_missing_cases(tmp_path):
    run_file = slow_belt(tmp_path)
    store = tmp_path / "store"
    grid = ["--grid", "model.belt_speed=" + ",".join(map(str, SPEEDS))]
    cmd = [sys.executable, "-m", "tractionosc", "sweep", str(run_file), *grid, "--out", str(store), "--workers", "2",
           "--no-progress"]
    proc = subprocess.Popen(cmd, start_new_session=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    deadline = time.monotonic() + 180
    while len(CaseStore(store).done()) < 3 and time.monotonic() < deadline and proc.poll() is None:
        time.sleep(0.05)
    os.killpg(proc.pid, signal.SIGKILL)  # the sweep and its worker processes, mid-run
    proc.wait()
    before = {p.name: p.stat().st_mtime_ns for p in (store / "cases").glob("case-*.parquet")}
    assert 3 <= len(before) < len(SPEEDS), before
    resumed = subprocess.run(cmd + ["--resume", "--json"], capture_output=True, text=True, timeout=300)
    assert resumed.returncode == 0, resumed.stderr
    after = {p.name: p.stat().st_mtime_ns for p in (store / "cases").glob("case-*.parquet")}
    assert len(after) == len(SPEEDS) and all(after[n] == t for n, t in before.items())  # done cases not redone
    assert not list(store.rglob("*.part"))
    study = run_file_study(run_file, ["model.belt_speed"], [{"model.belt_speed": v} for v in SPEEDS])
    uninterrupted = without_timing(run_study(study, tmp_path / "reference", workers=2))
    assert without_timing(json.loads(resumed.stdout)) == uninterrupted


def _children(pid: int) -> list[int]:
    out = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[1]) == pid:
            out.append(int(stat.parent.name))
    return out


def _running(pid: int) -> bool:
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="workers end with their parent through Linux prctl")
def test_workers_end_when_the_sweep_is_killed(tmp_path):
    """SIGKILL of the sweep's own process (not its group): its workers are gone within seconds (issue 30)."""
    run_file = slow_belt(tmp_path)
    cmd = [sys.executable, "-m", "tractionosc", "sweep", str(run_file), "--grid",
           "model.belt_speed=" + ",".join(map(str, SPEEDS)), "--out", str(tmp_path / "store"), "--workers", "2",
           "--no-progress"]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 120
        while len(_children(proc.pid)) < 2 and time.monotonic() < deadline and proc.poll() is None:
            time.sleep(0.05)
        workers = _children(proc.pid)
        assert len(workers) >= 2, "the sweep started no workers"
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait()
        deadline = time.monotonic() + 10
        alive = workers
        while alive and time.monotonic() < deadline:
            time.sleep(0.1)
            alive = [w for w in alive if _running(w)]
        assert not alive, f"workers {alive} outlived the sweep"
    finally:  # whatever happened, no worker of this test is left (reparented ones included)
        for w in set(_children(proc.pid)) | set(locals().get("workers", [])):
            with contextlib.suppress(ProcessLookupError):
                os.kill(w, signal.SIGKILL)


def test_a_sweep_file_still_writes_one_table(cli, tmp_path):
    result = cli("sweep", EX / "sweep-belt-speed.toml", "--out", tmp_path / "s.nc", "--no-progress", "--json")
    assert result.code == 0, result.err
    assert len(json.loads(result.out)) == 7
    store = cli("sweep", EX / "sweep-belt-speed.toml", "--out", tmp_path / "store", "--no-progress", "--json")
    rows = json.loads(store.out)
    assert [r["model.belt_speed"] for r in rows] == [0.6, 0.9, 1.2, 1.5, 1.8, 2.1, 2.4]
    assert all(r["status"] == "ok" and r["v_ptp"] > 0 for r in rows)


def test_a_table_is_the_export_of_the_store_of_the_same_study(cli, tmp_path):
    """One engine: a run file's study into a store then exported (`tractionosc table`), and the same study
    written straight to a table, give the same table; a bus study writes a table too, on any scheduler."""
    from tractionosc.sweeps import read_summary

    run_file, store, args = _belt_store(cli, tmp_path)
    assert cli(*args).code == 0
    exported = cli("table", store, "--out", tmp_path / "exported.nc", "--json")
    assert exported.code == 0, exported.err
    assert json.loads(exported.out)["cases"] == 3
    straight = cli(*[tmp_path / "straight.parquet" if a == store else a for a in args])
    assert straight.code == 0, straight.err
    a, b = read_summary(tmp_path / "exported.nc"), read_summary(tmp_path / "straight.parquet")
    assert without_timing(a) == without_timing(b)
    assert [r["model.belt_speed"] for r in a] == [0.6, 0.9, 1.2] and all(r["status"] == "ok" for r in a)
    bus = cli("sweep", "straight-accel-dry", "--grid", "road.mu=0.8,-0.5", "--t-end", "1", "--out",
              tmp_path / "bus.nc", "--no-progress", "--workers", "1", "--json")
    assert bus.code == 0, bus.err
    rows = read_summary(tmp_path / "bus.nc")
    assert [r["status"] for r in rows] == ["ok", "failed"] and rows[0]["band_amplitude_RL"] > 0
    assert math.isnan(rows[1]["band_amplitude_RL"]) and "road.mu" in rows[1]["error"]
    import xarray as xr

    with xr.open_dataset(tmp_path / "bus.nc") as ds:
        assert ds.attrs["kind"] == "bus" and ds.attrs["study"] == "straight-accel-dry"


def test_a_table_cannot_be_resumed_and_a_store_must_exist_to_export(cli, tmp_path):
    _, store, args = _belt_store(cli, tmp_path)
    result = cli(*[tmp_path / "t.nc" if a == store else a for a in args], "--resume")
    assert_one_line_error(result)
    assert "--resume" in result.err and not (tmp_path / "t.nc").exists()
    missing = cli("table", tmp_path / "nowhere", "--out", tmp_path / "t.nc")
    assert_one_line_error(missing)
    assert "not a sweep store" in missing.err and not (tmp_path / "t.nc").exists()


def test_a_failing_case_of_a_sweep_file_is_a_row_of_its_table(cli, tmp_path):
    """As in a store: the sweep goes on, the case's row says why, the other runs are saved (``save_runs``)."""
    from tractionosc.sweeps import read_summary

    (tmp_path / "belt.toml").write_text((EX / "belt-stribeck.toml").read_text())
    (tmp_path / "sweep.toml").write_text('base = "belt.toml"\n[[cases]]\n"model.belt_speed" = 1.2\n'
                                         '[[cases]]\n"model.belt_speed" = 1.5\n"run.max_steps" = 3\n'
                                         "[sweep]\nsave_runs = true\nworkers = 1\n")
    result = cli("sweep", tmp_path / "sweep.toml", "--out", tmp_path / "s.nc", "--no-progress")
    assert result.code == 0 and "2 cases (1 failed)" in result.out, result.err
    rows = read_summary(tmp_path / "s.nc")
    assert [r["status"] for r in rows] == ["ok", "failed"]
    assert rows[0]["v_ptp"] > 0 and math.isnan(rows[1]["v_ptp"]) and "raise run.max_steps" in rows[1]["error"]
    assert sorted(p.name for p in (tmp_path / "s").iterdir()) == ["case-0000.nc"]


# ---- design maps ------------------------------------------------------------------------------------------
MAP_SETS = ["--set", "active_damping.enabled=true", "--set", "active_damping.signal=wheel_speed"]


@pytest.mark.slow
def test_the_linear_boundary_and_the_simulated_onset_agree(cli, tmp_path):
    """Active damping fed by the non-collocated wheel speed destabilises a 9–10 Hz drive-line mode as its gain
    grows: the sampled-data loop's ζ crosses zero near 3,300 N·m·s/rad. Cells on either side, simulated: small band
    amplitude and no zone where the mode is well damped, a grown oscillation and zones where ζ < 0."""
    out = tmp_path / "map.nc"
    result = cli("map", "constant-pedal", "--x", "active_damping.gain=1000:8000:4", "--y", "road.mu=0.5,0.8",
                 *MAP_SETS, "--t-end", "8", "--at", "5", "--closed-loop", "--metric", "drive_damping",
                 "--out", out, "--plot", tmp_path / "map.png", "--json")
    assert result.code == 0, result.err
    data = json.loads(result.out)
    assert data["x"] == "active_damping.gain" and data["y"] == "road.mu" and len(data["cells"]) == 8
    import xarray as xr

    with xr.open_dataset(out) as ds:
        damping, amplitude, zones = ds["drive_damping"].values, ds["band_amplitude"].values, ds["zones"].values
    # well damped: quiet; undamped: a grown oscillation; on the boundary (0 <= ζ <= 0.05: the 3,333 cells, ζ ≈ +0.001
    # with the mechanisms of issue 24 on) the road's forced response of a nearly undamped mode, between the two
    stable, unstable = damping > 0.05, damping < 0
    near = ~stable & ~unstable
    assert stable.any() and unstable.any()
    assert (amplitude[stable] < 300).all() and (zones[stable] == 0).all()
    assert (amplitude[unstable] > 1000).all() and (zones[unstable] > 0).all()
    assert (amplitude[near] > amplitude[stable].max()).all() and (amplitude[near] < amplitude[unstable].min()).all()
    for k, cell in enumerate(data["cells"]):  # rows of y, x varying fastest; safe by drive_damping: ζ > 0
        j, i = divmod(k, damping.shape[1])
        assert cell["safe"] == bool(damping[j, i] > 0) and cell["value"] == pytest.approx(damping[j, i])
    assert (tmp_path / "map.png").stat().st_size > 10_000


def test_bad_map_options(cli, tmp_path):
    for args, needle in ((["--x", "road.mu=0.3:0.8:3", "--y", "road.mu=0.1:0.2:2"], "two different keys"),
                         (["--x", "road.mu=0.3:0.8:3", "--y", "drive.shaft_damping=0:300:2", "--metric", "x"],
                          "metric")):
        result = cli("map", "straight-accel-dry", *args, "--out", tmp_path / "m.nc")
        assert_one_line_error(result)
        assert needle in result.err and not (tmp_path / "m.nc").exists()


def test_map_coordinates_in_mixed_units_are_converted_not_stripped():
    """`--x 'vehicle.mass=15 t,19000 kg'` stored [15, 19000] (issue 30); now both in kg."""
    from tractionosc.sweeps.maps import _numeric

    values, unit = _numeric(["15 t", "19000 kg"], "vehicle.mass")
    assert values.tolist() == [15000.0, 19000.0] and unit == "kg"
    values, unit = _numeric(["15 t", "17 t"], "vehicle.mass")
    assert values.tolist() == [15.0, 17.0] and unit == "t"
    values, unit = _numeric([0.4, 0.8], "road.mu")
    assert values.tolist() == [0.4, 0.8]


# ---- schedulers (issue 30, item 3): validated addresses, peers that are not Dask, nothing left behind -----------
@contextlib.contextmanager
def _peer(answer: bytes | None):
    """A loopback server that accepts one connection and sends ``answer`` (None: says nothing), bounded in time."""
    import socket
    import threading

    server = socket.socket()
    server.bind(("127.0.0.1", 0))
    server.listen(4)
    server.settimeout(10)
    stop = threading.Event()

    def serve():
        while not stop.is_set():
            try:
                conn, _ = server.accept()
            except OSError:
                return
            with conn:
                if answer:
                    conn.sendall(answer)
                stop.wait(8)

    thread = threading.Thread(target=serve, daemon=True)
    thread.start()
    try:
        yield f"tcp://127.0.0.1:{server.getsockname()[1]}"
    finally:
        stop.set()
        server.close()
        thread.join(10)


@pytest.mark.parametrize("address", ["tcp://host", "tcp://host:0", "tcp://host:99999", "tcp://:8786",
                                     "tcp://h:8786; rm -rf ~", "tcp://h:8786/path", "tcp://h :8786", "udp://h:1"])
def test_a_scheduler_address_is_validated(address):
    from tractionosc.errors import UserInputError
    from tractionosc.sweeps.executors import check_scheduler

    with pytest.raises(UserInputError):
        check_scheduler(address)


@pytest.mark.parametrize("answer,needle", [(None, "did not answer"),
                                           (b"HTTP/1.1 400 Bad Request\r\nContent-Length: 0\r\n\r\n", "not as a Dask"),
                                           (b"\x08\x00\x00\x00\x00\x00\x00\x00garbage!", "not as a Dask")],
                         ids=["silent", "http", "garbage"])
def test_a_peer_that_is_not_a_dask_scheduler_is_a_clean_error_and_leaves_no_store(cli, tmp_path, answer, needle):
    with _peer(answer) as address:
        start = time.monotonic()
        result = cli("sweep", "straight-accel-dry", "--grid", "road.mu=0.5,0.8", "--t-end", "0.5", "--out",
                     tmp_path / "store", "--scheduler", address, "--no-progress")
        assert time.monotonic() - start < 8
    assert_one_line_error(result)
    assert needle in result.err
    assert list(tmp_path.iterdir()) == []


def test_a_real_dask_scheduler_passes_the_probe():
    distributed = pytest.importorskip("distributed")
    from tractionosc.sweeps.executors import probe_scheduler

    with distributed.LocalCluster(n_workers=0, processes=False, protocol="tcp", host="127.0.0.1",
                                  dashboard_address=None) as cluster:
        assert cluster.scheduler_address.startswith("tcp://127.0.0.1:")
        probe_scheduler(cluster.scheduler_address)


# ---- stores that cannot mix or lose (issue 30, item 2) ---------------------------------------------------------
def _belt_store(cli, tmp_path, *extra):
    run_file = tmp_path / "belt.toml"
    if not run_file.exists():
        run_file.write_text((EX / "belt-stribeck.toml").read_text())
    store = tmp_path / "store"
    args = ["sweep", run_file, "--grid", "model.belt_speed=0.6,0.9,1.2", "--t-end", "5", "--out", store,
            "--no-progress", "--workers", "1", *extra]
    return run_file, store, args


def test_resume_refuses_a_study_whose_inputs_changed_naming_them(cli, tmp_path):
    run_file, store, args = _belt_store(cli, tmp_path)
    assert cli(*args).code == 0
    run_file.write_text(run_file.read_text().replace("t_end = 200.0", "t_end = 201.0"))
    result = cli(*args, "--resume")
    assert_one_line_error(result)
    assert "run file changed" in result.err


def test_resume_of_a_bus_study_refuses_an_edited_parameter_file(cli, tmp_path):
    params = tmp_path / "p.toml"
    params.write_text('base = "ebus-18t"\n[drive]\ngear_efficiency = 0.96\n')
    args = ["sweep", "straight-accel-dry", "--grid", "drive.shaft_damping=300", "--t-end", "0.5", "--out",
            tmp_path / "store", "--params", params, "--no-progress"]
    assert cli(*args).code == 0
    params.write_text('base = "ebus-18t"\n[drive]\ngear_efficiency = 0.95\n')
    result = cli(*args, "--resume")
    assert_one_line_error(result)
    assert "parameters changed" in result.err


def test_damaged_case_files_are_recomputed_and_foreign_ones_refused(cli, tmp_path):
    run_file, store, args = _belt_store(cli, tmp_path)
    reference = without_timing(json.loads(cli(*args, "--json").out))
    cases = store / "cases"
    (cases / "case-000001.parquet").write_bytes((cases / "case-000001.parquet").read_bytes()[:40])  # truncated
    (cases / "case-000002.parquet").write_bytes(b"")  # empty
    (cases / "notes.txt").write_text("a stray file")
    (cases / "case-abc.parquet").write_text("not a case name")
    resumed = cli(*args, "--resume", "--json")
    assert resumed.code == 0, resumed.err
    assert without_timing(json.loads(resumed.out)) == reference
    # a case file that is another case's row, and one beyond the study: refused by name, nothing recomputed
    (cases / "case-000002.parquet").write_bytes((cases / "case-000000.parquet").read_bytes())
    result = cli(*args, "--resume")
    assert_one_line_error(result)
    assert "case-000002.parquet" in result.err and "another case" in result.err
    (cases / "case-000002.parquet").unlink()
    (cases / "case-000009.parquet").write_bytes((cases / "case-000000.parquet").read_bytes())
    result = cli(*args, "--resume")
    assert_one_line_error(result)
    assert "beyond the study" in result.err


@pytest.mark.parametrize("content", ["[]", "null", b"\xff\xfe\x00", "{", "@fifo", "@devzero"],
                         ids=["list", "null", "not-utf8", "truncated", "fifo", "dev-zero"])
def test_a_damaged_study_file_is_one_clear_error(cli, tmp_path, content):
    run_file, store, args = _belt_store(cli, tmp_path)
    assert cli(*args).code == 0
    manifest = store / "study.json"
    manifest.unlink()
    if content == "@fifo":
        os.mkfifo(manifest)
    elif content == "@devzero":
        manifest.symlink_to("/dev/zero")
    elif isinstance(content, bytes):
        manifest.write_bytes(content)
    else:
        manifest.write_text(content)
    with time_limit(20):
        result = cli(*args, "--resume")
    assert_one_line_error(result)


def test_cases_folder_that_is_a_file_or_missing(cli, tmp_path):
    run_file, store, args = _belt_store(cli, tmp_path)
    reference = without_timing(json.loads(cli(*args, "--json").out))
    import shutil

    shutil.rmtree(store / "cases")
    resumed = cli(*args, "--resume", "--json")  # nothing stored: every case computed again
    assert resumed.code == 0 and without_timing(json.loads(resumed.out)) == reference
    shutil.rmtree(store / "cases")
    (store / "cases").write_text("a file")
    assert_one_line_error(cli(*args, "--resume"))

