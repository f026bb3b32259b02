"""Shared fixtures: shipped tyre files and an in-process CLI runner."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import pytest

from tractionosc.cli import main
from tractionosc.data import shipped_tires, tire_path

TIRES = [tire_path(n) for n in shipped_tires()]
#: the shipped MF 5.x / 5.2 / PAC2002 files: what laws/pacejka/formulas.py (the twin's MF 5.2 kernel) evaluates
TIRES52 = [p for p in TIRES if not p.name.startswith("bus_mf6")]


@dataclass
class CliResult:
    code: int
    out: str
    err: str


@pytest.fixture
def cli(capsys):
    def run(*args: str) -> CliResult:
        code = main([str(a) for a in args])
        captured = capsys.readouterr()
        return CliResult(code, captured.out, captured.err)

    return run


@pytest.fixture(params=TIRES, ids=[p.name for p in TIRES])
def tir_path(request) -> Path:
    return request.param


@pytest.fixture(params=TIRES52, ids=[p.name for p in TIRES52])
def tir52_path(request) -> Path:
    return request.param


def assert_one_line_error(result: CliResult) -> None:
    assert result.code == 2, (result.code, result.out, result.err)
    lines = [l for l in result.err.splitlines() if l.strip()]
    assert len(lines) == 1, result.err
    assert lines[0].startswith("tractionosc: error: ")
    assert "Traceback" not in result.err


@pytest.fixture(scope="session")
def reproduced(tmp_path_factory):
    """One run of the main job for the whole session: ``(ReproduceResult, progress calls)``."""
    from tractionosc.reproduce import run_reproduce

    calls: list[tuple] = []
    result = run_reproduce(tmp_path_factory.mktemp("reproduce") / "report", progress=lambda *a: calls.append(a))
    return result, calls
