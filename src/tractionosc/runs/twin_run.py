"""A scenario run as the studies use it: the twin, its §9.1 dataset, its modal table and its oscillation metric.

Shared by the paper's claims (:mod:`tractionosc.studies.paper`), the nature of its zones
(:mod:`tractionosc.studies.zone_nature`), the targets, the detector checks and the report's studies: each makes
its runs here, none through another.
"""

from __future__ import annotations

from dataclasses import dataclass

from .metrics import OscillationMetric, drive_band, oscillation_metric
from ..bus.modes import modes
from ..bus.twin import BusTwin


@dataclass
class Run:
    """A run: its twin, dataset, oscillation metric and closed-loop modal table at t = 0."""

    twin: BusTwin
    ds: object
    metric: OscillationMetric
    modal: list


def run_one(sid: str, overrides=None, *, params_file=None, preset=None) -> Run:
    """Run one scenario with its modal table (closed loop: the bus as driven) and oscillation metric (band from
    the modes at t = 0); ``preset`` replaces the scenario's preset, ``params_file`` is laid over it."""
    twin = BusTwin.from_scenario(sid, overrides=overrides, params_file=params_file, preset=preset)
    modal = modes(twin, 0.0, closed_loop=True)
    ds = twin.run()
    return Run(twin, ds, oscillation_metric(ds, drive_band(modal, twin.p)), modal)
