"""``tractionosc reproduce``: the main job. Runs the analyses and writes ``report/``.

It draws every friction law of SPEC §2 with its example parameters, checks each law's defining
property numerically (the values go in the summary, measured, not copied), draws the Fx–κ / Fy–α
curves of every shipped tyre with its closed-form characteristics, and runs the oscillators of
§3 on the engine: the stick-slip period table (simulated, exact, paper), the Stribeck belt
oscillator's limit cycles and a sweep of their amplitude over belt speed, and the traction model;
then the analysis of §4: the paper's ten conclusions computed beside the rigorous answers, and the
stability chart of the belt oscillator with its Hopf points and cycle amplitudes; then the spectra
of a simulated run, the detector's zones on a simulated onset and a worked example on the shipped
recordings; then every bus scenario of §6.1 on the digital twin with its figures and the §6.2
table of what the paper says beside what the twin shows; then the suppression strategies measured
off and on, and under model error (issue 11); the design maps (issue 13); finally the twin calibrated to a road test with known hidden
values (issue 12).
"""

from __future__ import annotations

import importlib
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import numpy as np

from .data import shipped_tires, tire_path
from .errors import UserInputError
from .io_utils import write_text_atomic
from .laws import LAWS, MagicFormulaTire, make_law
from .report.figures import law_curve, plot_law, plot_tire

Progress = Callable[[str, int, int], None]
#: The report's sections after the laws and tyres, in order: the module of ``tractionosc.report`` that renders it
#: (its function has the same name), the study of ``tractionosc.studies`` that computes what it renders
#: (``module.function``) and the progress label (None: the study reports its progress, one scenario at a time).
SECTIONS = (("engine_section", "engine_demos.engine_demos", "simulation engine"),
            ("analysis_section", "belt_stability.belt_stability", "auto-oscillation analysis"),
            ("signals_section", "signal_demos.signal_demos", "recordings and detection"),
            ("bus_section", "bus_study.bus_study", None),
            ("selfexcitation_section", "selfexcitation.selfexcitation", "does the bus self-excite"),
            ("suppression_section", "suppression_study.suppression_study", "suppression strategies"),
            ("fatigue_section", "drive_line_damage.drive_line_damage", "drive-line fatigue"),
            ("maps_section", "design_maps.design_maps", "design maps"),
            ("calibration_section", "calibration_study.calibration_study", "calibration"))
#: The sections run in a second process while this one draws the laws and tyres and runs the engine's, the
#: analysis', the recordings', the fatigue's, the maps' and the calibration's sections (the last three load the
#: twin from the compile cache the second process wrote). Measured from empty caches: this process done at
#: 114 s, the second at 124 s (with the fatigue and the maps there too, this one waited 31 s at the end;
#: docs/decisions.md "One compiled chain").
SECOND_PROCESS = ("bus_section", "selfexcitation_section", "suppression_section")


@dataclass
class ReproduceResult:
    outdir: Path
    figures: list[Path] = field(default_factory=list)
    summary: Path | None = None
    html: Path | None = None
    seconds: float = 0.0


def law_checks(law) -> list[str]:
    """Measured checks of a law's defining property, as Markdown bullet text (the law's own
    :meth:`~tractionosc.laws.base.Law.self_check`)."""
    return law.self_check()


def run_reproduce(outdir: str | Path = "report", progress: Progress | None = None, *,
                  processes: int | None = None) -> ReproduceResult:
    """Write the report into ``outdir`` (``summary.md``, ``index.html``, ``figures/``); ``progress(label, done,
    total)`` is called as work proceeds (one call at a time, from this thread or from the thread that reads the
    second process). With ``processes`` 2 (the default where there are two cores or more) the sections of
    :data:`SECOND_PROCESS` run in a second, spawned process (:class:`tractionosc.processes.SecondProcess`: a
    script that calls this must guard its own work with ``if __name__ == "__main__":``, as for any
    ``multiprocessing`` spawn); 1 runs everything here. The report is the same either way."""
    from .report.interactive import collecting

    processes = check_processes(processes)
    with collecting() as specs:
        return _reproduce(outdir, progress, specs, processes)


def check_processes(processes: int | None) -> int:
    """The main job's number of processes: 1 or 2; None is 2 where there are two cores or more."""
    import os

    if processes is None:
        return 2 if (os.cpu_count() or 1) >= 2 else 1
    if isinstance(processes, bool) or processes not in (1, 2):
        raise UserInputError(f"got {processes!r}", field="--processes", allowed="1 or 2")
    return int(processes)


def run_section(name: str, figdir: Path) -> tuple[list[str], list[Path], dict[str, dict]]:
    """One section of :data:`SECTIONS` (in the second process): its lines, its figures and their interactive
    specifications; its progress is sent as the labels the caller ticks (:func:`tractionosc.processes.send`):
    ``bus <id>`` per scenario of the bus section, the section's label at its end."""
    from .processes import send
    from .report.interactive import collecting

    label = _labels()[name]
    with collecting() as specs:
        lines, figures = section(name, figdir, (lambda sid: send(f"bus {sid}")) if label is None else None)
        if label is not None:
            send(label)
    return lines, figures, specs


def section(name: str, figdir: Path, progress: Callable[[str], None] | None = None) -> tuple[list[str], list[Path]]:
    """One section of :data:`SECTIONS`: its study run (``progress(scenario)`` for the one that reports it), then
    rendered into ``figdir``; its lines and figures."""
    study = {render: run for render, run, _ in SECTIONS}[name]
    module, function = study.rsplit(".", 1)
    compute = getattr(importlib.import_module(f".studies.{module}", __package__), function)
    result = compute(progress=progress) if progress is not None else compute()
    render = getattr(importlib.import_module(f".report.{name}", __package__), name)
    return render(result, figdir)


