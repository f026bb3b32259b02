"""Sweep files: a grid or a list of variations of a run file, read as a study (:mod:`.study`).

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
the sweep file, the case and the key). A sweep is a study like any other (:func:`.study.sweep_file_study`): its cases
run on the study's executors into a store, and its summary table — one row per case with the varied values
and, per state, the mean, peak-to-peak and min/max over the settled part, plus solver statistics
(:func:`tractionosc.simulate.statistics.settled_statistics`) — is an export of that store as netCDF or Parquet
(:func:`tractionosc.sweeps.table.export_table`). Results are deterministic whatever the number of workers.
"""

from __future__ import annotations

import copy
import itertools
import math
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping

from ..errors import UserInputError
from ..params.loader import read_toml
from ..simulate.config import SimulationConfig, build_simulation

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
