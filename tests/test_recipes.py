"""Issue 29, item 6: each recipe of docs/extending.md followed on a throwaway example, so that a recipe that goes
stale fails here. The examples are registered for the test only (monkeypatch puts every table back): a reader, a
verb, a suppression strategy, an integration method (the page's own file) and a controller.

Recipes followed elsewhere: a law — ``tests/test_law_contacts.py`` registers the page's ``UserCoulomb`` and the
conformance test runs over every registered law; ``tests/test_bus_controllers.py`` refuses an optional
controller without its conformance line; ``tests/test_integrators.py`` runs every row of the table of methods.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest

from .conftest import assert_one_line_error

DOC = (Path(__file__).resolve().parents[1] / "docs" / "extending.md").read_text(encoding="utf-8")


def _files_touched(section: str) -> int:
    """The number the page's section gives as "Files touched: **N**"."""
    part = DOC.split(f"## {section}", 1)[1].split("\n## ", 1)[0]
    return int(re.search(r"Files touched: \*\*(\d+)\*\*", part).group(1))


# ---- a reader: one class, one decorator -------------------------------------------------------------------
def test_a_reader_is_one_class_and_its_files_reach_every_verb_that_reads(monkeypatch, tmp_path, cli):
    from tractionosc.signals import readers
    from tractionosc.signals.readers import Reader, read_recording
    from tractionosc.signals.recording import Channel, Recording

    monkeypatch.setattr(readers, "READERS", dict(readers.READERS))

    @readers.register_reader
    class SemicolonReader(Reader):
        """A logger's export: ``time;name[unit];...`` with a decimal comma."""

        suffixes = (".sclog",)

        def read(self, path: Path, wanted, options) -> Recording:
            lines = path.read_text(encoding="utf-8").splitlines()
            names = lines[0].split(";")
            rows = np.array([[float(v.replace(",", ".")) for v in line.split(";")] for line in lines[1:]])
            channels = {}
            for k, head in enumerate(names[1:], start=1):
                name, unit = head.rstrip("]").split("[") if "[" in head else (head, "")
                channels[name] = Channel(name, rows[:, 0], rows[:, k], unit, str(path))
            return Recording(str(path), "semicolon log", channels)

    rng = np.random.default_rng(3)  # a logger's: jittered stamps, noise, a kN·m mean, oscillating from the start
    t = np.arange(0.0, 4.0, 0.005) + rng.uniform(-4e-4, 4e-4, 800)
    torque = 2000.0 + 300.0 * np.sin(2 * np.pi * 6.5 * t + 1.0) + rng.normal(0.0, 40.0, t.size)
    log = tmp_path / "drive.sclog"
    log.write_text("time;T_RL[N*m]\n" + "\n".join(f"{a:.3f};{b:.4f}".replace(".", ",") for a, b in zip(t, torque)),
                   encoding="utf-8")
    rec = read_recording(log, channels=["T_RL"])
    assert rec.format == "semicolon log"
    np.testing.assert_allclose(rec.channel("T_RL").values, torque, atol=1e-4)  # the four decimals written
    np.testing.assert_allclose(rec.channel("T_RL").time, t, atol=1e-3)
    result = cli("psd", log, "--channel", "T_RL", "--band", "3", "15", "--json")
    assert result.code == 0, result.err
    (spectrum,) = json.loads(result.out)
    assert spectrum["unit"] == "N*m" and abs(spectrum["peak_hz"] - 6.5) < spectrum["df"], spectrum
    assert _files_touched("6. Adding a recording format") == 1


