"""What the paper's oscillating scenarios cost the drive line (issue 28), as the report gives it: Miner's damage
per km of each driven wheel's reducer, shaft and motor bearing (:mod:`tractionosc.fatigue`) on a run of each
scenario, beside the same manoeuvre on a flat road (no road excitation, so no oscillation)."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

#: The paper's oscillating manoeuvres whose damage the report gives (each also run on a flat road).
SCENARIOS = ("turn-accel-dry", "turn-regen-ice", "straight-accel-dry")


@dataclass(frozen=True)
class ScenarioDamage:
    scenario: str
    rough: list[dict[str, Any]]  #: :func:`tractionosc.fatigue.api.result_row` per driven wheel and component
    flat: list[dict[str, Any]]  #: the same rows on a flat road
    results: list[tuple[str, Any]]  #: (label, damage result) of the rough run, for its counts


def scenario_damage(sid: str, *, flat: bool = False):
    """``(rows, results)`` of ``tractionosc damage`` on a run of ``sid`` (on a flat road if ``flat``)."""
    from ..bus.scenario import load_scenario
    from ..bus.twin import BusTwin
    from ..fatigue.api import result_row, run_results

    sc = load_scenario(sid)
    if flat:
        sc = dataclasses.replace(sc, road_profile="flat")
    twin = BusTwin.from_scenario(sc)
    ds = twin.run()
    rows, results = [], []
    for wheel, _, res in run_results(ds, dict(twin.params.values.fatigue)):
        if res is not None:
            rows.append(result_row(f"wheel_torque.{wheel}", "N*m", res, with_cycles=False))
            results.append((f"{sid} {wheel}", res))
    return rows, results


def drive_line_damage(scenarios=SCENARIOS) -> list[ScenarioDamage]:
    """Each scenario's damage on its own road and on a flat one."""
    out = []
    for sid in scenarios:
        rough, results = scenario_damage(sid)
        flat, _ = scenario_damage(sid, flat=True)
        out.append(ScenarioDamage(sid, rough, flat, results))
    return out