def _labels() -> dict[str, str | None]:
    return {render: label for render, _, label in SECTIONS}


def _reproduce(outdir: str | Path, progress: Progress | None, specs: dict[str, dict],
               processes: int) -> ReproduceResult:
    from contextlib import nullcontext

    from .bus.scenario import paper_scenario_ids
    from .io_utils import check_output_folder
    from .processes import SecondProcess

    start = time.perf_counter()
    outdir = check_output_folder(outdir)
    figdir = outdir / "figures"
    figdir.mkdir(parents=True, exist_ok=True)
    result = ReproduceResult(outdir=outdir)
    total = len(LAWS) + len(shipped_tires()) + sum(label is not None for *_, label in SECTIONS) + 1 + len(paper_scenario_ids())
    done = 0
    ticking = threading.Lock()  # the second process's progress arrives on a thread of its own

    def tick(label: str) -> None:
        nonlocal done
        with ticking:
            done += 1
            if progress:
                progress(label, done, total)

    remote = [name for name, *_ in SECTIONS if name in SECOND_PROCESS] if processes > 1 else []
    with (SecondProcess([(__name__, "run_section", (name, figdir)) for name in remote],
                        on_message=tick) if remote else nullcontext()) as second:
        return _write(outdir, figdir, result, specs, second, remote, tick, start)


def _write(outdir: Path, figdir: Path, result: ReproduceResult, specs: dict[str, dict], second, remote: list[str],
           tick: Callable[[str], None], start: float) -> ReproduceResult:
    """The report: this process's part computed, the second process's (``remote`` sections) collected."""
    from .report.html import write_html

    families = sorted(LAWS)
    tires = shipped_tires()

    lines = ["# tractionosc report", "",
             "Generated by `tractionosc reproduce`. Source paper: A. V. Klimov et al., *Research into the "
             "Peculiarities of the Individual Traction Drive Nonlinear System Oscillatory Processes*, "
             "World Electr. Veh. J. 2023, 14, 316 (CC BY 4.0).", "",
             "## Friction and tyre laws (SPEC §2)", "",
             "Each law is drawn with its example parameters; the checks below are computed from the "
             "compiled law, not copied.", "",
             "| law | formula | example parameters | figure |", "|---|---|---|---|"]
    checks: list[str] = []
    for family in families:
        cls = LAWS[family]
        law = make_law(family, cls.example)
        path = plot_law(law, figdir / f"law-{family}.png")
        result.figures.append(path)
        params = ", ".join(f"{k} = {v}" for k, v in cls.example.items())
        lines.append(f"| `{family}` | {cls.summary.replace('|', '∣')} | {params} | ![{family}](figures/{path.name}) |")
        x, y = law_curve(law, *cls.example_range, n=5)
        if not np.all(np.isfinite(y)):
            raise RuntimeError(f"law {family} produced non-finite values")
        for text in law_checks(law):
            checks.append(f"- `{family}`: {text}")
        tick(f"law {family}")
    lines += ["", "Checks:", "", *checks, ""]

    lines += ["## Tyres (Magic Formula: forces and moments, the other slip zero)", "",
              "| file | format | F_z0 [N] | R0 [m] | μ_x peak | μ_y peak | K_xκ [N] | K_yα [N/rad] | σ_κ [m] | σ_α [m] |",
              "|---|---|---|---|---|---|---|---|---|---|"]
    for name in tires:
        tire = MagicFormulaTire(tire_path(name))
        s = tire.summary()
        path = plot_tire(tire, figdir / f"tire-{Path(name).stem}.png")
        result.figures.append(path)
        lines.append(f"| {name} | {s['format']} | {s['nominal_load_N']:.0f} | {s['unloaded_radius_m']:.3f} | "
                     f"{s['peak_mu_x']:.4f} | {s['peak_mu_y']:.4f} | {s['slip_stiffness_x_N']:.4g} | "
                     f"{s['cornering_stiffness_N_per_rad']:.4g} | {s['relaxation_length_x_m']:.3f} | "
                     f"{s['relaxation_length_y_m']:.3f} |")
        tick(f"tyre {name}")
    lines += [""] + [f"![{Path(p).stem}](figures/{Path(p).name})" for p in result.figures if "tire-" in p.name]
    lines.append("")
    done_here = {}
    for name, _, label in SECTIONS:  # this process's sections first, so that it never waits while it could work
        if name in remote:
            continue
        # the bus section ticks once per scenario
        done_here[name] = section(name, figdir, (lambda sid: tick(f"bus {sid}")) if label is None else None)
        if label is not None:
            tick(label)
    for name, *_ in SECTIONS:  # then the report in its order
        if name in remote:
            section_lines, section_figures, section_specs = second.result(remote.index(name))
            specs.update(section_specs)
        else:
            section_lines, section_figures = done_here[name]
        lines += section_lines
        result.figures += section_figures
    result.seconds = time.perf_counter() - start
    lines += ["", f"Report written in {result.seconds:.1f} s.", ""]
    text = "\n".join(lines)
    result.summary = write_text_atomic(outdir / "summary.md", text)
    result.html = write_html(outdir / "index.html", text, specs)
    tick("summary")
    return result
