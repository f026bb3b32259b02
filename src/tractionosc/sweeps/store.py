"""The sweep store: one Parquet file per finished case, so that nothing done is lost.

Layout of ``STORE/`` (a folder)::

    study.json              the study (target, keys, cases, settings): written first, checked by --resume
    cases/case-000042.parquet  one row per finished case, written atomically (temporary file, then rename)

A case is stored by the process that drives the sweep as soon as its result arrives, in its own file: no two
writers ever share a file, so neither a killed worker nor a killed sweep can lose or corrupt a finished case
(a killed write leaves only a ``.part`` file, ignored and overwritten). Shared-chunk stores lose exactly this:
concurrent region writes into one Zarr chunk race (read-modify-write of the whole chunk), see
``docs/decisions.md``, "Sweep store". ``--resume`` reads which case files exist and computes only the others.
:func:`read_table` gives the table ordered by case, the same whatever the order the cases finished in.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

from ..errors import UserInputError
from ..interrupts import committing, temporary
from ..io_utils import write_text_atomic

MANIFEST = "study.json"
CASES = "cases"


def _pyarrow():
    try:
        import pyarrow
        import pyarrow.parquet  # noqa: F401
    except ImportError:
        raise UserInputError("the sweep store (Parquet) needs pyarrow: pip install 'tractionosc[dist]' or '[io]'",
                             field="--out") from None
    return pyarrow


def case_path(store: Path, index: int) -> Path:
    """The file of case ``index``."""
    return store / CASES / f"case-{index:06d}.parquet"


class CaseStore:
    """A store folder (see the module docstring)."""

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)

    def open(self, manifest: dict[str, Any], *, resume: bool) -> set[int]:
        """Create the store for ``manifest`` (or, with ``resume``, reopen it); return the cases already done."""
        _pyarrow()
        if self.path.suffix not in ("", ".store"):
            raise UserInputError(f"{str(self.path)!r} looks like a file ({self.path.suffix})", field="--out",
                                 allowed="a store folder: a name without a suffix, or NAME.store (a sweep file's "
                                         "single table: .nc or .parquet)")
        existing = self.path / MANIFEST
        if self.path.exists() and not self.path.is_dir():
            raise UserInputError(f"{str(self.path)!r} exists and is not a folder", field="--out",
                                 allowed="a store folder (new, or one to --resume)")
        if existing.exists():
            if not resume:
                raise UserInputError(f"{str(self.path)!r} already holds a sweep", field="--out",
                                     allowed="--resume to continue it, or a new folder")
            try:
                stored = json.loads(existing.read_text(encoding="utf-8"))
            except (OSError, json.JSONDecodeError) as exc:
                raise UserInputError(f"cannot read {MANIFEST} ({exc})", source=str(existing)) from None
            if stored != json.loads(json.dumps(manifest)):
                changed = sorted(k for k in manifest if stored.get(k) != json.loads(json.dumps(manifest.get(k))))
                raise UserInputError(f"the store holds another study (differs in: {', '.join(changed) or 'format'})",
                                     field="--resume", allowed="the same target, cases and options as the stored run")
            return self.done()
        if self.path.exists() and any(self.path.iterdir()):
            raise UserInputError(f"{str(self.path)!r} is a folder that is not empty", field="--out",
                                 allowed="a new or empty folder")
        (self.path / CASES).mkdir(parents=True, exist_ok=True)
        write_text_atomic(existing, json.dumps(manifest, indent=1, sort_keys=True))
        return set()

    def done(self) -> set[int]:
        """The cases whose file exists."""
        folder = self.path / CASES
        if not folder.is_dir():
            return set()
        return {int(p.stem.split("-")[1]) for p in folder.glob("case-*.parquet")}

    def write(self, row: dict[str, Any]) -> Path:
        """Store one finished case's row, atomically."""
        pa = _pyarrow()
        import pyarrow.parquet as pq

        target = case_path(self.path, int(row["case"]))
        table = pa.Table.from_pylist([row])
        tmp = target.with_name(f".{target.name}.{os.getpid()}.part")
        try:
            with temporary(tmp):
                pq.write_table(table, tmp)
                with committing():
                    os.replace(tmp, target)
        finally:
            if tmp.exists():
                tmp.unlink()
        return target


def read_table(path: str | Path) -> list[dict[str, Any]]:
    """Every stored row of the store ``path``, ordered by case (JSON-friendly values; NaN stays NaN)."""
    _pyarrow()
    import pyarrow.parquet as pq

    store = Path(path)
    if not (store / MANIFEST).exists():
        raise UserInputError(f"{str(store)!r} is not a sweep store (no {MANIFEST})", field="STORE")
    from concurrent.futures import ThreadPoolExecutor

    files = sorted((store / CASES).glob("case-*.parquet"))
    with ThreadPoolExecutor(max_workers=4) as pool:  # pyarrow reads without the GIL: ~1 ms a file, in parallel
        tables = list(pool.map(lambda f: pq.ParquetFile(f).read().to_pylist(), files))
    rows = [row for table in tables for row in table]
    rows.sort(key=lambda r: r["case"])
    return rows

