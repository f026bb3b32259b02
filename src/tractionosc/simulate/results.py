"""Results as data: an ``xarray.Dataset`` with units and metadata (SPEC §5, §9.1), written atomically.

Variables: every state under its name, every model output, ``stuck`` (0/1, int8) where the run
used the exact stick-slip switch. Coordinate ``time`` (s). Each variable has ``units`` and
``long_name``; the dataset's attributes hold the model, the law, the parameters as TOML text, the
solver and its statistics, the stick-slip switch times and the package version.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from ..io_utils import atomic_path, deferred_interrupts
from ..models.base import SymbolicModel

#: The one schema version of every result file (engine runs and the bus twin's §9.1 datasets alike)
SCHEMA_VERSION = 1


def evaluate_outputs(model: SymbolicModel, t: np.ndarray, y: np.ndarray, p: np.ndarray, segments) -> np.ndarray:
    """Model outputs at every sample, each computed in the variant (and slip direction) of its segment, by the
    compiled loop of each variant (one call per segment)."""
    out = np.zeros((len(t), len(model.outputs)))
    if not model.outputs:
        return out
    t = np.ascontiguousarray(t, float)
    y = np.ascontiguousarray(y, float)
    for k0, k1, variant, direction in segments:
        compiled = model.compile(variant)
        pv = np.append(p, direction) if variant == "slip" else p
        compiled.outputs_range(t, y, np.ascontiguousarray(pv, float), out, int(k0), int(min(k1, len(t))))
    return out


def toml_text(values: dict[str, float], units: dict[str, str]) -> str:
    """Parameter values as TOML text (SI numbers, units as comments) for a result's metadata."""
    lines = []
    for key, value in values.items():
        unit = units.get(key, "")
        lines.append(f'"{key}" = {float(value)!r}' + (f"  # {unit}" if unit else ""))
    return "\n".join(lines) + "\n"


def to_dataset(model: SymbolicModel, p: np.ndarray, t: np.ndarray, y: np.ndarray, stuck, record, settings,
               scenario: str | None = None):
    """The run as an xarray Dataset: states, outputs, stuck flags, units and metadata (SPEC §9.1)."""
    import xarray as xr

    from .. import __version__

    outputs = evaluate_outputs(model, t, y, p, record.segments)
    data = {}
    for i, spec in enumerate(model.states):
        data[spec.name] = ("time", y[:, i].copy(), {"units": spec.unit, "long_name": spec.description})
    for j, spec in enumerate(model.outputs):
        data[spec.name] = ("time", outputs[:, j], {"units": spec.unit, "long_name": spec.description})
    if stuck is not None:
        data["stuck"] = ("time", stuck.astype(np.int8), {"units": "1", "long_name": "1 while the contact sticks"})
    values = dict(zip(model.parameter_names, p))
    attrs = {
        "schema_version": SCHEMA_VERSION,
        "model": model.name, "model_description": model.description,
        "law": model.metadata.get("law", ""), "law_summary": model.metadata.get("law_summary", ""),
        "scenario": scenario or "", "parameters": toml_text(values, model.parameter_units),
        "tractionosc_version": __version__,
        "solver": record.solver, "rtol": settings.rtol, "atol": settings.atol, "sample_rate": settings.sample_rate,
        "stick_slip": settings.stick_slip if model.has_stiction else "none",
        "n_rhs_evaluations": int(record.stats[0]), "n_steps_accepted": int(record.stats[1]),
        "n_steps_rejected": int(record.stats[2]), "n_jacobian_evaluations": int(record.stats[3]),
        "wall_seconds": float(record.wall_seconds), "t_final": float(record.t_final),
        "terminated_by": record.terminated_by or "",
        "final_state": json.dumps({n: float(v) for n, v in zip(model.state_names, record.y_final)}
                                  if record.y_final is not None else {}),
        "switch_times": np.array([s[0] for s in record.switches], dtype=float),
        "switch_kinds": json.dumps([s[1] for s in record.switches]),
        "event_times": np.array([e[0] for e in record.events], dtype=float),
        "event_names": json.dumps([e[1] for e in record.events]),
    }
    eps = [k for k in values if k.endswith((".eps", ".eps_smooth"))]
    if eps and "smooth" in record.variants:
        attrs["regularisation"] = ", ".join(f"{k} = {values[k]:g} m/s" for k in eps)
    ds = xr.Dataset(data, coords={"time": ("time", t.copy(), {"units": "s", "long_name": "time"})}, attrs=attrs)
    return ds


def write_netcdf(ds, path: str | Path) -> Path:
    """Write ``ds`` to ``path`` through a temporary file (no partial output on failure)."""
    with atomic_path(path) as tmp, deferred_interrupts():
        ds.to_netcdf(tmp, engine="netcdf4")
    return Path(path)
