"""Studies over many runs: sweeps and design maps."""

from __future__ import annotations

import math
from pathlib import Path
from typing import List, Optional

import typer

from .. import checks
from ..errors import UserInputError
from .common import app, JSON_HELP, print_json, key_values


@app.command()
def sweep(target: str = typer.Argument(..., help="A bus scenario (id or file), an oscillator run file, or a sweep "
                                               "file (TOML: base run file, [grid] or [[cases]], [sweep])."),
          grid: List[str] = typer.Option([], "--grid", help="KEY=LO:HI:N (N values, units allowed) or KEY=A,B,C; "
                                                            "repeat for the cartesian product."),
          cases: Optional[Path] = typer.Option(None, "--cases", help="Cases file: CSV (header of keys) or TOML "
                                                                     "[[cases]]."),
          set_: List[str] = typer.Option([], "--set", help="Bus scenarios: a parameter KEY=VALUE held in every case."),
          params: Optional[Path] = typer.Option(None, "--params", help="Bus scenarios: parameter file laid over the "
                                                                       "preset."),
          t_end: Optional[float] = typer.Option(None, "--t-end", help="End time of every run [s]."),
          at: float = typer.Option(0.0, "--at", help="Bus scenarios: time of the operating point of the drive-line "
                                                     "modes [s]."),
          closed_loop: bool = typer.Option(False, "--closed-loop", help="Bus scenarios: drive-line modes of the "
                                                                        "closed loop (controllers in it)."),
          out: Path = typer.Option(..., "--out", help="The store (a folder: one Parquet file per case, kept as "
                                                      "each finishes), or one table written at the end (.nc, "
                                                      ".parquet; `tractionosc table` exports a store)."),
          resume: bool = typer.Option(False, "--resume", help="Continue the study in --out: compute only the "
                                                              "missing cases."),
          scheduler: str = typer.Option("processes", "--scheduler", help="processes (local, no extra), local "
                                                                         "(a Dask LocalCluster) or tcp://HOST:PORT."),
          workers: Optional[int] = typer.Option(None, "--workers", help="Processes or Dask workers (default: all "
                                                                        "cores; a sweep file's own setting)."),
          progress: bool = typer.Option(True, "--progress/--no-progress", help="Show a progress bar."),
          as_json: bool = typer.Option(False, "--json", help="Print the table as JSON: one row per case, ordered "
                                                             "by case.")) -> None:
    """Run a study — a scenario or run file over a grid or list of cases — in parallel, each case stored as it
    finishes; --resume continues a killed sweep."""
    import os

    from ..io_utils import check_output
    from ..sweeps import read_summary
    from ..sweeps.api import is_sweep_file, plan_study

    checks.count(workers, "--workers")  # 0 is no default: refused before it becomes one below
    table = out.suffix.lower() in (".nc", ".parquet")
    if table:
        if resume:
            raise UserInputError("a table is written once every case has run; --resume continues a store folder",
                                 field="--resume", allowed="--out FOLDER (a store) with --resume")
        check_output(out, suffixes=(".nc", ".parquet"))
    if is_sweep_file(target) and table and not (grid or cases or set_ or params):
        from ..sweeps import run_sweep
        from ..sweeps.sweep_file import load_sweep

        plan = load_sweep(target)  # its own workers and save_runs
        with _case_bar(progress and not as_json, len(plan.cases)) as bar:
            run_sweep(plan, out, workers=workers, scheduler=scheduler, progress=lambda d, n: bar(d, 0, n, math.nan))
        rows = read_summary(out)
    else:
        from ..sweeps import run_study, run_to_table
        from ..sweeps.executors import check_scheduler

        check_scheduler(scheduler)
        study = plan_study(target, grids=grid, cases_file=cases, sets=key_values(set_, "--set"), t_end=t_end,
                           at=at, closed_loop=closed_loop, params_file=str(params) if params else None)
        n = workers or os.cpu_count() or 1
        with _case_bar(progress and not as_json, len(study.cases)) as bar:
            update = lambda p: bar(p.done, p.failed, p.total, p.seconds_left)  # noqa: E731
            rows = (run_to_table(study, out, scheduler=scheduler, workers=n, progress=update) if table else
                    run_study(study, out, scheduler=scheduler, workers=n, resume=resume, progress=update))
    if as_json:
        print_json(rows)
    else:
        failed = sum(r["status"] == "failed" for r in rows)
        typer.echo(f"{out}: {len(rows)} cases ({failed} failed)")