# ---- a command-line verb: one function in its group's module ------------------------------------------------
def test_a_verb_is_one_function_and_gets_help_refusals_and_json(monkeypatch, cli):
    from tractionosc import checks
    from tractionosc.cli import common

    monkeypatch.setattr(common.app, "registered_commands", list(common.app.registered_commands))

    @common.app.command("recipe-period")
    def recipe_period(stiffness: float = common.typer.Option(..., "--stiffness", help="N/m"),
                      mass: float = common.typer.Option(1.0, "--mass", help="kg"),
                      as_json: bool = common.typer.Option(False, "--json", help=common.JSON_HELP)) -> None:
        """The natural period of a mass on a spring (a throwaway verb: docs/extending.md §4)."""
        checks.above(stiffness, 0.0, "--stiffness")
        period = 2 * np.pi * np.sqrt(mass / stiffness)
        if as_json:
            common.print_json({"period_s": period})
        else:
            common.typer.echo(f"{period:.6g} s")

    ok = cli("recipe-period", "--stiffness", "4", "--json")
    assert ok.code == 0 and json.loads(ok.out) == {"period_s": pytest.approx(np.pi)}
    assert cli("recipe-period", "--help").code == 0
    assert_one_line_error(cli("recipe-period", "--stiffness", "-1"))  # the API's check, the option named
    assert_one_line_error(cli("recipe-period", "--frobnicate"))
    assert _files_touched("4. Adding a command-line verb") == 1


# ---- a suppression strategy: one row of the table ----------------------------------------------------------
def test_a_suppression_strategy_is_one_row_and_is_measured_like_the_others(monkeypatch):
    """A passive strategy: twice the drive shafts' damping (a damper in the drive line)."""
    from tractionosc.studies import suppression

    monkeypatch.setitem(suppression.STRATEGIES, "shaft_damper", ({}, {"drive.shaft_damping": "600 N*m*s/rad"}))
    rows, off, on = suppression.comparison("straight-accel-dry", "shaft_damper", t_end=3.0, linearise=False)
    assert {r["wheel"] for r in rows} == {"RL", "RR"} and all(r["strategy"] == "shaft_damper" for r in rows)
    assert on.twin.params.values.drive.shaft_damping == 600.0 != off.twin.params.values.drive.shaft_damping
    assert all(r["band_amplitude_off"] > 0 and r["band_amplitude_on"] > 0 for r in rows)
    assert _files_touched("7. Adding a suppression strategy") == 1


