"""Every §6.1 scenario on the twin, as the report's bus section gives it: the runs with their oscillation metric,
the metric's zones beside the onset detector's on the same runs, the paper's §6.2 claims on the default and the
calibrated preset, every claim over eight road profiles with the nature of every zone, and the PSDs of
``straight-accel-dry`` (the paper's Fig. 17)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

from .detector_checks import ZonePair, bus_metric_against_detector
from .paper import Claim, claims, run_all, seed_study, welch_curves
from ..runs.twin_run import Run

#: The default preset calibrated to the paper's reported measurements, shown beside it in the §6.2 table.
CALIBRATED = "ebus-18t-calibrated"
#: The run whose PSDs and modal table the report gives.
SPECTRA_SCENARIO = "straight-accel-dry"


@dataclass(frozen=True)
class BusStudy:
    runs: dict[str, Run]
    detector: dict[str, list[ZonePair]]  #: per scenario: metric zone beside detector zone
    claims: list[Claim]
    calibrated: str  #: the calibrated preset's name
    calibrated_claims: list[Claim]
    seed_rows: list[dict]  #: :func:`.paper.seed_study`
    spectra: list | None  #: :func:`.paper.welch_curves` of :data:`SPECTRA_SCENARIO` (None if not run)


def bus_study(ids=None, progress: Callable[[str], None] | None = None) -> BusStudy:
    """Every scenario (or ``ids``); ``progress(id)`` after each of the default preset's runs."""
    runs = run_all(ids, progress=progress)
    return BusStudy(runs=runs, detector={sid: bus_metric_against_detector(sid, run=run) for sid, run in runs.items()},
                    claims=claims(runs), calibrated=CALIBRATED,
                    calibrated_claims=claims(run_all(ids, preset=CALIBRATED)), seed_rows=seed_study(ids=ids),
                    spectra=welch_curves(runs[SPECTRA_SCENARIO]) if SPECTRA_SCENARIO in runs else None)