@app.command("table")
def table_cmd(store: Path = typer.Argument(..., help="A sweep store (the folder `sweep --out FOLDER` wrote)."),
              out: Path = typer.Option(..., "--out", help="The table: netCDF (.nc) or Parquet (.parquet)."),
              as_json: bool = typer.Option(False, "--json", help=JSON_HELP)) -> None:
    """Export a sweep store's finished cases as one table file (one row per case, the study's keys first)."""
    from ..io_utils import check_output
    from ..sweeps import export_table, read_summary

    check_output(out, suffixes=(".nc", ".parquet"))
    path = export_table(store, out)
    rows = read_summary(path)
    if as_json:
        print_json({"table": str(path), "cases": len(rows)})
    else:
        typer.echo(f"{path}: {len(rows)} cases")


def _case_bar(show: bool, total: int):
    """A context giving ``update(done, failed, total, seconds_left)``: a progress bar of cases, or nothing."""
    import contextlib

    if not show:
        return contextlib.nullcontext(lambda *a: None)

    @contextlib.contextmanager
    def bar():
        from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

        with Progress(TextColumn("{task.fields[text]}"), BarColumn(), TimeElapsedColumn(),
                      TextColumn("{task.fields[left]}")) as p:
            task = p.add_task("cases", total=total, text=f"0/{total} cases", left="")

            def update(done, failed, n, seconds_left):
                left = "" if math.isnan(seconds_left) else f"{seconds_left:,.0f} s left"
                p.update(task, completed=done, total=n, text=f"{done}/{n} cases, {failed} failed", left=left)

            yield update

    return bar()


@app.command("map")
def map_cmd(scenario: str = typer.Argument(..., help="Bus scenario (id or scenario file)."),
            x: str = typer.Option(..., "--x", help="Horizontal axis: KEY=LO:HI:N (units allowed)."),
            y: str = typer.Option(..., "--y", help="Vertical axis: KEY=LO:HI:N."),
            metric: str = typer.Option("band_amplitude", "--metric", help="What decides a safe cell: "
                                                                          "band_amplitude, drive_damping, zones or damage "
                                                                          "(reducer and shaft, per km)."),
            set_: List[str] = typer.Option([], "--set", help="A parameter KEY=VALUE held in every cell."),
            params: Optional[Path] = typer.Option(None, "--params", help="Parameter file laid over the preset."),
            t_end: Optional[float] = typer.Option(None, "--t-end", help="End time of every run [s]."),
            at: float = typer.Option(0.0, "--at", help="Time of the operating point of the linearisation [s]."),
            closed_loop: bool = typer.Option(False, "--closed-loop", help="Drive-line modes of the closed loop."),
            out: Path = typer.Option(..., "--out", help="The map (netCDF .nc)."),
            plot: Optional[Path] = typer.Option(None, "--plot", help="Also draw the map (.png, .svg, .pdf)."),
            scheduler: str = typer.Option("processes", "--scheduler", help="processes, local (Dask LocalCluster) "
                                                                           "or tcp://HOST:PORT."),
            workers: Optional[int] = typer.Option(None, "--workers", help="Processes or Dask workers (default: "
                                                                          "all cores)."),
            as_json: bool = typer.Option(False, "--json", help=JSON_HELP)) -> None:
    """A design map: SCENARIO over a grid of two parameters, each cell simulated and linearised; the safe region
    marked, the linear boundary (zero drive-line damping) beside the simulated amplitude."""
    import os

    from ..io_utils import check_output
    from ..simulate.results import write_netcdf
    from ..report.map_figures import plot_map
    from ..sweeps.maps import design_map, map_json

    checks.count(workers, "--workers")  # 0 is no default: refused before it becomes one below
    check_output(out, suffixes=(".nc",))
    if plot is not None:
        check_output(plot, suffixes=(".png", ".svg", ".pdf"), field="--plot")
    ds = design_map(scenario, x, y, metric=metric, sets=key_values(set_, "--set"), t_end=t_end, at=at,
                    closed_loop=closed_loop, params_file=str(params) if params else None, scheduler=scheduler,
                    workers=workers or os.cpu_count() or 1)
    write_netcdf(ds, out)
    if plot is not None:
        plot_map(ds, plot)
    if as_json:
        print_json(map_json(ds))
    else:
        safe = int(ds["safe"].values.sum())
        typer.echo(f"{out}: {ds.sizes['y']} × {ds.sizes['x']} cells, {safe} safe by {metric}")
