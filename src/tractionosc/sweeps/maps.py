"""Design maps: a bus scenario over a grid of two parameters, each cell simulated and linearised.

Every cell is a case of :mod:`.study` (so a map is a study with two keys): the simulated band amplitude (the
largest over the driven wheels), its zones, and the smallest damping ratio of the drive-line modes from the
linearisation at the operating point of ``at`` (what ``modes SCENARIO --at T`` gives for that cell). A cell is
**safe** by the map's metric:

* ``band_amplitude`` — below the metric's zone threshold (300 N·m band RMS of the wheel torque);
* ``zones`` — no zone on any driven wheel;
* ``drive_damping`` — every drive-line mode damped (ζ > 0); a cell without a drive-line mode is safe;
* ``damage`` — the worst damage per km of the driven wheels' reducer and shaft (:mod:`tractionosc.fatigue`) at
  most 1 / :data:`DESIGN_LIFE_KM` (the component would last a city bus's design life at this duty).

The figure shows the simulated amplitude and the linear damping side by side, each with the contour ζ = 0
of the linearisation (the linear stability boundary) and the unsafe cells marked, so the two answers can be
read against each other: where the operating point is unstable the oscillation grows and the simulated
amplitude rises across the same boundary (``tests/test_sweeps.py`` checks cells on either side).
"""

from __future__ import annotations

import math
from typing import Any, Mapping

import numpy as np

from ..errors import UserInputError
from ..units import split_quantity
from .cases import MAX_CASES, parse_grid
from .executors import check_scheduler, run_cases
from .study import bus_study

METRICS = ("band_amplitude", "drive_damping", "zones", "damage")
#: The distance a component must last at the map's duty to be safe by ``damage`` (a city bus: ~12 years
#: at 80,000 km a year).
DESIGN_LIFE_KM = 1.0e6


def _kind(key: str) -> str | None:
    """The unit kind of a bus parameter (``drive.shaft_stiffness`` → ``torsional_stiffness``), or None."""
    from ..params.fields import kind_of
    from ..params.loader import load_parameters

    section, _, name = key.partition(".")
    model = getattr(load_parameters("ebus-18t").values, section, None)
    info = type(model).model_fields.get(name) if model is not None and hasattr(type(model), "model_fields") else None
    return kind_of(info) if info is not None else None


def parameter_unit(key: str) -> str:
    """The SI unit a bus parameter's plain numbers are in (``drive.shaft_stiffness`` → ``N·m/rad``), or ''."""
    from ..units import unit_label

    kind = _kind(key)
    return unit_label(kind) if kind and kind != "dimensionless" else ""


def _numeric(values: list[Any], key: str) -> tuple[np.ndarray, str]:
    """The grid values as numbers and their unit: as written where every value has the same unit, else each
    converted to the parameter's SI unit (``15 t,19000 kg`` → 15000, 19000 kg, never 15 and 19000)."""
    from ..units import to_si

    units = {split_quantity(v)[1] if isinstance(v, str) else "" for v in values}
    if len(units) == 1:
        unit = units.pop()
        return np.array([split_quantity(v)[0] if isinstance(v, str) else float(v) for v in values]), \
            unit or parameter_unit(key)
    kind = _kind(key)
    if kind is None:
        raise UserInputError(f"values in different units ({', '.join(sorted(u or 'none' for u in units))}) for a key "
                             "without a unit kind", field=key, allowed="one unit for every value")
    return np.array([to_si(v, kind, field=key) for v in values]), parameter_unit(key)