# ---- an integration method: one file and its row ---------------------------------------------------------------
@pytest.fixture
def method_from_the_page(monkeypatch, tmp_path):
    """The page's Bogacki–Shampine file, imported from a temporary directory and added to the table (and the
    loop's text generated again with its copy); the table and the text are put back afterwards."""
    import importlib.util

    from tractionosc.integrators import assembly, methods

    part = DOC.split("## 5. Adding an integration method", 1)[1].split("\n## ", 1)[0]
    code = re.search(r"```python\n(.*?)```", part, re.S).group(1)
    path = tmp_path / "bs3.py"
    path.write_text("\n".join(line[3:] for line in code.splitlines()), encoding="utf-8")  # the list's indent
    spec = importlib.util.spec_from_file_location("bs3_from_the_page", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    monkeypatch.setattr(methods, "METHODS", (*methods.METHODS, module.METHOD))
    monkeypatch.setitem(methods.INDEX, module.METHOD.name, len(methods.METHODS) - 1)
    assembly.loop_source.cache_clear()
    yield module
    monkeypatch.undo()
    assembly.loop_source.cache_clear()


def test_an_integration_method_is_one_file_and_one_row(method_from_the_page):
    """Bogacki–Shampine 3(2) from the page: its tableau is of order 3 (2 embedded); at a fixed step it converges
    at order 3 with three evaluations a step; adaptive, it samples the harmonic oscillator on its dense output and
    locates an event there, through the engine's own settings."""
    import math

    from tractionosc.models.base import EventSpec
    from tractionosc.simulate import RunSettings, simulate
    from tractionosc.simulate.solvers import run_segment

    from .reference import problems

    m = method_from_the_page.METHOD
    tab = method_from_the_page.TABLEAU
    assert (tab.order(), tab.order(tab.embedded_weights()), tab.fsal, m.evaluations) == (3, 2, True, 3)
    model = problems.harmonic()
    comp = model.compile("smooth")

    def error_and_stats(h):
        seg = run_segment(comp, "bs3", 0.0, 2.0, np.array([1.0, 0.0]), model.parameter_vector(), rtol=1e-6,
                          atol=1e-9, max_step=math.inf, fixed_step=h, out_t=np.empty(1), out_y=np.empty((1, 2)),
                          sample_dt=1e9, k0=0)
        return abs(seg.y[0] - math.cos(2.0 * seg.t)) + abs(seg.y[1] + 2.0 * math.sin(2.0 * seg.t)), seg.stats

    errors = [error_and_stats(h)[0] for h in (0.02, 0.01, 0.005)]
    observed = [math.log2(e1 / e2) for e1, e2 in zip(errors, errors[1:])]
    assert all(abs(o - 3.0) < 0.25 for o in observed), observed
    nfev, accepted, rejected, njac = (int(v) for v in error_and_stats(0.01)[1])
    assert (accepted, rejected, njac, nfev) == (200, 0, 0, 1 + 3 * 200)

    model = problems.harmonic()  # a new one: the events are part of what is compiled
    model.events = (EventSpec("x_down", model.symbols["x"], -1, False),)
    ds = simulate(model, {"x": 1.0}, RunSettings(t_end=2.0, sample_rate=100, rtol=1e-9, atol=1e-12, solver="bs3"))
    assert list(ds.attrs["event_times"]) == pytest.approx([math.pi / 4], abs=1e-8)
    assert np.max(np.abs(ds.x.values - np.cos(2 * ds.time.values))) < 1e-7
    assert _files_touched("5. Adding an integration method") == 2


# ---- a controller: one module, its schema, one test line -------------------------------------------------------
PEDAL_CAP = '''"""A throwaway controller of the recipe: the motoring torque capped at a fraction of the pedal's."""
from __future__ import annotations

import numba as nb
import numpy as np
from pydantic import BaseModel

from tractionosc.bus.layout import TRACTION_FACTOR, named_indices, n_motors, signal
from tractionosc.params.fields import FROZEN


class PedalCap(BaseModel):
    model_config = FROZEN
    fraction: float = 0.5


NAME, ROLE, SECTION, Settings = "pedal_cap", "optional", None, PedalCap
STATES = ()
OUTPUTS = (("cap_factor", "", "1", "fraction of the motoring torque let through"),)
Q = named_indices("PedalCapParameters", (("FRACTION", 1),))


def parameter_block(settings, ctx):
    q = np.zeros(Q.SIZE)
    q[Q.FRACTION] = settings.fraction
    return q


@nb.njit(cache=False, inline="always")
def control(t, y, p, c, x, o, u, dy, out):
    f = p[c + Q.FRACTION]
    for j in range(n_motors(p)):
        k = signal(p, TRACTION_FACTOR, j)
        u[k] = u[k] * f
    out[o] = f
'''


@pytest.mark.slow
def test_a_controller_is_one_module_and_passes_the_conformance(monkeypatch, tmp_path):
    """The recipe's module, written outside the package and added to the registry: the one compiled chain runs
    it (a module of its own name: the chain's compile cache keys on the module names it imports), and the
    conformance test passes it with its one line — the driven wheels' torque changes with the cap on, and with
    ``fraction = 1`` the run is bit for bit the run without it."""
    import hashlib
    import importlib

    from tractionosc.bus import compiled, controllers

    from .test_bus_controllers import check_conformance

    name = f"pedal_cap_{hashlib.sha256(PEDAL_CAP.encode()).hexdigest()[:12]}"
    (tmp_path / f"{name}.py").write_text(PEDAL_CAP, encoding="utf-8")
    monkeypatch.syspath_prepend(str(tmp_path))
    module = importlib.import_module(name)
    extended = {**controllers.registry(), module.NAME: module}
    monkeypatch.setattr(controllers, "registry", lambda: extended)
    compiled.compiled.cache_clear()
    try:
        assert "pedal_cap" in controllers.optional_names() and "pedal_cap" in controllers.kinds()
        check_conformance("pedal_cap", ("straight-accel-dry", {"fraction": 1.0}))
    finally:
        compiled.compiled.cache_clear()
    assert _files_touched("2. Adding a controller") == 2
