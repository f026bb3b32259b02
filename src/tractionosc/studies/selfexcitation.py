"""The paper's own question asked of the bus (issue 24, item 2): does its drive line self-excite? The corner of the
preset with its tyre file through the adhesion peak (Hopf points and their first Lyapunov coefficients,
:mod:`tractionosc.analysis.corner`) and the twin's least damped drive-line and axle modes along the paper's
manoeuvres (:func:`tractionosc.bus.modes.damping_along`); the report's verdict is read from these numbers."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

#: The corner's road and speeds in the report (``tractionosc analyze --corner`` gives every μ).
CORNER_MU = 0.35
CORNER_SPEEDS = (3.0, 8.0, 15.0)
#: The paper's manoeuvres whose modes are followed, with what each is about, and the points along each run.
RUNS = (("turn-accel-dry", {}, "full pedal, the inner wheel unloaded in a dry turn"),
        ("turn-regen-ice", {}, "regeneration on ice, the wheels lock"),
        ("max-accel-slip", {"traction_control.enabled": False}, "snow, traction control off: the falling branch"))
POINTS = 6


@dataclass(frozen=True)
class ModesAlong:
    scenario: str
    overrides: dict[str, Any]
    what: str
    largest_slip: float  #: of the driven wheels, over the points
    drive_line: dict[str, Any]  #: the least damped drive-line mode over the points (damping_ratio, frequency_hz, ...)
    axle: dict[str, Any]  #: the least damped axle mode over the points


@dataclass(frozen=True)
class SelfExcitation:
    mu: float
    corner: list[dict[str, Any]]  #: :func:`tractionosc.analysis.corner.corner_analysis` rows
    runs: list[ModesAlong]
    points: int

    @property
    def least_drive_line(self) -> float:
        return min(r.drive_line["damping_ratio"] for r in self.runs)

    @property
    def least_axle(self) -> float:
        return min(r.axle["damping_ratio"] for r in self.runs)


def modes_along(sid: str, overrides: dict[str, Any], what: str, points: int = POINTS) -> ModesAlong:
    """The sampled-data loop of ``sid`` linearised at ``points`` evenly spread instants of its run."""
    from ..bus.modes import damping_along
    from ..bus.twin import BusTwin

    twin = BusTwin.from_scenario(sid, overrides=overrides)
    t_end = twin.scenario.t_end
    rows = damping_along(twin, [t_end * (k + 0.5) / points for k in range(points)])
    drive = min((r["drive_line"] for r in rows if r["drive_line"]), key=lambda m: m["damping_ratio"])
    axle = min((r["axle"] for r in rows if r["axle"]), key=lambda m: m["damping_ratio"])
    return ModesAlong(sid, dict(overrides), what, max(max(abs(s) for s in r["slip"]) for r in rows), drive, axle)


def selfexcitation() -> SelfExcitation:
    """The corner at :data:`CORNER_MU` over :data:`CORNER_SPEEDS` and the modes along each run of :data:`RUNS`."""
    from ..analysis.corner import corner_analysis

    return SelfExcitation(CORNER_MU, corner_analysis(mus=(CORNER_MU,), speeds=CORNER_SPEEDS),
                          [modes_along(sid, overrides, what) for sid, overrides, what in RUNS], POINTS)
