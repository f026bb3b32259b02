"""Readers with one interface: ``read_recording(path, ...) -> Recording`` (SPEC §7).

Each file format is one :class:`Reader` class — the suffixes it handles, whether it needs a DBC, how
it reads channels — registered by suffix in :data:`READERS` through :func:`register_reader` (the
shape of python-can's ``LogReader``, which maps a suffix to a reader class). Adding a format is one
class and one decorator.

===========  ===========================================================================
suffix       how
===========  ===========================================================================
.csv         a ``time`` column in seconds (or ``time_column``; a unit may follow in brackets,
             ``time[s]``, ``torque[N*m]``); the other columns are channels. Read in chunks of
             ``chunk_rows`` rows keeping only the selected channels, so memory is bounded by
             what is kept, not by the file. A UTF-8 byte-order mark is allowed.
.parquet     same columns (needs the ``io`` extra: pyarrow), read by row groups
.mf4 .mdf    MDF 3/4 through asammdf: plain channels, or raw CAN frames decoded with a DBC
             (``dbc=``) through asammdf's bus-logging extraction
.blf .asc    raw CAN logs through python-can, decoded with a DBC through cantools
.nc          a tractionosc result (belt, traction or bus run, netCDF): every variable over
             ``time`` is a channel, a per-wheel or per-motor one as ``name.LABEL``
             (``wheel_torque.RL``, ``rotor_speed.RR``: the role names of channel maps)
===========  ===========================================================================

Every problem — missing file, foreign or truncated content, a missing channel, a DBC that decodes
nothing, non-numeric values — raises one :class:`UserInputError` naming the file. What a reader
leaves out (a channel that is not numeric, frames its DBC does not decode) is said in
:attr:`Recording.skipped`, which the command line prints as one note.
"""

from __future__ import annotations

import contextlib
import csv
import gc
import io
import logging
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import ClassVar, Iterable

import numpy as np

from ..errors import UserInputError
from ..io_utils import check_input
from .recording import Channel, Recording, split_unit

CHUNK_ROWS = 200_000
#: Limits of a CSV header (a wrong file with one endless line must not be read whole).
MAX_COLUMNS = 10_000
MAX_HEADER_CHARS = 1 << 20


@dataclass(frozen=True)
class ReadOptions:
    dbc: Path | None = None
    time_column: str | None = None
    chunk_rows: int = CHUNK_ROWS


class Reader:
    """One file format. Subclasses set :attr:`suffixes` and implement :meth:`read`."""

    suffixes: ClassVar[tuple[str, ...]] = ()
    #: True: a DBC is required; None: optional; False: a DBC is refused
    dbc: ClassVar[bool | None] = False

    def read(self, path: Path, wanted: list[str] | None, options: ReadOptions) -> Recording:
        raise NotImplementedError


READERS: dict[str, type[Reader]] = {}


def register_reader(cls: type[Reader]) -> type[Reader]:
    """Class decorator: the reader handles its suffixes (lower case, with the dot)."""
    for suffix in cls.suffixes:
        READERS[suffix.lower()] = cls
    return cls


def read_recording(path: str | Path, *, channels: Iterable[str] | None = None, dbc: str | Path | None = None,
                   time_column: str | None = None, chunk_rows: int = CHUNK_ROWS) -> Recording:
    """Read a recording; ``channels`` limits what is kept (and is checked to exist)."""
    path = check_input(path, "recording")
    src = str(path)
    reader_cls = READERS.get(path.suffix.lower())
    if reader_cls is None:
        raise UserInputError(f"unknown file type {path.suffix!r}", source=src, allowed=", ".join(sorted(READERS)))
    if path.stat().st_size == 0:
        raise UserInputError("empty file", source=src)
    wanted = list(channels) if channels else None
    if dbc is not None and reader_cls.dbc is False:
        raise UserInputError("a DBC applies to MDF and CAN logs only", field="--dbc")
    if dbc is None and reader_cls.dbc is True:
        raise UserInputError("a raw CAN log needs a DBC to decode it", field="--dbc")
    if dbc is not None:
        check_input(dbc, "dbc")
    rec = reader_cls().read(path, wanted, ReadOptions(Path(dbc) if dbc is not None else None, time_column,
                                                      chunk_rows))
    if not rec.channels:
        raise UserInputError("no channels with data", source=src)
    if wanted and all(w in rec.channels for w in wanted):
        return rec.select(wanted)  # in the order asked for
    return rec


