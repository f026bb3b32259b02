"""File-level entry points of the bus twin used by the CLI: list scenarios, simulate, modes, rigs, suppress."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Callable, Mapping

from .. import checks
from ..errors import UserInputError
from ..simulate.results import write_netcdf
from .scenario import load_scenario, scenario_ids


def list_scenarios() -> list[dict[str, Any]]:
    """The shipped scenarios, one row each: id, title, end time, initial speed and road friction."""
    rows = []
    for sid in scenario_ids():
        sc = load_scenario(sid)
        mu = sc.overrides.get("road.mu")
        rows.append({"id": sc.id, "title": sc.title, "paper": sc.paper, "t_end_s": sc.t_end,
                     "initial_speed_kmh": round(sc.initial_speed * 3.6, 3), "road_mu": mu,
                     "driver": sc.driver_mode, "brake_mode": sc.brake_mode, "turn": sc.steer})
    return rows


def is_scenario(id_or_path: str | Path) -> bool:
    """Whether the argument names a shipped scenario or a TOML file with a ``[scenario]`` table."""
    from ..toml_input import parse_toml

    name = str(id_or_path)
    if name in scenario_ids():
        return True
    path = Path(name)
    from ..io_utils import path_exists

    if path.suffix == ".toml" and path_exists(path):
        from ..io_utils import read_input

        try:
            return "scenario" in parse_toml(read_input(path, "toml").decode("utf-8"), str(path))
        except (UnicodeDecodeError, UserInputError):
            return False  # the run-file reader says what is wrong with it
    return False


def simulate_scenario(id_or_path: str | Path, out: str | Path, *, overrides: Mapping[str, Any] | None = None,
                      t_end: float | None = None, progress: Callable[[float, float], None] | None = None,
                      params_file: str | Path | None = None) -> dict:
    """Run a scenario and write the §9.1 netCDF file ``out``; nothing is written on failure."""
    from .twin import BusTwin

    checks.positive_time(t_end)

    out = Path(out)
    if out.suffix.lower() not in (".nc", ".nc4", ".netcdf"):
        raise UserInputError(f"output must be a netCDF file (.nc), got {out.name!r}", field="--out")
    twin = BusTwin.from_scenario(id_or_path, overrides=overrides, t_end=t_end, params_file=params_file)
    total = twin.scenario.t_end
    ds = twin.run(progress=(lambda t: progress(t, total)) if progress else None)
    from ..fatigue.api import damage_columns, run_damage

    damage = run_damage(ds, dict(twin.params.values.fatigue))
    ds.attrs.update({k: v for k, v in damage_columns(damage).items()})
    write_netcdf(ds, out)
    return {"out": str(out), "scenario": twin.scenario.id, "samples": int(ds.sizes["time"]),
            "t_final": ds.attrs["t_final"], "terminated_by": ds.attrs["terminated_by"],
            "steps": ds.attrs["n_steps_accepted"], "wall_seconds": ds.attrs["wall_seconds"],
            "final_speed_kmh": float(ds["vx"].values[-1] * 3.6), "motors": list(twin.layout.motors),
            "power_balance_residual": ds.attrs["power_balance_residual"],
            "damage_per_km": {w: {c: (v if math.isfinite(v) else None) for c, v in row.items()}
                              for w, row in damage.items()}}


def scenario_modes(id_or_path: str | Path, *, at: float = 0.0, overrides: Mapping[str, Any] | None = None,
                   params_file: str | Path | None = None, closed_loop: bool = False) -> list:
    """The modal table of the twin of ``scenario`` at the operating point of time ``at`` (rows of frequency,
    damping ratio, dominant states, ``loop``: "open", "closed", or "sampled-data" — closed with a sampled
    controller in the chain, the one-tick map of :mod:`.modes` — and ``drive_line``: whether the mode is one of
    the drive line's, whose smallest damping ratio sweeps and maps report as ``drive_damping``)."""
    from .modes import drive_line_modes, modes
    from .twin import BusTwin

    if not (isinstance(at, (int, float)) and math.isfinite(at)):
        raise UserInputError(f"--at must be a finite time, got {at}", field="--at")
    twin = BusTwin.from_scenario(id_or_path, overrides=overrides, params_file=params_file)
    loop = ("sampled-data" if twin.ecu_dt > 0 else "closed") if closed_loop else "open"
    found = modes(twin, at, closed_loop=closed_loop)
    line = {id(m) for m in drive_line_modes(found)}
    return [dict(m.as_dict(), loop=loop, drive_line=id(m) in line) for m in found]


def scenario_damping_along(id_or_path: str | Path, *, points: int = 16, overrides: Mapping[str, Any] | None = None,
                           params_file: str | Path | None = None, closed_loop: bool = True) -> list[dict]:
    """The least damped drive-line, axle and any mode at ``points`` times spread over the scenario's run
    (the middles of equal intervals; :func:`.modes.damping_along`)."""
    from .modes import damping_along
    from .twin import BusTwin

    if not 1 <= points <= 400:
        raise UserInputError(f"--along {points}", field="--along", allowed="1 to 400 operating points")
    twin = BusTwin.from_scenario(id_or_path, overrides=overrides, params_file=params_file)
    t_end = twin.scenario.t_end
    return damping_along(twin, [t_end * (k + 0.5) / points for k in range(points)], closed_loop=closed_loop)


def run_rig(rig: str, *, scenario: str = "straight-accel-dry", overrides: Mapping[str, Any] | None = None,
            params_file: str | Path | None = None, **settings: Any) -> dict:
    """Run a subsystem rig (:mod:`.rigs`: ``wheel-drum``, ``quarter-car``, ``drive-line``, ``cleat``, ``links``,
    ``windup``) on the twin of
    ``scenario`` with its parameters (``--params``, ``--set``); the result as plain data."""
    from . import rigs
    from .twin import BusTwin

    functions = {"wheel-drum": rigs.wheel_drum, "quarter-car": rigs.quarter_car, "drive-line": rigs.drive_line,
                 "cleat": rigs.cleat, "links": rigs.links, "windup": rigs.windup}
    if rig not in functions:
        raise UserInputError(f"no rig {rig!r}", allowed=", ".join(functions))
    twin = BusTwin.from_scenario(scenario, overrides=overrides, params_file=params_file)
    return functions[rig](twin, **{k: v for k, v in settings.items() if v is not None}).as_dict()
