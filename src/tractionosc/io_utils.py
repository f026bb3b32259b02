"""Files in and out, the one way every command uses them (SPEC §10).

**Outputs.** :func:`check_output` is called before any work: the parent must be an existing folder
this process can create files in (tried, not guessed from permission bits: root may "write" /proc
by the bits), and the target must be absent or a regular file with an allowed suffix. Writing is
atomic (:func:`atomic_path`): a temporary file beside the target, renamed over it only if the
target is still absent or a regular file — never over a device, a pipe, a folder or a link — so a
failure or an interrupt never leaves a partial file under the final name, and ``--out /dev/null``
can never replace the device node.

**Inputs.** :func:`check_input` looks at a path with ``stat`` (opening a FIFO would block) and
refuses what is not a regular file or is larger than its kind allows (:data:`INPUT_LIMITS`);
:func:`read_input` then reads at most that many bytes. Every refusal is one
:class:`~tractionosc.errors.UserInputError` naming the path.
"""

from __future__ import annotations

import contextlib
import os
import stat
import tempfile
from pathlib import Path
from typing import Any, Iterable, Iterator

from .errors import UserInputError
from .interrupts import Terminated, committing, temporary

MiB = 1 << 20
#: The largest input of each kind, bytes. Text files a person writes are small; recordings are read
#: in chunks (memory bounded by what is kept), so their limit only guards against a wrong path.
INPUT_LIMITS: dict[str, int] = {
    "toml": 16 * MiB,  # parameter, run, scenario, system, sweep and channel-map files
    "tir": 16 * MiB,
    "dbc": 64 * MiB,
    "cases": 64 * MiB,  # a sweep's cases file (CSV): 100,000 cases of a few keys
    "recording": 256 * 1024 * MiB,
}
FIGURE_SUFFIXES = (".png", ".svg", ".pdf", ".jpg", ".jpeg")
NETCDF_SUFFIXES = (".nc",)


def path_exists(path: str | Path) -> bool:
    """Whether ``path`` names something, False for a name the system cannot even look up (too long, a NUL
    byte, a part that is not a folder): a user's text is a name, never a crash."""
    try:
        return os.path.exists(path)
    except (OSError, ValueError):
        return False


def _size(n: int) -> str:
    return f"{n / MiB:.0f} MiB" if n >= MiB else f"{n} bytes"


def check_input(path: str | Path, kind: str) -> Path:
    """``path`` as a regular file of at most ``INPUT_LIMITS[kind]`` bytes, or a clear error."""
    src = str(path)
    p = Path(path)
    try:
        st = os.stat(p)
    except FileNotFoundError:
        raise UserInputError("file not found", source=src) from None
    except NotADirectoryError:
        raise UserInputError("file not found (a part of the path is not a folder)", source=src) from None
    except OSError as exc:
        raise UserInputError(f"cannot read ({exc.strerror})", source=src) from None
    if stat.S_ISDIR(st.st_mode):
        raise UserInputError(f"is a folder, expected a {kind} file", source=src)
    if not stat.S_ISREG(st.st_mode):
        raise UserInputError(f"not a regular file (a device, pipe or socket), expected a {kind} file", source=src)
    limit = INPUT_LIMITS[kind]
    if st.st_size > limit:
        raise UserInputError(f"{_size(st.st_size)}, larger than a {kind} file may be", source=src,
                             allowed=f"at most {_size(limit)}")
    return p


def read_input(path: str | Path, kind: str) -> bytes:
    """The bytes of a checked input (never more than its kind's limit, even if it grows meanwhile)."""
    p = check_input(path, kind)
    limit = INPUT_LIMITS[kind]
    try:
        with p.open("rb") as fh:
            data = fh.read(limit + 1)
    except OSError as exc:
        raise UserInputError(f"cannot read ({exc.strerror})", source=str(path)) from None
    if len(data) > limit:
        raise UserInputError(f"larger than a {kind} file may be", source=str(path), allowed=f"at most {_size(limit)}")
    return data


def _writable_folder(folder: Path, field: str) -> None:
    if not folder.exists():
        raise UserInputError(f"folder {str(folder)!r} does not exist", field=field,
                             allowed="a path in an existing folder")
    if not folder.is_dir():
        raise UserInputError(f"{str(folder)!r} is not a folder", field=field, allowed="a path in an existing folder")
    try:
        fd, probe = tempfile.mkstemp(prefix=".tractionosc-probe.", dir=folder)
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        raise UserInputError(f"cannot write in folder {str(folder)!r} ({exc.strerror})", field=field) from None