def _missing(rec: Recording, wanted, src: str) -> None:
    if wanted:
        missing = [w for w in wanted if w not in rec.channels]
        if missing:
            raise UserInputError(f"no channel {missing[0]!r}", source=src,
                                 allowed=", ".join(sorted(rec.channels)) or "none")


def _named(names: list[str], what: str) -> str:
    shown = ", ".join(names[:5]) + (f" and {len(names) - 5} more" if len(names) > 5 else "")
    return f"{len(names)} {what}: {shown}"


# ---- tabular: CSV and Parquet ---------------------------------------------------------------------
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


@register_reader
class CsvReader(Reader):
    """CSV with a time column, read in chunks keeping only the selected columns."""
    suffixes = (".csv",)

    def read(self, path, wanted, options):
        import pandas as pd

        src = str(path)
        try:
            with path.open("r", encoding="utf-8-sig", newline="") as fh:
                header_line = fh.readline(MAX_HEADER_CHARS + 1)
        except UnicodeDecodeError:
            raise UserInputError("not a text CSV file (binary content)", source=src) from None
        if "\0" in header_line:
            raise UserInputError("not a text CSV file (binary content)", source=src)
        if len(header_line) > MAX_HEADER_CHARS:
            raise UserInputError(f"header line longer than {MAX_HEADER_CHARS} characters", source=src,
                                 allowed=f"at most {MAX_COLUMNS} columns")
        try:
            headers = next(csv.reader([header_line]))
        except (csv.Error, StopIteration) as exc:
            raise UserInputError(f"malformed CSV header ({exc})", source=src) from None
        if len(headers) > MAX_COLUMNS:
            raise UserInputError(f"{len(headers)} columns", source=src, allowed=f"at most {MAX_COLUMNS}")
        if len(headers) < 2:
            raise UserInputError("expected a header with a time column and at least one channel", source=src)
        ti = _time_index(headers, options.time_column, src)
        channel_cols = _select_columns(headers, ti, wanted, src)
        usecols = [ti, *channel_cols]
        parts_t, parts = [], {i: [] for i in channel_cols}
        try:
            reader = pd.read_csv(path, usecols=usecols, chunksize=options.chunk_rows, dtype=float, engine="c",
                                 encoding="utf-8-sig")
            for chunk in reader:
                parts_t.append(chunk.iloc[:, usecols.index(ti)].to_numpy(float))
                for i in channel_cols:
                    parts[i].append(chunk.iloc[:, usecols.index(i)].to_numpy(float))
        except ValueError as exc:
            raise UserInputError(f"non-numeric or malformed data ({str(exc).splitlines()[0][:120]})",
                                 source=src) from None
        except (pd.errors.ParserError, csv.Error, UnicodeDecodeError) as exc:
            raise UserInputError(f"malformed CSV ({str(exc).splitlines()[0][:120]})", source=src) from None
        return _tabular(src, "csv", headers, channel_cols, parts_t, parts)


@register_reader
class ParquetReader(Reader):
    """Parquet with a time column, read by row groups (needs pyarrow)."""
    suffixes = (".parquet",)

    def read(self, path, wanted, options):
        src = str(path)
        try:
            import pyarrow.parquet as pq
        except ImportError:
            raise UserInputError("reading Parquet needs the io extra: pip install 'tractionosc[io]'",
                                 source=src) from None
        try:
            pf = pq.ParquetFile(path)
        except Exception as exc:  # pyarrow raises several types for foreign or truncated files
            raise UserInputError(f"not a readable Parquet file ({type(exc).__name__})", source=src) from None
        headers = list(pf.schema_arrow.names)
        ti = _time_index(headers, options.time_column, src)
        cols = _select_columns(headers, ti, wanted, src)
        parts_t, parts = [], {i: [] for i in cols}
        try:
            for g in range(pf.num_row_groups):
                table = pf.read_row_group(g, columns=[headers[ti], *(headers[i] for i in cols)])
                parts_t.append(table.column(0).to_numpy().astype(float))
                for k, i in enumerate(cols):
                    parts[i].append(table.column(k + 1).to_numpy().astype(float))
        except (ValueError, TypeError) as exc:  # a column of strings, or nulls in a numeric column
            raise UserInputError(f"non-numeric column ({str(exc).splitlines()[0][:100]})", source=src) from None
        return _tabular(src, "parquet", headers, cols, parts_t, parts)


