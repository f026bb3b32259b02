"""A run summarised: the statistics of each state over the settled part, and the solver's counts.

What a sweep's case reports (:mod:`tractionosc.sweeps.study`); cases that only change parameter values reuse
the first compiled model of their structure (the equations with parameters as symbols).
"""

from __future__ import annotations

import math
import time
from pathlib import Path
from typing import Any

import numpy as np

from .config import SimulationConfig
from .engine import run
from .results import to_dataset, write_netcdf

_MODELS: dict[str, Any] = {}  # structure → the first model built with it (its compiled variants are reused)


def structure_key(model) -> str:
    """Cases that only change parameter values share this key (the equations, with parameters as symbols)."""
    contact = model.contact
    return repr((model.name, model.state_names, model.parameter_names, str(model.rhs),
                 str(contact) if contact is not None else "", str([o.expr for o in model.outputs])))


def settled_statistics(cfg: SimulationConfig, settle: float, runs_dir: Path | None = None, name: str = "",
                       label: str = "") -> dict[str, Any]:
    """Run ``cfg`` and summarise it: per state the mean, peak to peak, min and max over the part after ``settle``
    of the run, and the solver's counts (the run written to ``runs_dir/name.nc``, its scenario attribute
    ``label``, if given)."""
    start = time.perf_counter()
    model = shared_model(cfg)
    p = cfg.model.parameter_vector()
    y0 = cfg.model.initial_vector(cfg.initial)
    n, t, y, record, stuck = run(model, y0, p, cfg.settings)
    t, y = t[:n], y[:n]
    settled = t >= settle * cfg.settings.t_end
    row: dict[str, Any] = {}
    for i, state in enumerate(cfg.model.state_names):
        seg = y[settled, i]
        row[f"{state}_mean"] = float(seg.mean()) if seg.size else math.nan
        row[f"{state}_ptp"] = float(np.ptp(seg)) if seg.size else math.nan
        row[f"{state}_min"] = float(seg.min()) if seg.size else math.nan
        row[f"{state}_max"] = float(seg.max()) if seg.size else math.nan
    row.update({"n_steps": int(record.stats[1]), "n_switches": len(record.switches),
                "stuck_fraction": float(stuck[:n].mean()) if stuck is not None else 0.0,
                "t_final": float(record.t_final), "wall_seconds": time.perf_counter() - start})
    if runs_dir is not None:
        ds = to_dataset(model, p, t, y, stuck[:n] if stuck is not None else None, record, cfg.settings,
                        scenario=label)
        write_netcdf(ds, runs_dir / f"{name}.nc")
    return row


def shared_model(cfg: SimulationConfig):
    """The model that runs ``cfg``: the first one built with its structure (compiled once per process)."""
    return _MODELS.setdefault(structure_key(cfg.model), cfg.model)
