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
import re
from pathlib import Path
from typing import Any

from ..errors import UserInputError
from ..interrupts import committing, temporary
from ..io_utils import write_text_atomic

MANIFEST = "study.json"
CASES = "cases"
_CASE_NAME = re.compile(r"case-(\d{6,})\.parquet")
#: The largest study file (100,000 cases of a few keys: ~10 MB).
MAX_MANIFEST = 64 << 20


def read_manifest(store: Path) -> dict[str, Any]:
    """``study.json`` read through the same checks as every input (a regular file, bounded, UTF-8, a JSON object
    of a study): a FIFO, a device, ``[]``, ``null`` or bytes that are not text are one clear error."""
    from ..io_utils import read_input

    path = store / MANIFEST
    data = read_input(path, "cases")
    try:
        stored = json.loads(data.decode("utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError, RecursionError) as exc:
        raise UserInputError(f"not a study file ({type(exc).__name__})", source=str(path)) from None
    if not isinstance(stored, dict) or not isinstance(stored.get("cases"), list) or \
            not isinstance(stored.get("keys"), list):
        raise UserInputError("not a study file (a JSON object with its keys and cases)", source=str(path))
    return stored


def _read_row(path: Path) -> dict[str, Any] | None:
    """The one row of a case file, or None if the file cannot be read as one."""
    import pyarrow.parquet as pq

    try:
        rows = pq.ParquetFile(path).read().to_pylist()
    except Exception:  # pyarrow raises several types for truncated, empty or foreign files
        return None
    return rows[0] if len(rows) == 1 and isinstance(rows[0], dict) else None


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
        if existing.exists() or existing.is_symlink():
            if not resume:
                raise UserInputError(f"{str(self.path)!r} already holds a sweep", field="--out",
                                     allowed="--resume to continue it, or a new folder")
            stored = read_manifest(self.path)
            wanted = json.loads(json.dumps(manifest))
            if stored != wanted:
                inputs = sorted(k for k in wanted.get("inputs", {})
                                if (stored.get("inputs") or {}).get(k) != wanted["inputs"][k])
                changed = sorted(k for k in wanted if k != "inputs" and stored.get(k) != wanted[k])
                what = ([f"{', '.join(inputs)} changed since the store was written"] if inputs else []) + \
                    ([f"differs in: {', '.join(changed)}"] if changed else [])
                raise UserInputError(f"the store holds another study ({'; '.join(what) or 'format'})",
                                     field="--resume", allowed="the same target, inputs, cases and options as the "
                                                               "stored run")
            folder = self.path / CASES
            if folder.exists() and not folder.is_dir():
                raise UserInputError(f"{str(folder)!r} is not a folder", source=str(self.path),
                                     allowed="a store whose cases/ is the folder of its case files")
            try:
                folder.mkdir(exist_ok=True)
            except OSError as exc:
                raise UserInputError(f"cannot write in the store ({exc.strerror})", source=str(self.path)) from None
            return self.checked_done(len(wanted["cases"]), wanted["keys"], wanted["cases"])
        if self.path.exists() and any(self.path.iterdir()):
            raise UserInputError(f"{str(self.path)!r} is a folder that is not empty", field="--out",
                                 allowed="a new or empty folder")
        try:
            (self.path / CASES).mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise UserInputError(f"cannot create the store ({exc.strerror})", field="--out",
                                 allowed="a folder this process can create and write") from None
        write_text_atomic(existing, json.dumps(manifest, indent=1, sort_keys=True))
        return set()

    def done(self) -> set[int]:
        """The cases whose file exists (by name; :meth:`checked_done` also reads them)."""
        folder = self.path / CASES
        if not folder.is_dir():
            return set()
        return {int(m.group(1)) for p in folder.iterdir() if (m := _CASE_NAME.fullmatch(p.name))}

    def checked_done(self, n_cases: int, keys: list[str], cases: list[dict]) -> set[int]:
        """The cases whose file holds this study's row: a file that cannot be read (truncated, empty, not
        Parquet) is a case not done, computed again and its file replaced; a file beyond the study, or whose
        row is another case's (its number or its keys' values differ), is refused by name — the store was
        tampered with or mixed, and no table is made of it."""
        done = set()
        for index in sorted(self.done()):
            path = case_path(self.path, index)
            if index >= n_cases:
                raise UserInputError(f"case file {path.name} is beyond the study's {n_cases} cases", source=str(path),
                                     allowed="the case files this study wrote")
            row = _read_row(path)
            if row is None:  # holds nothing readable: removed, and the case computed again
                path.unlink(missing_ok=True)
                continue
            if row.get("case") != index or any(row.get(k) != v for k, v in cases[index].items()):
                raise UserInputError(f"case file {path.name} holds another case's row (case {row.get('case')!r})",
                                     source=str(path), allowed="the case files this study wrote")
            done.add(index)
        return done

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
        except OSError as exc:
            raise UserInputError(f"cannot write case {row['case']} into the store ({exc.strerror or exc})",
                                 source=str(self.path), allowed="a store folder this process can write") from None
        finally:
            if tmp.exists():
                tmp.unlink()
        return target


def read_table(path: str | Path) -> list[dict[str, Any]]:
    """Every stored row of the store ``path``, ordered by case (JSON-friendly values; NaN stays NaN)."""
    _pyarrow()
    store = Path(path)
    if not (store / MANIFEST).exists():
        raise UserInputError(f"{str(store)!r} is not a sweep store (no {MANIFEST})", field="STORE")
    from concurrent.futures import ThreadPoolExecutor

    folder = store / CASES
    if not folder.is_dir():
        raise UserInputError(f"{str(folder)!r} is not a folder", source=str(store), allowed="a sweep store")
    files = sorted(p for p in folder.iterdir() if _CASE_NAME.fullmatch(p.name))
    with ThreadPoolExecutor(max_workers=4) as pool:  # pyarrow reads without the GIL: ~1 ms a file, in parallel
        rows = list(pool.map(_read_row, files))
    for f, row in zip(files, rows):
        if row is None or row.get("case") != int(_CASE_NAME.fullmatch(f.name).group(1)):
            raise UserInputError(f"case file {f.name} cannot be read as its case's row (truncated, empty or "
                                 "another case's)", source=str(f), allowed="--resume recomputes a damaged case")
    rows.sort(key=lambda r: r["case"])
    return rows