# ---- MDF ------------------------------------------------------------------------------------------
@contextlib.contextmanager
def _quiet_asammdf():
    """asammdf prints tracebacks of its own (``print(format_exc())``, on stdout, where it would also
    corrupt ``--json`` output), logs others, and for a truncated file leaves a half-built object whose
    ``__del__`` raises: none of it may reach the user, who gets one line. While reading, stdout and
    stderr are captured, the logger muted and the unraisable hook held until that object is collected."""
    logger = logging.getLogger("asammdf")
    level, hook = logger.level, sys.unraisablehook
    logger.setLevel(logging.CRITICAL + 1)
    sys.unraisablehook = lambda unraisable: None
    try:
        with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
            yield
            gc.collect()
    finally:
        sys.unraisablehook = hook
        logger.setLevel(level)


def _check_dbc(path: Path):
    try:
        import cantools

        return cantools.database.load_file(str(path))
    except ImportError:
        raise UserInputError("decoding CAN needs the io extra: pip install 'tractionosc[io]'",
                             source=str(path)) from None
    except Exception as exc:  # cantools raises many types for foreign files
        raise UserInputError(f"not a readable DBC file ({type(exc).__name__})", source=str(path)) from None


@register_reader
class MdfReader(Reader):
    """MDF 3/4 through asammdf: plain channels, or CAN frames decoded with a DBC."""
    suffixes = (".mf4", ".mdf", ".dat")
    dbc = None

    def read(self, path, wanted, options):
        src = str(path)
        try:
            from asammdf import MDF
        except ImportError:
            raise UserInputError("reading MDF needs the io extra: pip install 'tractionosc[io]'", source=src) from None
        failure = None
        with _quiet_asammdf():
            try:
                mdf = MDF(str(path))
            except Exception as exc:  # asammdf raises many types for foreign or truncated files
                failure = f"not a readable MDF file ({type(exc).__name__}: {str(exc)[:80]})"
            if failure is None:
                try:
                    rec = self._channels(mdf, src, wanted, options.dbc)
                except UserInputError as exc:
                    failure = exc
                except Exception as exc:  # a file that opens but whose blocks are damaged
                    failure = f"damaged MDF content ({type(exc).__name__}: {str(exc)[:80]})"
                finally:
                    mdf.close()
                    del mdf
        # raised here, outside the handlers: the exception's frames would keep the half-built object
        # alive past the quiet context, and its __del__ would print a traceback at exit
        if isinstance(failure, UserInputError):
            raise failure
        if failure is not None:
            raise UserInputError(failure, source=src)
        if options.dbc is not None and not rec.channels:
            raise UserInputError("the DBC decodes no signal from this log (no matching frame IDs)",
                                 source=str(options.dbc))
        _missing(rec, wanted, src)
        return rec

    @staticmethod
    def _channels(mdf, src: str, wanted, dbc) -> Recording:
        rec = Recording(src, f"mdf {mdf.version}")
        if dbc is not None:
            _check_dbc(dbc)
            source = mdf.extract_bus_logging({"CAN": [(str(dbc), 0)]})
        else:
            source = mdf
        unreadable, structured = [], []
        for g, group in enumerate(source.groups):
            for c, ch in enumerate(group.channels):
                name = ch.name
                if name in ("time", "t", "Timestamp") or (wanted and name not in wanted) or name in rec.channels:
                    continue
                try:
                    sig = source.get(name, group=g, index=c)
                except Exception as exc:  # one damaged channel: said, and the others read
                    unreadable.append(f"{name} ({type(exc).__name__})")
                    continue
                samples = np.asarray(sig.samples)
                if samples.dtype.kind not in "fiub" or samples.ndim != 1 or samples.size == 0:
                    structured.append(name)  # structures, byte arrays (raw frames), empty channels
                    continue
                rec.channels[name] = Channel(name, sig.timestamps, samples.astype(float), str(sig.unit or ""), src)
        if unreadable:
            rec.skipped.append(_named(unreadable, "unreadable channel(s)"))
        if structured:
            rec.skipped.append(_named(structured, "channel(s) that are not numeric series (raw frames, structures)"))
        return rec


