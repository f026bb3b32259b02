"""Sweep benchmark: cases per second with 1 and 2 workers, the cost per case, and the store candidates.

1. A bus study (``straight-accel-dry``, its full 20 s, 32 cases over road friction) into a fresh store, on
   local processes with 1 and 2 workers and on a running Dask ``LocalCluster`` of 2 workers (its start-up
   timed apart): wall time, cases per second, speed-up (target ≥ 1.8× with 2 workers), and the cost per case
   (simulation + linearisation + metric). Medians of ``--repeat`` runs (default 3) after a warm-up that fills
   the compiled-code cache.
2. Store candidates for per-case results, 400 rows of 24 columns: one Parquet file per case (pyarrow, the
   store), against one Zarr v3 group with one chunk per case (region writes of each column), both written
   one case at a time as cases finish; then the failure mode that rules out shared chunks: two processes
   writing different rows of the same Zarr chunk concurrently, counting the rows lost.
   The same with the compute-bound Stribeck belt oscillator (16 cases × 30,000 s), through the same path.
3. The estimate of a 10,000-case map on a 64-core Dask cluster from the measured cost per case.

Run: ``python benchmarks/sweeps.py`` (needs ``pip install -e '.[dist,io]'`` and ``zarr`` for part 2).
"""

from __future__ import annotations

import argparse
import multiprocessing as mp
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np

from tractionosc.sweeps import bus_study, run_study
from tractionosc.sweeps.cases import grid_cases
from tractionosc.sweeps.study import evaluate_case


def timed(fn) -> float:
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0


REPEAT = 3


def median_of(make, repeat: int | None = None) -> float:
    """The median wall time of ``make(k)()`` over ``repeat`` runs (each its own fresh store)."""
    return statistics.median(timed(make(k)) for k in range(repeat or REPEAT))


def scaling(cases: int, t_end: float | None) -> dict[str, float]:
    from distributed import Client, LocalCluster

    keys, grid = grid_cases([f"road.mu=0.3:0.9:{cases}"])
    study = bus_study("straight-accel-dry", keys, grid, t_end=t_end)
    evaluate_case(study, 0)  # warm the compiled-code cache
    tmp = Path(tempfile.mkdtemp())
    out = {}
    for name, workers in (("1 process", 1), ("2 processes", 2)):
        out[name] = median_of(lambda k: lambda: run_study(study, tmp / f"{name.replace(' ', '_')}-{k}",
                                                          workers=workers))
    t0 = time.perf_counter()
    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
    client = Client(cluster)
    client.run(lambda: evaluate_case(study, 0))  # each worker loads the compiled code once
    out["dask_startup"] = time.perf_counter() - t0
    try:
        out["Dask LocalCluster, 2 workers"] = median_of(lambda k: lambda: run_study(
            study, tmp / f"dask-{k}", scheduler=cluster.scheduler_address, workers=2))
    finally:
        client.close()
        cluster.close()
    out["case"] = statistics.median(evaluate_case(study, i)["wall_seconds"] for i in range(min(5, cases)))
    return out


def belt_scaling(cases: int = 16, t_end: float = 30000.0) -> tuple[float, float]:
    """The compute-bound case: the Stribeck belt oscillator over belt speed (the engine benchmark's sweep), through
    the same study and store path."""
    from tractionosc.sweeps import run_file_study

    root = Path(__file__).resolve().parents[1] / "examples"
    study = run_file_study(root / "belt-stribeck.toml", ["model.belt_speed", "run.sample_rate"],
                           [{"model.belt_speed": float(v), "run.sample_rate": 10.0}
                            for v in np.linspace(1.05, 1.95, cases)], t_end=t_end)
    evaluate_case(study, 0)
    tmp = Path(tempfile.mkdtemp())
    return (median_of(lambda k: lambda: run_study(study, tmp / f"one-{k}", workers=1)),
            median_of(lambda k: lambda: run_study(study, tmp / f"two-{k}", workers=2)))


