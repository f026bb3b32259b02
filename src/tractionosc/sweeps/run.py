"""Running a study into its store: only the missing cases, each stored the moment it finishes."""

from __future__ import annotations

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
    from .. import checks

    checks.count(workers, "--workers")
    check_scheduler(scheduler)
    if scheduler.startswith("tcp://"):
        probe_scheduler(scheduler)  # before the store exists: a failed connection leaves nothing behind
    cases = CaseStore(store)
    done = cases.open(study.manifest(), resume=resume)
    todo = [i for i in range(len(study.cases)) if i not in done]
    failed = sum(1 for r in read_table(store) if r.get("status") == "failed") if done else 0
    start, finished = time.perf_counter(), 0
    if progress:
        progress(Progress(len(done), failed, len(study.cases), math.nan))
    for _, row in run_cases(study, todo, scheduler=scheduler, workers=workers):
        cases.write(row)
        finished += 1
        failed += row.get("status") == "failed"
        if progress:
            per_case = (time.perf_counter() - start) / finished
            progress(Progress(len(done) + finished, failed, len(study.cases), per_case * (len(todo) - finished)))
    return complete_rows(read_table(store))


def complete_rows(rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Rows with every column of the table: None where a value does not exist (a failed case's metrics, the
    drive-line damping of a run without a drive-line mode), so that the rows are JSON."""
    columns = list(dict.fromkeys(k for r in rows for k in r))

    def clean(v: Any) -> Any:
        return None if isinstance(v, float) and not math.isfinite(v) else v

    return [{k: clean(r.get(k)) for k in columns} for r in rows]
