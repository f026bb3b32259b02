"""Running a study: into its store (only the missing cases, each stored the moment it finishes), or into one
table file; a sweep file's plan is a study like any other (:func:`run_sweep`)."""

from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

from .executors import check_scheduler, probe_scheduler, run_cases
from .store import CaseStore, read_table
from .study import Study


@dataclass
class Progress:
    """What the progress bar shows: cases done (of them failed) out of total, and the time left."""

    done: int
    failed: int
    total: int
    seconds_left: float


def run_study(study: Study, store: str | Path, *, scheduler: str = "processes", workers: int = 2,
              resume: bool = False, progress: Callable[[Progress], None] | None = None) -> list[dict[str, Any]]:
    """Compute the cases of ``study`` missing from ``store`` on ``scheduler``; return every row, ordered by case.

    Time left is the mean time per case computed in this run times the cases left (cases resumed from the
    store do not count)."""
    _check(workers, scheduler)
    cases = CaseStore(store)
    done = cases.open(study.manifest(), resume=resume)
    todo = [i for i in range(len(study.cases)) if i not in done]
    failed = sum(1 for r in read_table(store) if r.get("status") == "failed") if done else 0
    _drive(study, todo, scheduler, workers, progress, len(done), failed, cases.write)
    return complete_rows(read_table(store))


def run_to_table(study: Study, out: str | Path, *, scheduler: str = "processes", workers: int = 2,
                 progress: Callable[[Progress], None] | None = None,
                 attrs: dict[str, Any] | None = None) -> list[dict[str, Any]]:
    """Compute every case of ``study`` and write its table to ``out`` (.nc or .parquet, :mod:`.table`) once all
    have run; return the rows. The cases run as into a store, on the same executors; only the table is kept (a
    sweep killed before its end leaves nothing: a store folder is what keeps finished cases), and no Parquet
    library is needed for a netCDF table."""
    from .table import check_table_path, study_attrs, write_table

    check_table_path(out)
    _check(workers, scheduler)
    rows: list[dict[str, Any]] = []
    _drive(study, list(range(len(study.cases))), scheduler, workers, progress, 0, 0, rows.append)
    rows.sort(key=lambda r: r["case"])
    write_table(rows, study.keys, out, {**study_attrs(study.manifest()), **dict(attrs or {})})
    return complete_rows(rows)


def run_sweep(plan, out: str | Path, *, workers: int | None = None, scheduler: str = "processes",
              progress: Callable[[int, int], None] | None = None) -> Path:
    """A sweep file's plan (:func:`.sweep_file.load_sweep`) run as its study on ``scheduler``, its table written
    to ``out`` (every run also written beside it, ``OUT/case-NNNN.nc``, if the plan says ``save_runs``: on this
    machine's workers); ``progress(done, total)``."""
    from .. import checks
    from .study import sweep_file_study
    from .table import check_table_path

    checks.count(workers, "--workers")
    out = check_table_path(out)
    runs_dir = out.with_suffix("") if plan.save_runs else None
    created = runs_dir is not None and not runs_dir.exists()
    if runs_dir is not None:
        runs_dir.mkdir(parents=True, exist_ok=True)
    study = dataclasses.replace(sweep_file_study(plan), runs_dir=str(runs_dir) if runs_dir else None)
    n = max(1, min(workers or plan.workers, len(plan.cases)))
    try:
        update = (lambda p: progress(p.done, p.total)) if progress else None
        run_to_table(study, out, scheduler=scheduler, workers=n, progress=update,
                     attrs={"sweep": plan.source, "base": plan.base_path})
    except BaseException:
        # a failed sweep leaves no trace of its own but whole runs (each written atomically)
        if created and not any(runs_dir.iterdir()):
            runs_dir.rmdir()
        raise
    return out


def _check(workers: int, scheduler: str) -> None:
    from .. import checks

    checks.count(workers, "--workers")
    check_scheduler(scheduler)
    if scheduler.startswith("tcp://"):
        probe_scheduler(scheduler)  # before the store exists: a failed connection leaves nothing behind


def _drive(study: Study, todo: list[int], scheduler: str, workers: int, progress, done: int, failed: int,
           keep: Callable[[dict[str, Any]], Any]) -> None:
    """Run ``todo`` on ``scheduler``, each row handed to ``keep`` as it finishes, the progress reported."""
    start, finished = time.perf_counter(), 0
    if progress:
        progress(Progress(done, failed, len(study.cases), math.nan))
    for _, row in run_cases(study, todo, scheduler=scheduler, workers=workers):
        keep(row)
        finished += 1
        failed += row.get("status") == "failed"
        if progress:
            per_case = (time.perf_counter() - start) / finished
            progress(Progress(done + finished, failed, len(study.cases), per_case * (len(todo) - finished)))


def complete_rows(rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Rows with every column of the table: None where a value does not exist (a failed case's metrics, the
    drive-line damping of a run without a drive-line mode), so that the rows are JSON."""
    columns = list(dict.fromkeys(k for r in rows for k in r))

    def clean(v: Any) -> Any:
        return None if isinstance(v, float) and not math.isfinite(v) else v

    return [{k: clean(r.get(k)) for k in columns} for r in rows]
