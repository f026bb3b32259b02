"""The bad-input corpus (tests/bad_inputs.py): every case one clean line, exit 2, nothing left, bounded time."""

from __future__ import annotations

import contextlib
import os
import re
import signal
import stat
from importlib import resources
from pathlib import Path

import pytest

from tractionosc.data import recording_path, tire_path

from .bad_inputs import CASES, NEEDLES

ROOT = Path(__file__).resolve().parents[1]
PLACES = {"{ex}": str(ROOT / "examples"), "{R}": str(recording_path("wheel_speeds.csv").parent),
          "{T}": str(tire_path("CityBus_Pac02Tire.tir").parent),
          "{P}": str(resources.files("tractionosc.params.presets"))}
TIME_LIMIT = 60  # s: a case that has not ended by then hangs


def _expand(text: str, tmp: Path) -> str:
    for key, value in PLACES.items():
        text = text.replace(key, value)
    return text.replace("{tmp}", str(tmp))


def _source(spec: str, tmp: Path) -> bytes:
    return Path(_expand(spec, tmp)).read_bytes()


def materialise(files: dict, tmp: Path) -> None:
    for name, content in files.items():
        path = tmp / name
        if isinstance(content, bytes):
            path.write_bytes(content)
        elif content == "@fifo":
            os.mkfifo(path)
        elif content == "@dir":
            path.mkdir()
        elif content == "@chardev":
            os.mknod(path, stat.S_IFCHR | 0o666, os.makedev(1, 3))  # like /dev/null, but ours to lose
        elif content.startswith("@sparse:"):
            with path.open("wb") as fh:
                fh.truncate(int(content.split(":")[1]))
        elif content.startswith("@copy:"):
            path.write_bytes(_source(content[6:], tmp))
        elif content.startswith("@truncate:"):
            src, n = content[10:].rsplit(":", 1)
            path.write_bytes(_source(src, tmp)[: int(n)])
        elif content.startswith("@flip:"):
            src, n = content[6:].rsplit(":", 1)
            data = bytearray(_source(src, tmp))
            mid = len(data) // 2
            for k in range(int(n)):
                data[mid + k] ^= 0xA5
            path.write_bytes(bytes(data))
        elif content.startswith("@edit:"):
            src, key, value = content[6:].rsplit(":", 2)
            text = _source(src, tmp).decode("latin-1")
            text, count = re.subn(rf"(?m)^{key}\s*=\s*\S+", f"{key} = {value}", text, count=1)
            assert count == 1, (src, key)
            path.write_text(text, encoding="latin-1")
        elif content.startswith("@replace:"):
            src, pattern, repl = content[9:].split(":", 2)
            text = _source(src, tmp).decode("utf-8")
            text, count = re.subn(f"(?m){pattern}", repl.replace("\\n", "\n"), text, count=1)
            assert count == 1, (src, pattern)
            path.write_text(text, encoding="utf-8")
        elif content == "@parquet-strings":
            pa = pytest.importorskip("pyarrow")
            import pyarrow.parquet as pq

            pq.write_table(pa.table({"time": [0.0, 0.1, 0.2], "a": ["x", "y", "z"]}), path)
        else:
            path.write_text(content, encoding="utf-8")


class Hang(Exception):
    pass


@contextlib.contextmanager
def time_limit(seconds: int):
    def on_alarm(signum, frame):
        raise Hang(f"no answer within {seconds} s")

    old = signal.signal(signal.SIGALRM, on_alarm)
    signal.alarm(seconds)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)


@pytest.mark.parametrize("cid,cls,args,files", CASES, ids=[c[0] for c in CASES])
def test_bad_input(cid, cls, args, files, tmp_path, cli):
    materialise(files, tmp_path)
    before = {p.name for p in tmp_path.iterdir()}
    with time_limit(TIME_LIMIT):
        result = cli(*[_expand(a, tmp_path) for a in args])
    lines = [line for line in result.err.splitlines() if line.strip()]
    assert result.code == 2, (result.code, result.err[-2000:])
    assert len(lines) == 1 and lines[0].startswith("tractionosc: error: "), result.err[-2000:]
    assert len(lines[0]) <= 2500, f"an error line of {len(lines[0])} characters"  # bounded (issue 30, item 5)
    assert "Traceback" not in result.err + result.out
    if cid in NEEDLES:
        assert NEEDLES[cid].lower() in lines[0].lower(), lines[0]
    assert {p.name for p in tmp_path.iterdir()} == before  # no file left, nothing replaced
    for name, content in files.items():  # inputs and special targets untouched
        if content == "@chardev":
            assert stat.S_ISCHR((tmp_path / name).stat().st_mode)
        elif content == "@fifo":
            assert stat.S_ISFIFO((tmp_path / name).stat().st_mode)


def test_the_corpus_covers_every_class_and_verb():
    classes = {c[1] for c in CASES}
    assert len(CASES) >= 150 and len(classes) >= 9
    verbs = {c[2][0] if c[2][0] not in ("laws", "tire", "params", "scenarios") else " ".join(c[2][:2]) for c in CASES}
    assert {"simulate", "modes", "sweep", "hopf", "cycles", "psd", "detect", "compare", "reproduce", "laws plot",
            "tire show", "tire eval", "tire plot", "params show"} <= verbs