def store_candidates(rows: int = 400, columns: int = 24) -> dict[str, float]:
    from tractionosc.sweeps.store import CaseStore

    rng = np.random.default_rng(0)
    data = rng.normal(size=(rows, columns))
    names = [f"metric_{k}" for k in range(columns)]
    tmp = Path(tempfile.mkdtemp())
    store = CaseStore(tmp / "parquet")
    store.open({"bench": 1}, resume=False)
    t_parquet = timed(lambda: [store.write({"case": i, "status": "ok", "error": "",
                                            **dict(zip(names, map(float, data[i])))}) for i in range(rows)])
    out = {"parquet_write_ms": 1e3 * t_parquet / rows}
    try:
        import zarr
    except ImportError:
        return out
    group = zarr.open_group(str(tmp / "zarr"), mode="w")
    arrays = [group.create_array(n, shape=(rows,), chunks=(1,), dtype="f8") for n in names]

    def write_zarr():
        for i in range(rows):
            for a, v in zip(arrays, data[i]):
                a[i] = v

    out["zarr_write_ms"] = 1e3 * timed(write_zarr) / rows
    out["zarr_files"] = sum(1 for _ in (tmp / "zarr").rglob("*") if _.is_file())
    out["parquet_files"] = sum(1 for _ in (tmp / "parquet").rglob("*.parquet"))
    out["shared_chunk_lost"] = shared_chunk_race(tmp / "race")
    return out


def _race_writer(path: str, rows: range) -> None:
    import zarr

    a = zarr.open_array(path, mode="r+")
    for i in rows:
        a[i] = float(i + 1)


def shared_chunk_race(path: Path, rows: int = 2000) -> int:
    """Two processes write alternate rows of one array stored in chunks of 100 rows; rows left at 0 are lost."""
    import zarr

    zarr.open_array(str(path), mode="w", shape=(rows,), chunks=(100,), dtype="f8", fill_value=0.0)
    ctx = mp.get_context("spawn")
    procs = [ctx.Process(target=_race_writer, args=(str(path), range(k, rows, 2))) for k in (0, 1)]
    for p in procs:
        p.start()
    for p in procs:
        p.join()
    return int(np.sum(zarr.open_array(str(path), mode="r")[:] == 0.0))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", type=int, default=32)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--t-end", type=float, default=None, help="end of every run (default: the scenario's 20 s)")
    args = ap.parse_args()
    global REPEAT
    REPEAT = args.repeat
    s = scaling(args.cases, args.t_end)
    for name in ("1 process", "2 processes", "Dask LocalCluster, 2 workers"):
        print(f"{name:30s} {args.cases} cases in {s[name]:6.2f} s: {args.cases / s[name]:5.2f} cases/s")
    print(f"Dask LocalCluster start-up (2 workers, compiled code loaded): {s['dask_startup']:.1f} s")
    print(f"cost per case (straight-accel-dry, {args.t_end or 20:g} s simulated, warm): {s['case']:.2f} s")
    b1, b2 = belt_scaling()
    print(f"belt oscillator (compute-bound), 16 cases × 30,000 s: 1 process {b1:.2f} s, 2 processes {b2:.2f} s: "
          f"{b1 / b2:.2f}x")
    st = store_candidates()
    print(f"store: Parquet file per case {st['parquet_write_ms']:.2f} ms/case ({st.get('parquet_files')} files); "
          f"Zarr chunk per case {st.get('zarr_write_ms', float('nan')):.2f} ms/case ({st.get('zarr_files')} files); "
          f"two writers into shared Zarr chunks lost {st.get('shared_chunk_lost')} of 2000 rows")
    per_case = s["case"]
    print(f"10,000-case map on 64 Dask workers: {10_000 * per_case / 64 / 60:.1f} min of computing "
          f"(10,000 × {per_case:.2f} s / 64), plus the cluster's start-up and ~1 ms a case for its store file")
    print(f"speed-up with 2 processes: {s['1 process'] / s['2 processes']:.2f}x (target 1.8x); "
          f"Dask 2 workers: {s['1 process'] / s['Dask LocalCluster, 2 workers']:.2f}x")


if __name__ == "__main__":
    main()
