"""Entry points of the studies of the bus for the command line and Python: the nature of a run's zones and the
suppression strategies measured (the twin itself: :mod:`tractionosc.bus.api`)."""

from __future__ import annotations

from pathlib import Path
from typing import Any, Callable, Mapping

from .. import checks
from ..bus.api import is_scenario
from ..bus.scenario import scenario_ids
from ..errors import UserInputError


def scenario_zone_natures(id_or_path: str | Path, *, overrides: Mapping[str, Any] | None = None,
                          params_file: str | Path | None = None) -> list[dict]:
    """The §6.2 zones of a scenario's run, each with its nature and the evidence (:mod:`.zone_nature`: the
    signal's verdict, the closed-loop damping at the zone, the same run on a flat road)."""
    from ..runs.twin_run import run_one
    from .zone_nature import zone_natures

    run = run_one(id_or_path, overrides, params_file=params_file)
    return zone_natures(id_or_path, run, overrides=overrides, params_file=params_file)


def suppress_scenarios(scenarios: list[str] | None = None, strategies: list[str] | None = None, *,
                       overrides: Mapping[str, Any] | None = None, params_file: str | Path | None = None,
                       t_end: float | None = None, linearise: bool = True, natures: bool = True,
                       progress: Callable[[str, str], None] | None = None) -> list[dict[str, Any]]:
    """Each scenario (default: every shipped one) with each strategy (default: all) off and on: the rows of
    :func:`.suppression.suppress` (``natures``: with the figures by nature, :func:`.suppression.by_nature`)."""
    from .suppression import STRATEGIES, check_strategies, suppress

    checks.positive_time(t_end)
    chosen = check_strategies(strategies or list(STRATEGIES))
    ids = list(scenarios or scenario_ids())
    for sid in ids:
        if not is_scenario(sid):
            raise UserInputError(f"no scenario named {sid!r}", field="SCENARIO",
                                 allowed="a scenario TOML file or one of " + ", ".join(scenario_ids()))
    return suppress(ids, chosen, overrides=overrides, params_file=str(params_file) if params_file else None,
                    t_end=t_end, linearise=linearise, natures=natures, progress=progress)
