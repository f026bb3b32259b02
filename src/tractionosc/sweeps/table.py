"""A study's table as one file: the export of a store to netCDF (``.nc``) or Parquet (``.parquet``, the ``io``
extra), and the file read back.

The table has one row per case along the coordinate ``case``: the study's keys first (numbers as floats,
anything else as text: a column mixing ``"1.8 m/s"`` and ``2.0`` keeps the values as given), then every column
of the rows (``status``, ``error``, the metrics; a value a row lacks — a failed case's — is NaN). Its attributes
say what was studied: ``study`` (the target), ``kind``, ``settle_fraction`` and the caller's own.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np

from ..errors import UserInputError
from ..io_utils import atomic_path

SUFFIXES = (".nc", ".parquet")


def check_table_path(out: str | Path) -> Path:
    """``out`` as a table's path: it must end in .nc or .parquet."""
    out = Path(out)
    if out.suffix.lower() not in SUFFIXES:
        raise UserInputError(f"a table must end in .nc or .parquet, got {out.name!r}", field="--out")
    return out


def write_table(rows: Sequence[Mapping[str, Any]], keys: Sequence[str], out: str | Path,
                attrs: Mapping[str, Any] | None = None) -> Path:
    """The rows (ordered by case) as one table, written atomically (see the module docstring)."""
    import xarray as xr

    out = check_table_path(out)
    if not rows:
        raise UserInputError("the study has no finished case to write", field="--out")
    columns = list(dict.fromkeys([*keys, *(k for r in rows for k in r if k != "case")]))
    data: dict[str, Any] = {}
    for col in columns:
        values = [r.get(col) for r in rows]
        numeric = all(v is None or (isinstance(v, (int, float, np.number)) and not isinstance(v, bool))
                      for v in values)
        if numeric:
            data[col] = ("case", np.array([np.nan if v is None else v for v in values], dtype=float))
        elif all(isinstance(v, (bool, np.bool_)) for v in values):
            data[col] = ("case", np.array(values, dtype=bool))
        else:
            data[col] = ("case", np.array(["" if v is None else str(v) for v in values]))
    ds = xr.Dataset(data, coords={"case": np.array([int(r["case"]) for r in rows])}, attrs=dict(attrs or {}))
    if out.suffix.lower() == ".parquet":
        try:
            import pyarrow  # noqa: F401
        except ImportError:
            raise UserInputError("Parquet output needs the io extra (pip install 'tractionosc[io]')",
                                 field="--out") from None
        with atomic_path(out) as tmp:
            ds.to_dataframe().to_parquet(tmp)
        return out
    from ..simulate.results import write_netcdf

    return write_netcdf(ds, out)


def export_table(store: str | Path, out: str | Path, attrs: Mapping[str, Any] | None = None) -> Path:
    """The table of the store ``store`` (its finished cases) as one file ``out``, with the study's target, kind
    and settling fraction as attributes (and ``attrs``)."""
    from .store import read_manifest, read_table

    out = check_table_path(out)
    rows = read_table(store)  # first: it says "not a sweep store" of a folder without one
    manifest = read_manifest(Path(store))
    return write_table(rows, manifest["keys"], out, {**study_attrs(manifest), **dict(attrs or {})})


def study_attrs(manifest: Mapping[str, Any]) -> dict[str, Any]:
    """A table's attributes from the study's manifest (:meth:`.study.Study.manifest`): what was studied."""
    return {"study": str(manifest.get("target", "")), "kind": str(manifest.get("kind", "")),
            "settle_fraction": float(manifest.get("settle", 0.5))}


def read_summary(path: str | Path) -> list[dict[str, Any]]:
    """A table file as a list of row dicts (JSON-friendly)."""
    path = Path(path)
    if path.suffix.lower() == ".parquet":
        import pandas as pd

        frame = pd.read_parquet(path).reset_index()
    else:
        import xarray as xr

        with xr.open_dataset(path) as ds:
            frame = ds.to_dataframe().reset_index()
    return [{k: (v.item() if hasattr(v, "item") else v) for k, v in row.items()}
            for row in frame.to_dict(orient="records")]
