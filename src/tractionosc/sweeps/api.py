"""Entry points of sweeps for the CLI: a study from the command line's target and options."""

from __future__ import annotations

from pathlib import Path
from typing import Any, Mapping

from ..errors import UserInputError
from .cases import file_cases, grid_cases
from .study import Study, bus_study, run_file_study, sweep_file_study


def is_sweep_file(path: str | Path) -> bool:
    """Whether ``path`` is a sweep file (a TOML file with a ``base`` run file)."""
    from ..params.loader import read_toml

    p = Path(path)
    if p.suffix != ".toml" or not p.exists():
        return False
    return "base" in read_toml(p)  # which refuses a folder, device, pipe or oversized file in one line


def plan_study(target: str, *, grids: list[str] = (), cases_file: str | Path | None = None,
               sets: Mapping[str, Any] | None = None, t_end: float | None = None, at: float = 0.0,
               closed_loop: bool = False, params_file: str | None = None) -> Study:
    """The study of ``target`` (a scenario, a run file or a sweep file) over the ``--grid`` product or the
    ``--cases`` file's list (exactly one of them, except for a sweep file, which holds its own cases)."""
    from ..bus.api import is_scenario
    from .sweep_file import load_sweep

    if is_sweep_file(target):
        if grids or cases_file or sets or params_file:
            raise UserInputError("a sweep file holds its own cases and base; --grid, --cases, --set and --params "
                                 "apply to a scenario or run file", field="--grid")
        return sweep_file_study(load_sweep(target), t_end=t_end)
    if bool(grids) == (cases_file is not None):
        raise UserInputError("give the cases: --grid KEY=LO:HI:N (repeatable) or --cases FILE, not both",
                             field="--grid")
    keys, cases = grid_cases(list(grids)) if grids else file_cases(cases_file)
    if is_scenario(target):
        return bus_study(target, keys, cases, sets=sets, t_end=t_end, at=at, closed_loop=closed_loop,
                         params_file=params_file)
    if not Path(target).is_file():
        from ..bus.scenario import scenario_ids

        raise UserInputError(f"no scenario or file named {target!r}",
                             allowed="a scenario (" + ", ".join(scenario_ids()) + "), a run file or a sweep file")
    if sets or params_file or closed_loop or at:
        raise UserInputError("--set, --params, --at and --closed-loop apply to bus scenarios; vary a run file's "
                             "keys with --grid", field="--set")
    return run_file_study(target, keys, cases, t_end=t_end)
