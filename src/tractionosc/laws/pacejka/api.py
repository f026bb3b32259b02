"""The tyre as an engineer asks it: what a file holds, and every output on a grid of operating points.

:func:`tire_table` is what ``tractionosc tire eval`` calls: the inputs are checked here (so Python callers
get the same errors as the command line), expanded to their outer product (F_z outermost, then κ, α, γ,
p, V_x, φ_t) and evaluated in one vectorised call. Frame: ISO-W (TYDEX W-axis), SI units, radians.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np

from ...errors import UserInputError
from .evaluate import OUTPUTS
from .magic_formula import MagicFormulaTire

#: the grid's inputs in the order they vary (the first outermost), with their units
INPUTS = {"fz": "N", "kappa": "-", "alpha": "rad", "gamma": "rad", "pressure": "Pa", "vx": "m/s", "phit": "1/m"}
#: the largest grid one call evaluates
MAX_POINTS = 2_000_000


def _values(name: str, values: Any) -> np.ndarray:
    arr = np.atleast_1d(np.asarray(values, dtype=float)).ravel()
    if arr.size == 0 or not np.all(np.isfinite(arr)):
        raise UserInputError("values must be finite numbers (at least one)", field=name)
    return arr


def check_inputs(tire: MagicFormulaTire, grid: Mapping[str, np.ndarray], *, turn_slip: bool) -> None:
    """Refuse inputs outside what the model describes, naming the input and the allowed range (the pressure and
    a turn slip the file cannot evaluate: :meth:`MagicFormulaTire.evaluate`)."""
    fnom, r0 = tire.nominal_load, tire.unloaded_radius
    fz = grid["fz"]
    if np.any(fz < 0) or np.any(fz > 10 * fnom):
        raise UserInputError(f"load {fz[(fz < 0) | (fz > 10 * fnom)][0]:g} N is beyond what the file describes",
                             field="fz", allowed=f"0 to {10 * fnom:g} N (ten times FNOMIN = {fnom:g} N)")
    if np.any(np.abs(grid["kappa"]) > 100):
        raise UserInputError("slip beyond what a tyre file describes", field="kappa", allowed="|kappa| <= 100")
    for key in ("alpha", "gamma"):
        if np.any(np.abs(grid[key]) >= 0.5 * np.pi):
            raise UserInputError("angle beyond ±π/2", field=key, allowed="|angle| < pi/2 rad")
    if np.any(grid["vx"] == 0) or np.any(np.abs(grid["vx"]) > 150):
        raise UserInputError("forward speed must be non-zero and at most 150 m/s", field="vx",
                             allowed="0 < |vx| <= 150 m/s")
    phit = grid["phit"]
    if np.any(phit != 0) and not turn_slip:
        raise UserInputError("turn slip given but turn slip is off", field="phit",
                             allowed="phit = 0, or turn slip on (a file with [TURNSLIP_COEFFICIENTS])")
    # a path radius below the tyre's own free radius is outside any turn-slip measurement
    if np.any(np.abs(phit) * r0 > 1):
        raise UserInputError(f"turn slip {phit[np.abs(phit) * r0 > 1][0]:g} 1/m is beyond the file's range",
                             field="phit", allowed=f"|phit| <= 1/R0 = {1 / r0:.4g} 1/m (path radius at least R0)")


def modes_used(tire: MagicFormulaTire, *, turn_slip: bool | None = None, combined: bool | None = None,
               limit_checks: bool = True) -> dict[str, Any]:
    """The model and modes a :func:`tire_table` call with these arguments evaluates, stated."""
    return {"model": tire.tir.version_label, "fittyp": tire.fittyp,
            "slip": "combined" if (tire.combined if combined is None else combined) else "pure",
            "turn_slip": bool(tire.has_turn_slip if turn_slip is None else turn_slip),
            "limit_checks": bool(limit_checks), "frame": "ISO-W (TYDEX W-axis), SI units, radians"}


def tire_table(tire: MagicFormulaTire | str | Path, *, fz: Any = None, kappa: Any = None, alpha: Any = None,
               gamma: Any = None, pressure: Any = None, vx: Any = None, phit: Any = None,
               turn_slip: bool | None = None, combined: bool | None = None,
               limit_checks: bool = True) -> dict[str, np.ndarray]:
    """Inputs and every output of :data:`~.evaluate.OUTPUTS` on the outer product of the given values.

    ``None`` is an input's default: FNOMIN for ``fz``, LONGVL for ``vx``, INFLPRES for ``pressure``, 0 for the
    slips, camber and turn slip; ``turn_slip`` defaults to on where the
    file has [TURNSLIP_COEFFICIENTS]; ``combined`` to the file's USE_MODE. Returns flat arrays keyed by the
    input names of :data:`INPUTS` and the output names.
    """
    tire = tire if isinstance(tire, MagicFormulaTire) else MagicFormulaTire(tire)
    if turn_slip is None:
        turn_slip = tire.has_turn_slip
    zero = 0.0
    given = {"fz": tire.nominal_load if fz is None else fz, "kappa": zero if kappa is None else kappa,
             "alpha": zero if alpha is None else alpha, "gamma": zero if gamma is None else gamma,
             "pressure": pressure, "vx": tire.c6["LONGVL"] if vx is None else vx, "phit": zero if phit is None else phit}
    grid = {k: _values(k, v) for k, v in given.items() if v is not None}
    count = int(np.prod([v.size for v in grid.values()]))
    if count > MAX_POINTS:
        raise UserInputError(f"{count} points", field="grid", allowed=f"at most {MAX_POINTS} points")
    check_inputs(tire, grid, turn_slip=turn_slip)
    if "pressure" not in grid and tire.has_pressure:
        grid["pressure"] = np.array([tire.c6["INFLPRES"]])
    names = [k for k in INPUTS if k in grid]  # an MF 5.2 file has no pressure column
    axes = np.meshgrid(*(grid[k] for k in names), indexing="ij")
    flat = {k: a.ravel() for k, a in zip(names, axes)}
    out = tire.evaluate(fz=flat["fz"], kappa=flat["kappa"], alpha=flat["alpha"], gamma=flat["gamma"],
                        phit=flat["phit"], vx=flat["vx"], pressure=flat.get("pressure"),
                        combined=combined, turn_slip=turn_slip, limit_checks=limit_checks)
    return {**flat, **{k: np.asarray(v) for k, v in out.items()}}


def table_rows(table: Mapping[str, np.ndarray], columns: Sequence[str] | None = None) -> list[dict[str, float]]:
    """The table as rows (one dict per point), for JSON."""
    columns = list(columns or table)
    data = [np.asarray(table[c], float) for c in columns]
    return [dict(zip(columns, map(float, values))) for values in zip(*data)]


def write_table(table: Mapping[str, np.ndarray], path: str | Path, attrs: Mapping[str, Any] | None = None) -> Path:
    """Write the table atomically: ``.csv`` (a header of names, SI units), ``.npz`` or ``.nc`` (xarray, with
    ``attrs`` — the modes of :func:`modes_used` — as the file's attributes)."""
    from ...io_utils import atomic_path

    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in (".csv", ".npz", ".nc"):
        raise UserInputError("unknown table format", field="--out", allowed=".csv, .npz or .nc")
    units = {**INPUTS, **OUTPUTS}
    with atomic_path(path) as tmp:
        if suffix == ".csv":
            names = list(table)
            header = ",".join(f"{n} [{units.get(n, '-')}]" for n in names)
            np.savetxt(tmp, np.column_stack([np.asarray(table[n], float) for n in names]), delimiter=",",
                       header=header, comments="", fmt="%.10g")
        elif suffix == ".npz":
            with open(tmp, "wb") as fh:  # uncompressed: 10⁶ points in 0.3 s, not 2 s
                np.savez(fh, **{k: np.asarray(v) for k, v in table.items()})
        else:
            import xarray as xr

            meta = {k: (str(v) if isinstance(v, bool) else v) for k, v in (attrs or {}).items()}
            ds = xr.Dataset({k: ("point", np.asarray(v), {"units": units.get(k, "-")}) for k, v in table.items()},
                            attrs={"frame": "ISO-W (TYDEX W-axis), SI units, radians", **meta})
            ds.to_netcdf(tmp)
    return path