def design_map(target: str, x: str, y: str, *, metric: str = "band_amplitude", sets: Mapping[str, Any] | None = None,
               t_end: float | None = None, at: float = 0.0, closed_loop: bool = False, params_file: str | None = None,
               scheduler: str = "processes", workers: int = 2):
    """The map of ``target`` over ``x`` × ``y`` (``KEY=LO:HI:N`` each) as an ``xarray.Dataset`` (dims y, x)."""
    from .. import checks

    checks.count(workers, "--workers")
    import xarray as xr

    from ..bus.layout import WHEELS
    from ..runs.metrics import TORQUE_THRESHOLD

    if metric not in METRICS:
        raise UserInputError(f"unknown metric {metric!r}", field="--metric", allowed=", ".join(METRICS))
    check_scheduler(scheduler)
    xkey, xs = parse_grid(x, field="--x")
    ykey, ys = parse_grid(y, field="--y")
    if xkey == ykey:
        raise UserInputError(f"--x and --y both vary {xkey}", field="--y", allowed="two different keys")
    if len(xs) * len(ys) > MAX_CASES:  # refused before any case is built (10⁸ cells would not fit in memory)
        raise UserInputError(f"{len(xs)} × {len(ys)} = {len(xs) * len(ys):,} cells", field="--x/--y",
                             allowed=f"at most {MAX_CASES:,}")
    xv, xunit = _numeric(xs, xkey)  # before any run: a grid that cannot be drawn is refused first
    yv, yunit = _numeric(ys, ykey)
    cases = [{xkey: x_, ykey: y_} for y_ in ys for x_ in xs]
    study = bus_study(target, [xkey, ykey], cases, sets=sets, t_end=t_end, at=at, closed_loop=closed_loop,
                      params_file=params_file)
    rows: list[dict | None] = [None] * len(cases)
    for i, row in run_cases(study, range(len(cases)), scheduler=scheduler, workers=workers):
        rows[i] = row
    shape = (len(ys), len(xs))

    def grid(fn) -> np.ndarray:
        return np.array([fn(r) for r in rows], dtype=float).reshape(shape)

    def driven(r, prefix, reduce):
        vals = [r.get(f"{prefix}_{w}") for w in WHEELS]
        vals = [v for v in vals if v is not None and not (isinstance(v, float) and math.isnan(v))]
        return reduce(vals) if vals and r["status"] == "ok" else math.nan

    amplitude = grid(lambda r: driven(r, "band_amplitude", max))
    zones = grid(lambda r: driven(r, "zones", sum))
    damping = grid(lambda r: r.get("drive_damping", math.nan) if r["status"] == "ok" else math.nan)
    damage = grid(lambda r: max(driven(r, "damage_per_km_reducer", max), driven(r, "damage_per_km_shaft", max)))
    frequency = grid(lambda r: r.get("drive_frequency_hz", math.nan) if r["status"] == "ok" else math.nan)
    failed = np.array([r["status"] != "ok" for r in rows]).reshape(shape)
    value = {"band_amplitude": amplitude, "zones": zones, "drive_damping": damping, "damage": damage}[metric]
    safe = {"band_amplitude": amplitude < TORQUE_THRESHOLD, "zones": zones == 0,
            "drive_damping": ~(damping <= 0.0), "damage": damage <= 1.0 / DESIGN_LIFE_KM}[metric] & ~failed
    errors = np.array([r["error"] for r in rows], dtype=object).reshape(shape)
    ds = xr.Dataset(
        {"value": (("y", "x"), value, {"long_name": metric}),
         "safe": (("y", "x"), safe.astype(np.int8), {"long_name": f"1 where safe by {metric}"}),
         "band_amplitude": (("y", "x"), amplitude, {"units": "N*m", "long_name": "largest band RMS of the "
                                                    "driven wheels' torque (simulated)"}),
         "zones": (("y", "x"), zones, {"long_name": "zones on the driven wheels (simulated)"}),
         "drive_damping": (("y", "x"), damping, {"long_name": "smallest damping ratio of the drive-line modes "
                                                 f"(linearised at t = {at:g} s)"}),
         "drive_frequency_hz": (("y", "x"), frequency, {"units": "Hz"}),
         "damage_per_km": (("y", "x"), damage, {"units": "1/km", "long_name": "worst Miner damage per km of the "
                                                "driven wheels' reducer and shaft (simulated)"}),
         "failed": (("y", "x"), failed.astype(np.int8)),
         "error": (("y", "x"), errors.astype(str))},
        coords={"x": ("x", xv, {"long_name": xkey, "units": xunit}),
                "y": ("y", yv, {"long_name": ykey, "units": yunit})},
        attrs={"scenario": str(target), "x_key": xkey, "y_key": ykey, "metric": metric, "at_s": at,
               "closed_loop": int(closed_loop), "torque_threshold_Nm": TORQUE_THRESHOLD,
               "sets": repr(dict(sets or {})), "t_end_s": t_end if t_end is not None else math.nan})
    return ds


def map_json(ds) -> dict[str, Any]:
    """``{"x", "y", "metric", "cells": [{"x", "y", "value", "safe"}]}`` of a map (None where a cell failed)."""
    cells = []
    for j, yv in enumerate(ds["y"].values):
        for i, xv in enumerate(ds["x"].values):
            v = float(ds["value"].values[j, i])
            cells.append({"x": float(xv), "y": float(yv), "value": v if math.isfinite(v) else None,
                          "safe": bool(ds["safe"].values[j, i])})
    return {"x": ds.attrs["x_key"], "y": ds.attrs["y_key"], "metric": ds.attrs["metric"], "cells": cells}
