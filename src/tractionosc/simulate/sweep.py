"""Parameter sweeps on one machine: a grid or a list of variations of a run file, in parallel.

A sweep file::

    base = "belt-stribeck.toml"          # the run file varied (path relative to this file)
    [grid]                               # cartesian product of the listed values ...
    "model.belt_speed" = [0.8, 1.2, 1.6]
    "friction.V22" = ["1.6 m/s", 1.9]
    # ... or a list of cases:  [[cases]]  "model.belt_speed" = 1.0  ...
    [sweep]
    workers = 2                          # processes (default: all cores)
    save_runs = false                    # also write every run as <out>/case-NNNN.nc
    settle = 0.5                         # fraction of the run ignored by the summary statistics

Every case is the base file with the given keys replaced, validated like a run file (errors name
the sweep file, the case and the key). Results are deterministic whatever the number of workers:
each case is an independent run and the table is ordered by case number. The summary table has
one row per case with the varied values and, per state, the mean, peak-to-peak and min/max over
the settled part, plus solver statistics; it is written as netCDF (or Parquet, with the ``io``
extra, when the file name ends in ``.parquet``).
"""

from __future__ import annotations

import copy
import itertools
import math
import multiprocessing as mp
import os
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Mapping

import numpy as np

from ..errors import UserInputError
from ..io_utils import atomic_path
from ..params.loader import read_toml
from .config import SimulationConfig, build_simulation
from .engine import run
from .results import to_dataset, write_netcdf

SWEEP_KEYS = {"base", "grid", "cases", "sweep"}
#: Cases in one sweep: each is validated (its model built) before any runs, so the count is bounded.
MAX_CASES = 10_000
OPTION_KEYS = {"workers", "save_runs", "settle"}


@dataclass(frozen=True)
class SweepPlan:
    source: str
    base: dict[str, Any]
    base_path: str
    cases: list[dict[str, Any]]
    workers: int
    save_runs: bool
    settle: float


def load_sweep(path: str | Path) -> SweepPlan:
    """A sweep file's plan: its base run file and cases, every case validated before any work."""
    source = str(path)
    data = read_toml(path)
    unknown = sorted(set(data) - SWEEP_KEYS)
    if unknown:
        raise UserInputError(f"unknown key(s) {', '.join(unknown)}", source=source, allowed=", ".join(sorted(SWEEP_KEYS)))
    if "base" not in data or not isinstance(data["base"], str):
        raise UserInputError("missing key 'base' (the run file to vary)", source=source, field="base")
    base_path = Path(path).parent / data["base"]
    base = read_toml(base_path)
    if ("grid" in data) == ("cases" in data):
        raise UserInputError("give exactly one of [grid] or [[cases]]", source=source)
    if "grid" in data:
        grid = data["grid"]
        if not isinstance(grid, dict) or not grid:
            raise UserInputError("must be a table of key = [values]", source=source, field="grid")
        for key, values in grid.items():
            if not isinstance(values, list) or not values:
                raise UserInputError("must be a non-empty list of values", source=source, field=f"grid.{key}")
        keys = list(grid)
        total = math.prod(len(grid[k]) for k in keys)
        if total > MAX_CASES:  # counted before the product is built (7e8 combinations were 3.8 GB of dicts)
            raise UserInputError(f"{total:,} cases", source=source,
                                 allowed=f"at most {MAX_CASES:,} cases in one sweep (split it into several)")
        cases = [dict(zip(keys, combo)) for combo in itertools.product(*(grid[k] for k in keys))]
    else:
        cases = data["cases"]
        if not isinstance(cases, list) or not all(isinstance(c, dict) for c in cases) or not cases:
            raise UserInputError("must be a list of tables ([[cases]])", source=source, field="cases")
    if len(cases) > MAX_CASES:
        raise UserInputError(f"{len(cases):,} cases", source=source,
                             allowed=f"at most {MAX_CASES:,} cases in one sweep (split it into several)")
    options = data.get("sweep", {})
    unknown = sorted(set(options) - OPTION_KEYS)
    if unknown:
        raise UserInputError(f"unknown key(s) {', '.join(unknown)}", source=source, field="sweep",
                             allowed=", ".join(sorted(OPTION_KEYS)))
    workers = options.get("workers", os.cpu_count() or 1)
    if not isinstance(workers, int) or isinstance(workers, bool) or workers < 1:
        raise UserInputError(f"workers must be an integer >= 1, got {workers!r}", source=source, field="sweep.workers")
    settle = options.get("settle", 0.5)
    if not isinstance(settle, (int, float)) or not 0 <= settle < 1:
        raise UserInputError(f"settle must be in [0, 1), got {settle!r}", source=source, field="sweep.settle")
    save = options.get("save_runs", False)
    if not isinstance(save, bool):
        raise UserInputError("must be true or false", source=source, field="sweep.save_runs")
    plan = SweepPlan(source, base, str(base_path), [dict(c) for c in cases], workers, save, float(settle))
    for i, case in enumerate(plan.cases):  # validate every case now, before any work starts
        case_config(plan, i)
    return plan


