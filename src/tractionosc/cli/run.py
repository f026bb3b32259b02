"""Running: the main job, a simulation, an FMU export."""

from __future__ import annotations

from pathlib import Path
from typing import List, Optional

import typer

from ..errors import UserInputError
from .common import app, JSON_HELP, PARAMS_HELP, print_json, key_values


@app.command()
def reproduce(out: Path = typer.Option(Path("report"), "--out", help="Folder of the report."),
              progress: bool = typer.Option(True, "--progress/--no-progress", help="Show a progress bar."),
              processes: Optional[int] = typer.Option(None, "--processes", help="1: every section in this process; "
                                                      "2: the bus's sections in a second one (the default where "
                                                      "there are two cores or more). The report is the same."),
              as_json: bool = typer.Option(False, "--json", help=JSON_HELP)) -> None:
    """Run the main job on the shipped defaults and write summary.md, index.html (interactive, self-contained) and
    the figures into the report folder."""
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

    from ..io_utils import check_output_folder
    from ..reproduce import check_processes, run_reproduce

    check_processes(processes)
    check_output_folder(out)
    if progress and not as_json:
        with Progress(TextColumn("{task.description:<40}"), BarColumn(), TextColumn("{task.completed}/{task.total}"),
                      TimeElapsedColumn(), transient=False) as bar:
            task = bar.add_task("reproduce", total=None)

            def report(label: str, done: int, total: int) -> None:
                bar.update(task, description=label, completed=done, total=total)

            result = run_reproduce(out, progress=report, processes=processes)
    else:
        result = run_reproduce(out, processes=processes)
    if as_json:
        print_json({"outdir": str(result.outdir), "summary": str(result.summary), "html": str(result.html),
                     "figures": [str(p) for p in result.figures], "seconds": result.seconds})
    else:
        typer.echo(f"report: {result.summary} and {result.html} ({len(result.figures)} figures, {result.seconds:.1f} s)")


@app.command()
def simulate(config: str = typer.Argument(..., help="A bus scenario (id from `tractionosc scenarios list`, or a "
                                                     "scenario TOML file with [scenario]) or an oscillator run file "
                                                     "(TOML with [model], [friction], [initial], [run])."),
             out: Path = typer.Option(..., "--out", help="netCDF file to write (written atomically)."),
             set_: List[str] = typer.Option([], "--set", help="Bus scenarios: override a parameter KEY=VALUE "
                                                              "(units allowed, e.g. vehicle.mass=\"19 t\"), repeatable."),
             params: Optional[Path] = typer.Option(None, "--params", help=PARAMS_HELP),
             t_end: Optional[float] = typer.Option(None, "--t-end", help="Override the end time (s)."),
             progress: bool = typer.Option(True, "--progress/--no-progress", help="Show a progress bar (bus runs)."),
             as_json: bool = typer.Option(False, "--json", help="Print a JSON summary of the run.")) -> None:
    """Simulate a bus scenario (SPEC §6.1, results in the §9.1 schema) or an oscillator run file."""
    from ..bus.api import is_scenario, simulate_scenario
    from ..io_utils import NETCDF_SUFFIXES, check_output
    from ..simulate.api import simulate_file

    check_output(out, suffixes=NETCDF_SUFFIXES)
    if is_scenario(config):
        overrides = key_values(set_, "--set")
        if progress and not as_json:
            from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

            with Progress(TextColumn("{task.description}"), BarColumn(), TextColumn("{task.completed:.1f}/{task.total:.1f} s"),
                          TimeElapsedColumn(), transient=True) as bar:
                task = bar.add_task(f"simulate {config}", total=1.0)
                summary = simulate_scenario(config, out, overrides=overrides, t_end=t_end, params_file=params,
                                            progress=lambda t, total: bar.update(task, completed=t, total=total))
        else:
            summary = simulate_scenario(config, out, overrides=overrides, t_end=t_end, params_file=params)
        if as_json:
            print_json(summary)
        else:
            typer.echo(f"{summary['out']}: {summary['scenario']}, {summary['samples']} samples to "
                       f"t = {summary['t_final']:.2f} s ({summary['steps']} steps, {summary['wall_seconds']:.2f} s)")
            for wheel, row in summary["damage_per_km"].items():
                parts = ", ".join(f"{c} {v:.3g}" for c, v in row.items() if v is not None)
                if parts:
                    typer.echo(f"  damage per km, {wheel}: {parts} (tractionosc damage {summary['out']})")
        return
    from ..io_utils import path_exists

    if not path_exists(config):
        from ..bus.scenario import scenario_ids

        raise UserInputError(f"no scenario or file named {config!r}", allowed="a run file or a scenario: "
                             + ", ".join(scenario_ids()))
    if set_ or params is not None:
        option = "--set" if set_ else "--params"
        raise UserInputError(f"{option} applies to bus scenarios only; edit the run file instead", field=option)
    summary = simulate_file(Path(config), out, t_end=t_end)
    if as_json:
        print_json(summary)
    else:
        typer.echo(f"{summary['out']}: {summary['samples']} samples of {', '.join(summary['states'])} "
                   f"({summary['solver']}, {summary['steps']} steps, {summary['wall_seconds']:.2f} s)")


@app.command("export-fmu")
def export_fmu_cmd(config: Path = typer.Argument(..., help="Run file of simulate (belt oscillator, traction, braking, "
                                                        "complex, locked-wheel; any §2 law) or a user system file."),
                   out: Path = typer.Option(..., "--out", help="The FMU to write (.fmu)."),
                   as_json: bool = typer.Option(False, "--json", help=JSON_HELP)) -> None:
    """Export the model of CONFIG as an FMI 2.0 FMU (Model Exchange and Co-Simulation) compiled to native code:
    the file's values are the parameters' and states' start values; the exact stick-slip switch becomes state
    events."""
    from ..fmu import export_fmu

    result = export_fmu(config, out)
    if as_json:
        print_json(result.summary())
    else:
        s = result.summary()
        typer.echo(f"{s['out']}: FMI 2.0 ME + CS for {s['platform']}, {len(s['states'])} states, {len(s['outputs'])} "
                   f"outputs, {len(s['parameters'])} parameters, stick-slip: {s['stick_slip']}")