# ---- raw CAN logs ---------------------------------------------------------------------------------
@register_reader
class CanLogReader(Reader):
    """BLF and ASC CAN logs through python-can, decoded with a DBC through cantools."""
    suffixes = (".blf", ".asc")
    dbc = True

    def read(self, path, wanted, options):
        src = str(path)
        db = _check_dbc(options.dbc)
        try:
            import can
        except ImportError:
            raise UserInputError("reading CAN logs needs the io extra: pip install 'tractionosc[io]'",
                                 source=src) from None
        by_id = {m.frame_id: m for m in db.messages}
        data: dict[str, tuple[list, list, str]] = {}
        undecodable: dict[str, int] = {}
        unknown = 0
        try:
            for msg in can.LogReader(str(path)):
                message = by_id.get(msg.arbitration_id)
                if message is None and msg.is_extended_id:
                    message = by_id.get(msg.arbitration_id | 0x80000000)
                if message is None:
                    unknown += 1
                    continue
                try:
                    values = message.decode(bytes(msg.data), decode_choices=False)
                except Exception as exc:  # a frame its message cannot decode (short payload, bad mux)
                    key = f"{message.name} ({type(exc).__name__})"
                    undecodable[key] = undecodable.get(key, 0) + 1
                    continue
                for sig in message.signals:
                    if sig.name in values and (not wanted or sig.name in wanted):
                        t, v, _ = data.setdefault(sig.name, ([], [], sig.unit or ""))
                        t.append(msg.timestamp)
                        v.append(float(values[sig.name]))
        except Exception as exc:  # python-can raises several types for foreign or truncated logs
            raise UserInputError(f"not a readable CAN log ({type(exc).__name__}: {str(exc)[:80]})",
                                 source=src) from None
        if not data:
            raise UserInputError("the DBC decodes no signal from this log (no matching frame IDs)",
                                 source=str(options.dbc))
        rec = Recording(src, f"can {path.suffix.lower()[1:]}")
        for name, (t, v, unit) in data.items():
            rec.channels[name] = Channel(name, np.array(t), np.array(v), unit, src)
        for key, count in undecodable.items():
            rec.skipped.append(f"{count} frame(s) of {key} that do not decode")
        if unknown:
            rec.skipped.append(f"{unknown} frame(s) with IDs the DBC does not describe")
        _missing(rec, wanted, src)
        return rec


# ---- tractionosc results --------------------------------------------------------------------------
@register_reader
class NetcdfReader(Reader):
    """A tractionosc run as a recording (see the module docstring for the channel names)."""

    suffixes = (".nc",)

    def read(self, path, wanted, options):
        import xarray as xr

        src = str(path)
        try:
            ds = xr.open_dataset(path, engine="netcdf4")
        except Exception as exc:  # netCDF libraries raise several types for foreign or truncated files
            raise UserInputError(f"not a readable netCDF result ({type(exc).__name__})", source=src) from None
        try:
            if "time" not in ds.coords and "time" not in ds.dims:
                raise UserInputError("no 'time' coordinate: not a tractionosc run", source=src)
            t = np.asarray(ds["time"].values, float)
            rec = Recording(src, "netcdf")
            untimed = []
            for name, da in ds.data_vars.items():
                name = str(name)
                if da.dims[:1] != ("time",) or da.ndim > 2 or da.dtype.kind not in "fiub":
                    untimed.append(name)
                    continue
                if da.ndim == 1:
                    names = [name]
                else:
                    dim = da.dims[1]
                    labels = [str(v) for v in ds[dim].values] if dim in ds.coords else [str(i) for i in range(da.shape[1])]
                    names = [f"{name}.{label}" for label in labels]
                keep = [i for i, c in enumerate(names) if not wanted or c in wanted or name in wanted]
                if not keep:
                    continue  # not asked for: its data is never read
                values = np.asarray(da.values, float).reshape(len(t), -1)
                unit = str(da.attrs.get("units", ""))
                for i in keep:
                    rec.channels[names[i]] = Channel(names[i], t, values[:, i].copy(), unit, src)
            if untimed:
                rec.skipped.append(_named(untimed, "variable(s) not over time alone or over time and one label"))
        finally:
            ds.close()
        if wanted:  # a bare per-wheel name selects all its labels
            expanded = []
            for w in wanted:
                expanded += [w] if w in rec.channels else [c for c in rec.channels if c.partition(".")[0] == w] or [w]
            _missing(rec, expanded, src)
            rec.channels = {c: rec.channels[c] for c in expanded}
        return rec