def apply_case(base: dict[str, Any], case: Mapping[str, Any], source: str, index: int) -> dict[str, Any]:
    """A copy of the run file ``base`` with case ``index``'s ``SECTION.KEY`` values put in (errors name ``source``)."""
    data = copy.deepcopy(base)
    for key, value in case.items():
        parts = key.split(".")
        if len(parts) < 2 or parts[0] not in ("model", "friction", "brake", "initial", "run"):
            raise UserInputError(f"case {index}: key {key!r} is not SECTION.KEY", source=source,
                                 allowed="model.*, friction.*, brake.*, initial.*, run.*")
        node = data
        for part in parts[:-1]:
            node = node.setdefault(part, {})
            if not isinstance(node, dict):
                raise UserInputError(f"case {index}: {key!r} does not name a value", source=source)
        node[parts[-1]] = value
    return data


def case_config(plan: SweepPlan, index: int) -> SimulationConfig:
    """The run of case ``index``: the base run file with the case's values."""
    data = apply_case(plan.base, plan.cases[index], plan.source, index)
    try:
        return build_simulation(data, source=plan.base_path)
    except UserInputError as exc:
        raise UserInputError(f"case {index} ({_label(plan.cases[index])}): {exc.message}", source=plan.source,
                             field=exc.field, allowed=exc.allowed) from None


def _label(case: Mapping[str, Any]) -> str:
    return ", ".join(f"{k} = {v}" for k, v in case.items())


_PLAN: SweepPlan | None = None
_OUT: Path | None = None
_MODELS: dict[str, Any] = {}  # structure → the first model built with it (its compiled variants are reused)


def _structure_key(model) -> str:
    """Cases that only change parameter values share this key (the equations, with parameters as symbols)."""
    contact = model.contact
    return repr((model.name, model.state_names, model.parameter_names, str(model.rhs),
                 str(contact) if contact is not None else "", str([o.expr for o in model.outputs])))


def settled_statistics(cfg: SimulationConfig, settle: float, runs_dir: Path | None = None, name: str = "",
                       label: str = "") -> dict[str, Any]:
    """Run ``cfg`` and summarise it: per state the mean, peak to peak, min and max over the part after ``settle``
    of the run, and the solver's counts (the run written to ``runs_dir/name.nc``, its scenario attribute
    ``label``, if given). Cases that only change parameter values reuse the first compiled model of their
    structure."""
    start = time.perf_counter()
    model = _MODELS.setdefault(_structure_key(cfg.model), cfg.model)
    p = cfg.model.parameter_vector()
    y0 = cfg.model.initial_vector(cfg.initial)
    n, t, y, record, stuck = run(model, y0, p, cfg.settings)
    t, y = t[:n], y[:n]
    settled = t >= settle * cfg.settings.t_end
    row: dict[str, Any] = {}
    for i, state in enumerate(cfg.model.state_names):
        seg = y[settled, i]
        row[f"{state}_mean"] = float(seg.mean()) if seg.size else math.nan
        row[f"{state}_ptp"] = float(np.ptp(seg)) if seg.size else math.nan
        row[f"{state}_min"] = float(seg.min()) if seg.size else math.nan
        row[f"{state}_max"] = float(seg.max()) if seg.size else math.nan
    row.update({"n_steps": int(record.stats[1]), "n_switches": len(record.switches),
                "stuck_fraction": float(stuck[:n].mean()) if stuck is not None else 0.0,
                "t_final": float(record.t_final), "wall_seconds": time.perf_counter() - start})
    if runs_dir is not None:
        ds = to_dataset(model, p, t, y, stuck[:n] if stuck is not None else None, record, cfg.settings,
                        scenario=label)
        write_netcdf(ds, runs_dir / f"{name}.nc")
    return row


