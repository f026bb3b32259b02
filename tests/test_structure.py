"""The house's walls, read from the source: what each layer may import (issue 29). farm-studio draws the same
graph; these tests keep it from drifting between its runs."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

import tractionosc

ROOT = Path(tractionosc.__file__).parent
#: Functions the report may take from below it: they format or select, they run nothing; and the modules it
#: writes its files and errors through.
REPORT_HELPERS = {"format_table", "format_optional", "driven_columns", "motor_of"}
REPORT_TOOLS = ("tractionosc.io_utils", "tractionosc.errors")
#: Packages whose work is running models: the report takes their results, not the packages.
RUNNERS = ("simulate", "models", "integrators", "engine", "bus.twin", "bus.build", "bus.modes", "runs.twin_run", "sweeps",
           "analysis", "fatigue", "calibrate", "signals.detect", "signals.spectra")


def _module(path: Path, root: Path = ROOT) -> str:
    parts = list(path.relative_to(root.parent).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _imports(path: Path, root: Path = ROOT) -> list[tuple[str, str]]:
    """Every (module, name) the file imports, at any depth (function-local imports too); relative imports
    resolved."""
    here = _module(path, root)
    package = here if path.name == "__init__.py" else here.rsplit(".", 1)[0]
    found = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[:len(package.split(".")) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            found += [(target, a.name) for a in node.names]
        elif isinstance(node, ast.Import):
            found += [(a.name, "") for a in node.names]
    return found


def _files(under: str = "") -> list[Path]:
    return sorted((ROOT / under).rglob("*.py"))


def test_no_private_name_is_imported_across_modules():
    bad = [f"{_module(p)}: {target}.{name}" for p in _files() for target, name in _imports(p)
           if target.startswith("tractionosc") and name.startswith("_") and not name.startswith("__")]
    assert not bad, bad


def _report_violations(paths: list[Path], root: Path = ROOT) -> list[str]:
    bad = []
    for p in paths:
        for target, name in _imports(p, root):
            if not target.startswith("tractionosc") or target.startswith(("tractionosc.report",) + REPORT_TOOLS):
                continue
            inner = target[len("tractionosc."):]
            if any(inner == r or inner.startswith(r + ".") for r in RUNNERS):
                bad.append(f"{_module(p, root)} imports {target}")
            elif not (name[:1].isupper() or name in REPORT_HELPERS):
                bad.append(f"{_module(p, root)} imports the function {target}.{name}")
    return bad


def test_the_report_renders_what_it_is_handed():
    """The report's modules take result types, constants and formatting helpers from below, never a module that
    runs models; so a section cannot start an experiment of its own."""
    bad = _report_violations(_files("report"))
    assert not bad, bad


def test_a_section_that_runs_a_model_is_caught(tmp_path):
    """The rule above is not vacuous: a section that simulates, or that calls a study, fails it."""
    root = tmp_path / "tractionosc"
    fake = root / "report" / "x_section.py"
    fake.parent.mkdir(parents=True)
    fake.write_text("def x_section(figdir):\n    from ..simulate import simulate\n    from ..studies.paper import run_all\n")
    assert _report_violations([fake], root) == ["tractionosc.report.x_section imports tractionosc.simulate",
                                                "tractionosc.report.x_section imports the function "
                                                "tractionosc.studies.paper.run_all"]


def test_nothing_below_the_report_draws():
    """matplotlib and the report's figures are imported only by the report, the command line and the main job."""
    above = ("tractionosc.report", "tractionosc.cli", "tractionosc.reproduce")
    bad = [f"{_module(p)} imports {target}" for p in _files() for target, _ in _imports(p)
           if (target.startswith("matplotlib") or target.startswith("tractionosc.report"))
           and not _module(p).startswith(above)]
    assert not bad, bad


@pytest.mark.parametrize("path", _files("cli"), ids=lambda p: p.name)
def test_each_command_line_module_stays_small(path):
    assert len(path.read_text(encoding="utf-8").splitlines()) <= 300
