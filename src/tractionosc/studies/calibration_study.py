"""The report's calibrations (issue 12): the twin fitted to a road test made by the twin itself with hidden values
(:mod:`tractionosc.bus.road_test`; the spectral shapes before and after), and the paper's bus calibrated to the
paper's reported measurements — each target on the prior and on the calibrated preset, and what changed."""

from __future__ import annotations

import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any

#: The road test's free parameters.
FREE = ("drive.shaft_stiffness", "tire.longitudinal_stiffness", "brake.front_max_torque")


@dataclass(frozen=True)
class RoadTestFit:
    fit: Any  #: :class:`tractionosc.studies.calibrate.Fit`
    hidden: dict[str, float]  #: the values the road test was made with
    target: Any  #: :class:`tractionosc.studies.calibrate.Target` of the recording
    before: dict[str, Any]  #: the twin's shapes at the starting values, per channel
    after: dict[str, Any]  #: at the fitted values


@dataclass(frozen=True)
class PaperCalibration:
    targets: str
    source: str
    prior: str
    calibrated: str
    rows: dict[str, list[dict[str, Any]]]  #: per preset: :func:`.targets.evaluate` rows
    cost: dict[str, float]  #: per preset: ½Σr²
    before: dict[str, dict[str, Any]]  #: the prior's parameter rows by key
    changed: list[dict[str, Any]]  #: the calibrated preset's rows whose float value differs from the prior's
    free: dict[str, tuple[Any, Any, str]]  #: the targets' free parameters: key → (low, high, why)


def road_test_fit(free=FREE) -> RoadTestFit:
    """:func:`.calibrate.calibrate` on the shipped road test with ``free`` parameters (sensitivities explained)."""
    from ..bus import road_test
    from ..bus.twin import BusTwin
    from .calibrate import calibrate, target_from_recording, twin_shapes

    with tempfile.TemporaryDirectory() as tmp:
        recording = road_test.write(Path(tmp) / "road-test.csv")
        channel_map = road_test.write_map(Path(tmp) / "map.toml")
        fit = calibrate(recording, road_test.SCENARIO, free, channel_map=channel_map, t_end=road_test.T_END,
                        explain=True)
        target = target_from_recording(recording, channel_map=channel_map)
    values = {p["key"]: p["value"] for p in fit.parameters if p["identifiable"]}
    before = twin_shapes(BusTwin.from_scenario(road_test.SCENARIO, t_end=road_test.T_END).run(), target)
    after = twin_shapes(BusTwin.from_scenario(road_test.SCENARIO, overrides=values, t_end=road_test.T_END).run(),
                        target)
    return RoadTestFit(fit, dict(road_test.HIDDEN), target, before, after)


def paper_calibration(targets: str = "klimov-2023", prior: str = "ebus-18t",
                      calibrated: str = "ebus-18t-calibrated") -> PaperCalibration:
    """Each target of ``targets`` measured on ``prior`` and on ``calibrated``, and the values the calibration
    changed."""
    from ..params import load_parameters
    from ..runs.twin_run import run_one
    from .targets import evaluate, load_targets

    tg = load_targets(targets)
    rows = {name: evaluate(tg, {sid: run_one(sid, preset=name) for sid in tg.scenarios()})
            for name in (prior, calibrated)}
    cost = {name: 0.5 * sum(r["residual"] ** 2 for r in rs) for name, rs in rows.items()}
    before = {r["key"]: r for r in load_parameters(prior).rows()}
    changed = [r for r in load_parameters(calibrated).rows()
               if r["key"] in before and r["value"] != before[r["key"]]["value"] and isinstance(r["value"], float)]
    return PaperCalibration(targets, tg.source, prior, calibrated, rows, cost, before, changed,
                            {key: (lo, hi, why) for key, lo, hi, why in tg.free})


@dataclass(frozen=True)
class Calibrations:
    road_test: RoadTestFit
    paper: PaperCalibration


def calibration_study() -> Calibrations:
    """Both calibrations of the report."""
    return Calibrations(road_test_fit(), paper_calibration())
