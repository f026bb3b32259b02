"""File-level entry points of the engine used by the CLI (run file in, netCDF out)."""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any

from .. import checks
from ..errors import UserInputError
from .config import load_simulation
from .engine import simulate
from .results import write_netcdf


def simulate_file(config: str | Path, out: str | Path, *, t_end: float | None = None) -> dict[str, Any]:
    """Run ``config`` and write ``out`` (netCDF); return a summary. Nothing is written on failure."""
    checks.positive_time(t_end)
    cfg = load_simulation(config, t_end=t_end)
    settings = cfg.settings
    if t_end is not None:
        if not t_end > 0:
            raise UserInputError(f"must be > 0, got {t_end}", field="--t-end")
        settings = dataclasses.replace(settings, t_end=t_end)
    out = Path(out)
    if out.suffix.lower() not in (".nc", ".nc4", ".netcdf"):
        raise UserInputError(f"output must be a netCDF file (.nc), got {out.name!r}", field="--out")
    ds = simulate(cfg.model, cfg.initial, settings)
    ds.attrs["scenario"] = cfg.source
    ds.attrs["run_file"] = cfg.text
    write_netcdf(ds, out)
    return {"out": str(out), "model": cfg.model.name, "law": ds.attrs["law"], "samples": int(ds.sizes["time"]),
            "states": list(cfg.model.state_names), "solver": ds.attrs["solver"],
            "steps": ds.attrs["n_steps_accepted"], "wall_seconds": ds.attrs["wall_seconds"],
            "t_final": ds.attrs["t_final"]}
