"""Readers with one interface: ``read_recording(path, ...) -> Recording`` (SPEC §7).

===========  ===========================================================================
suffix       how
===========  ===========================================================================
.csv         a ``time`` column in seconds (or ``time_column``; a unit may follow in brackets,
             ``time[s]``, ``torque[N*m]``); the other columns are channels. Read in chunks of
             ``chunk_rows`` rows keeping only the selected channels, so memory is bounded by
             what is kept, not by the file.
.parquet     same columns (needs the ``io`` extra: pyarrow), read by row groups
.mf4 .mdf    MDF 3/4 through asammdf: plain channels, or raw CAN frames decoded with a DBC
             (``dbc=``) through asammdf's bus-logging extraction
.blf .asc    raw CAN logs through python-can, decoded with a DBC through cantools
===========  ===========================================================================

Every problem — missing file, foreign or truncated content, a missing channel, a DBC that
decodes nothing, non-numeric values — raises one :class:`UserInputError` naming the file.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path
from typing import Iterable

import numpy as np

from ..errors import UserInputError
from .recording import Channel, Recording, split_unit

CHUNK_ROWS = 200_000
SUFFIXES = {".csv": "csv", ".parquet": "parquet", ".mf4": "mdf", ".mdf": "mdf", ".dat": "mdf", ".blf": "can",
            ".asc": "can"}


def read_recording(path: str | Path, *, channels: Iterable[str] | None = None, dbc: str | Path | None = None,
                   time_column: str | None = None, chunk_rows: int = CHUNK_ROWS) -> Recording:
    """Read a recording; ``channels`` limits what is kept (and is checked to exist)."""
    path = Path(path)
    src = str(path)
    if not path.exists():
        raise UserInputError("file not found", source=src)
    if not path.is_file():
        raise UserInputError("not a file", source=src)
    kind = SUFFIXES.get(path.suffix.lower())
    if kind is None:
        raise UserInputError(f"unknown file type {path.suffix!r}", source=src, allowed=", ".join(sorted(SUFFIXES)))
    if path.stat().st_size == 0:
        raise UserInputError("empty file", source=src)
    wanted = list(channels) if channels else None
    if dbc is not None and kind not in ("mdf", "can"):
        raise UserInputError("a DBC applies to MDF and CAN logs only", field="--dbc")
    if kind == "csv":
        rec = _read_csv(path, wanted, time_column, chunk_rows)
    elif kind == "parquet":
        rec = _read_parquet(path, wanted, time_column)
    elif kind == "mdf":
        rec = _read_mdf(path, wanted, dbc)
    else:
        rec = _read_can(path, wanted, dbc)
    if not rec.channels:
        raise UserInputError("no channels with data", source=src)
    return rec.select(wanted)


def _time_index(headers: list[str], time_column: str | None, src: str) -> int:
    names = [split_unit(h)[0] for h in headers]
    target = time_column or "time"
    for i, (h, n) in enumerate(zip(headers, names)):
        if h == target or n == target:
            unit = split_unit(h)[1]
            if unit and unit not in ("s", "sec", "second", "seconds"):
                raise UserInputError(f"time column {h!r} is not in seconds", source=src, allowed="unit s")
            return i
    raise UserInputError(f"no time column {target!r}", source=src,
                         allowed="a column named 'time' (or give --time-column), e.g. 'time[s]'; columns: "
                                 + ", ".join(headers[:20]))


def _select_columns(headers: list[str], ti: int, wanted, src: str) -> list[int]:
    """Indices of the channel columns to keep (all but time, or the wanted ones, checked to exist)."""
    cols = [i for i in range(len(headers)) if i != ti]
    if not wanted:
        return cols
    by_name = {split_unit(headers[i])[0]: i for i in cols}
    missing = [w for w in wanted if w not in by_name]
    if missing:
        raise UserInputError(f"no channel {missing[0]!r}", source=src, allowed=", ".join(by_name))
    return [by_name[w] for w in wanted]


def _tabular(src: str, fmt: str, headers: list[str], cols: list[int], parts_t: list, parts: dict) -> Recording:
    if not parts_t:
        raise UserInputError("no data rows", source=src)
    t = np.concatenate(parts_t)
    rec = Recording(src, fmt)
    for i in cols:
        name, unit = split_unit(headers[i])
        rec.channels[name] = Channel(name, t, np.concatenate(parts[i]), unit, src)
    return rec


def _read_csv(path: Path, wanted, time_column, chunk_rows) -> Recording:
    import pandas as pd

    src = str(path)
    try:
        with path.open("r", encoding="utf-8", newline="") as fh:
            header_line = fh.readline()
    except UnicodeDecodeError:
        raise UserInputError("not a text CSV file (binary content)", source=src) from None
    headers = next(csv.reader([header_line]))
    if len(headers) < 2:
        raise UserInputError("expected a header with a time column and at least one channel", source=src)
    ti = _time_index(headers, time_column, src)
    channel_cols = _select_columns(headers, ti, wanted, src)
    usecols = [ti, *channel_cols]
    parts_t, parts = [], {i: [] for i in channel_cols}
    try:
        reader = pd.read_csv(path, usecols=usecols, chunksize=chunk_rows, dtype=float, engine="c")
        for chunk in reader:
            parts_t.append(chunk.iloc[:, usecols.index(ti)].to_numpy(float))
            for i in channel_cols:
                parts[i].append(chunk.iloc[:, usecols.index(i)].to_numpy(float))
    except ValueError as exc:
        raise UserInputError(f"non-numeric or malformed data ({str(exc).splitlines()[0][:120]})", source=src) from None
    except pd.errors.ParserError as exc:
        raise UserInputError(f"malformed CSV ({str(exc).splitlines()[0][:120]})", source=src) from None
    return _tabular(src, "csv", headers, channel_cols, parts_t, parts)


def _read_parquet(path: Path, wanted, time_column) -> Recording:
    src = str(path)
    try:
        import pyarrow.parquet as pq
    except ImportError:
        raise UserInputError("reading Parquet needs the io extra: pip install 'tractionosc[io]'", source=src) from None
    try:
        pf = pq.ParquetFile(path)
    except Exception as exc:  # pyarrow raises several types for foreign or truncated files
        raise UserInputError(f"not a readable Parquet file ({type(exc).__name__})", source=src) from None
    headers = list(pf.schema_arrow.names)
    ti = _time_index(headers, time_column, src)
    cols = _select_columns(headers, ti, wanted, src)
    parts_t, parts = [], {i: [] for i in cols}
    for g in range(pf.num_row_groups):
        table = pf.read_row_group(g, columns=[headers[ti], *(headers[i] for i in cols)])
        parts_t.append(table.column(0).to_numpy().astype(float))
        for k, i in enumerate(cols):
            parts[i].append(table.column(k + 1).to_numpy().astype(float))
    return _tabular(src, "parquet", headers, cols, parts_t, parts)


def _read_mdf(path: Path, wanted, dbc) -> Recording:
    src = str(path)
    try:
        from asammdf import MDF
    except ImportError:
        raise UserInputError("reading MDF needs the io extra: pip install 'tractionosc[io]'", source=src) from None
    try:
        mdf = MDF(str(path))
    except Exception as exc:  # asammdf raises many types for foreign or truncated files
        raise UserInputError(f"not a readable MDF file ({type(exc).__name__}: {str(exc)[:80]})", source=src) from None
    rec = Recording(src, f"mdf {mdf.version}")
    try:
        if dbc is not None:
            dbc_path = Path(dbc)
            if not dbc_path.exists():
                raise UserInputError("DBC file not found", source=str(dbc))
            _check_dbc(dbc_path)
            decoded = mdf.extract_bus_logging({"CAN": [(str(dbc_path), 0)]})
            source = decoded
        else:
            source = mdf
        for g, group in enumerate(source.groups):
            for c, ch in enumerate(group.channels):
                name = ch.name
                if name in ("time", "t", "Timestamp") or (wanted and name not in wanted) or name in rec.channels:
                    continue
                try:
                    sig = source.get(name, group=g, index=c)
                except Exception:
                    continue
                samples = np.asarray(sig.samples)
                if samples.dtype.kind not in "fiub" or samples.ndim != 1 or samples.size == 0:
                    continue  # structures, byte arrays (raw frames), empty channels
                rec.channels[name] = Channel(name, sig.timestamps, samples.astype(float), str(sig.unit or ""), src)
    finally:
        mdf.close()
    if dbc is not None and not rec.channels:
        raise UserInputError("the DBC decodes no signal from this log (no matching frame IDs)", source=str(dbc))
    if wanted:
        missing = [w for w in wanted if w not in rec.channels]
        if missing:
            raise UserInputError(f"no channel {missing[0]!r}", source=src,
                                 allowed=", ".join(sorted(rec.channels)) or "none")
    return rec


def _check_dbc(path: Path):
    try:
        import cantools

        return cantools.database.load_file(str(path))
    except ImportError:
        raise UserInputError("decoding CAN needs the io extra: pip install 'tractionosc[io]'", source=str(path)) from None
    except Exception as exc:
        raise UserInputError(f"not a readable DBC file ({type(exc).__name__})", source=str(path)) from None


def _read_can(path: Path, wanted, dbc) -> Recording:
    src = str(path)
    if dbc is None:
        raise UserInputError("a raw CAN log needs a DBC to decode it", field="--dbc")
    db = _check_dbc(Path(dbc))
    try:
        import can
    except ImportError:
        raise UserInputError("reading CAN logs needs the io extra: pip install 'tractionosc[io]'", source=src) from None
    by_id = {m.frame_id: m for m in db.messages}
    data: dict[str, tuple[list, list, str]] = {}
    try:
        reader = can.LogReader(str(path))
        for msg in reader:
            message = by_id.get(msg.arbitration_id)
            if message is None and msg.is_extended_id:
                message = by_id.get(msg.arbitration_id | 0x80000000)
            if message is None:
                continue
            try:
                values = message.decode(bytes(msg.data), decode_choices=False)
            except Exception:
                continue
            for sig in message.signals:
                if sig.name in values and (not wanted or sig.name in wanted):
                    t, v, _ = data.setdefault(sig.name, ([], [], sig.unit or ""))
                    t.append(msg.timestamp)
                    v.append(float(values[sig.name]))
    except Exception as exc:
        raise UserInputError(f"not a readable CAN log ({type(exc).__name__}: {str(exc)[:80]})", source=src) from None
    if not data:
        raise UserInputError("the DBC decodes no signal from this log (no matching frame IDs)", source=str(dbc))
    rec = Recording(src, f"can {path.suffix.lower()[1:]}")
    for name, (t, v, unit) in data.items():
        rec.channels[name] = Channel(name, np.array(t), np.array(v), unit, src)
    return rec