def _replaceable(target: Path) -> str | None:
    """Why ``target`` may not be replaced (None: it may)."""
    try:
        st = os.lstat(target)
    except (FileNotFoundError, NotADirectoryError):  # a missing file, or a parent that is not a folder (said next)
        return None
    except OSError as exc:
        return exc.strerror
    if stat.S_ISREG(st.st_mode):
        return None
    if stat.S_ISDIR(st.st_mode):
        return "is a folder"
    if stat.S_ISLNK(st.st_mode):
        return "is a symbolic link"
    return "is a device, pipe or socket, not a regular file"


def _refuse_unless_replaceable(target: Path, field: str = "--out") -> None:
    reason = _replaceable(target)
    if reason:
        raise UserInputError(f"{str(target)!r} {reason}", field=field, allowed="a new file or a regular file to replace")


def check_output(path: str | Path, *, suffixes: Iterable[str] | None = None, field: str = "--out") -> Path:
    """``path`` as a file this command may write (see the module docstring), checked before any work."""
    p = Path(path)
    if suffixes is not None:
        allowed = tuple(suffixes)
        if p.suffix.lower() not in allowed:
            raise UserInputError(f"{str(p)!r} has the suffix {p.suffix or 'none'!r}", field=field,
                                 allowed=", ".join(allowed))
    _refuse_unless_replaceable(p, field)
    _writable_folder(Path(os.path.abspath(p)).parent, field)
    return p


def check_output_folder(path: str | Path, *, field: str = "--out") -> Path:
    """A folder to write into: an existing folder, or a new one in an existing writable folder."""
    p = Path(path)
    if p.exists() and not p.is_dir():
        raise UserInputError(f"{str(p)!r} exists and is not a folder", field=field, allowed="a folder")
    _writable_folder(p if p.is_dir() else Path(os.path.abspath(p)).parent, field)
    return p


@contextlib.contextmanager
def atomic_path(target: str | Path) -> Iterator[Path]:
    """Yield a temporary path beside ``target``; on success it is renamed to ``target``.

    The target's folder must exist (see :func:`check_output`); the rename happens only over nothing
    or over a regular file.
    """
    target = Path(target)
    _refuse_unless_replaceable(target)
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".part" + target.suffix, dir=target.parent)
    except OSError as exc:
        raise UserInputError(f"cannot write in folder {str(target.parent)!r} ({exc.strerror})", field="--out") from None
    os.close(fd)
    tmp_path = Path(tmp)
    try:
        with temporary(tmp_path):
            yield tmp_path
            with committing():  # never renamed after a signal's clean-up has begun (tractionosc.interrupts)
                _refuse_unless_replaceable(target)  # checked again: the target may have changed while we worked
                os.replace(tmp_path, target)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            tmp_path.unlink()
        raise


def write_text_atomic(target: str | Path, text: str) -> Path:
    """Write ``text`` to ``target`` atomically (UTF-8)."""
    with atomic_path(target) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return Path(target)


@contextlib.contextmanager
def deferred_interrupts() -> Iterator[None]:
    """Hold SIGINT and SIGTERM while a C library writes, and raise them when it is done.

    An interrupt raised inside an HDF5 call can leave the library holding its lock, and the clean-up
    that follows then waits for it for ever (seen: a Ctrl-C during a 32 MB netCDF write, asleep in a
    futex for 14 min). Held, the write finishes (a fraction of a second for the sizes the limits
    allow), then the interrupt is raised and the temporary file removed.
    """
    import signal
    import threading

    if threading.current_thread() is not threading.main_thread():
        yield
        return
    pending: list[int] = []

    def hold(signum, frame):
        pending.append(signum)

    old = {sig: signal.signal(sig, hold) for sig in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield
    finally:
        for sig, handler in old.items():
            signal.signal(sig, handler)
        if pending:
            if pending[0] == signal.SIGINT:
                raise KeyboardInterrupt
            raise Terminated()


def strict_json(data: Any) -> Any:
    """``data`` with every NaN or infinite float replaced by None (JSON has no NaN: null where a value is
    undefined), numpy scalars and arrays as Python values; walked without recursion."""
    import math

    import numpy as np

    def clean(v: Any) -> tuple[Any, bool]:
        if isinstance(v, (bool, np.bool_)):
            return bool(v), False
        if isinstance(v, (float, np.floating)):
            return (float(v) if math.isfinite(v) else None), False
        if isinstance(v, np.integer):
            return int(v), False
        if isinstance(v, np.ndarray):
            return v.tolist(), True
        if isinstance(v, tuple):
            return list(v), True
        return v, isinstance(v, (dict, list))

    root, walk = clean(data)
    holder = [root]
    stack = [(holder, 0)] if walk else []
    while stack:
        parent, key = stack.pop()
        value = parent[key]
        if isinstance(value, dict):
            value = parent[key] = dict(value)
            items = list(value.items())
        else:
            value = parent[key] = list(value)
            items = list(enumerate(value))
        for k, v in items:
            cleaned, deeper = clean(v)
            value[k] = cleaned
            if deeper:
                stack.append((value, k))
    return holder[0]