def _run_case(index: int) -> dict[str, Any]:
    assert _PLAN is not None
    plan = _PLAN
    cfg = case_config(plan, index)
    runs = _OUT if plan.save_runs else None
    return {"case": index, **settled_statistics(cfg, plan.settle, runs, f"case-{index:04d}",
                                                f"{plan.source} case {index}")}


def _init_worker(plan: SweepPlan, out: Path | None) -> None:
    global _PLAN, _OUT
    _PLAN, _OUT = plan, out


def run_sweep(plan: SweepPlan, out: str | Path, *, workers: int | None = None,
              progress: Callable[[int, int], None] | None = None) -> Path:
    """Run every case and write the summary table to ``out`` (runs beside it if ``save_runs``)."""
    from .. import checks

    checks.count(workers, "--workers")
    out = Path(out)
    if out.suffix.lower() not in (".nc", ".parquet"):
        raise UserInputError(f"summary must end in .nc or .parquet, got {out.name!r}", field="--out")
    runs_dir = out.with_suffix("") if plan.save_runs else None
    created = runs_dir is not None and not runs_dir.exists()
    if runs_dir is not None:
        runs_dir.mkdir(parents=True, exist_ok=True)
    try:
        return _run_all(plan, out, runs_dir, workers, progress)
    except BaseException:
        # a failed sweep leaves no trace of its own but whole runs (each written atomically)
        if created and not any(runs_dir.iterdir()):
            runs_dir.rmdir()
        raise


def _run_all(plan: SweepPlan, out: Path, runs_dir: Path | None, workers: int | None, progress) -> Path:
    n_workers = max(1, min(workers or plan.workers, len(plan.cases)))
    # build and compile once in this process: forked workers inherit the compiled model
    warm = case_config(plan, 0)
    model = _MODELS.setdefault(_structure_key(warm.model), warm.model)
    model.compile("smooth")
    if model.has_stiction and warm.settings.stick_slip == "exact":
        model.compile("slip")
        model.compile("stuck")
    _init_worker(plan, runs_dir)
    rows: list[dict[str, Any] | None] = [None] * len(plan.cases)
    done = 0
    if n_workers == 1:
        for i in range(len(plan.cases)):
            rows[i] = _run_case(i)
            done += 1
            if progress:
                progress(done, len(plan.cases))
    else:
        ctx = mp.get_context("fork") if "fork" in mp.get_all_start_methods() else mp.get_context()
        with ProcessPoolExecutor(max_workers=n_workers, mp_context=ctx, initializer=_init_worker,
                                 initargs=(plan, runs_dir)) as pool:
            for row in pool.map(_run_case, range(len(plan.cases)), chunksize=1):
                rows[row["case"]] = row
                done += 1
                if progress:
                    progress(done, len(plan.cases))
    return write_summary(plan, [r for r in rows if r is not None], out)


def write_summary(plan: SweepPlan, rows: list[dict[str, Any]], out: Path) -> Path:
    """The sweep's summary table (one row a case), written atomically as netCDF or Parquet."""
    import xarray as xr

    keys = list(dict.fromkeys(k for c in plan.cases for k in c))
    data: dict[str, Any] = {}
    for key in keys:
        values = [c.get(key, "") for c in plan.cases]
        if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values):
            data[key] = ("case", np.array(values, dtype=float))
        else:
            data[key] = ("case", np.array([str(v) for v in values]))
    for col in rows[0]:
        if col == "case":
            continue
        data[col] = ("case", np.array([r[col] for r in rows]))
    ds = xr.Dataset(data, coords={"case": np.arange(len(rows))},
                    attrs={"sweep": plan.source, "base": plan.base_path, "settle_fraction": plan.settle})
    if out.suffix.lower() == ".parquet":
        try:
            import pyarrow  # noqa: F401
        except ImportError:
            raise UserInputError("Parquet output needs the io extra (pip install 'tractionosc[io]')",
                                 field="--out") from None
        with atomic_path(out) as tmp:
            ds.to_dataframe().to_parquet(tmp)
        return out
    return write_netcdf(ds, out)


def read_summary(path: str | Path) -> list[dict[str, Any]]:
    """The summary table as a list of row dicts (JSON-friendly)."""
    path = Path(path)
    if path.suffix.lower() == ".parquet":
        import pandas as pd

        frame = pd.read_parquet(path).reset_index()
    else:
        import xarray as xr

        with xr.open_dataset(path) as ds:
            frame = ds.to_dataframe().reset_index()
    return [{k: (v.item() if hasattr(v, "item") else v) for k, v in row.items()} for row in frame.to_dict(orient="records")]
