"""Calibration of the twin to a recording or to reported targets."""

from __future__ import annotations

from pathlib import Path
from typing import List, Optional

import typer

from .recordings import DBC_HELP, MAP_HELP, RECORDING_HELP
from .common import app, JSON_HELP, PARAMS_HELP, print_json, key_values


@app.command()
def calibrate(recording: Optional[Path] = typer.Argument(None, help=RECORDING_HELP + " Or give --targets."),
              targets: Optional[str] = typer.Option(None, "--targets", help="Fit to reported features instead of a "
                                                    "recording: a targets file (TOML) or a shipped name ("
                                                    "klimov-2023, the paper's road tests)."),
              scenario: Optional[str] = typer.Option(None, "--scenario", help="Bus scenario id or file whose run the "
                                                     "recording is of (a recording only)."),
              free: List[str] = typer.Option([], "--free", help="A parameter to fit, KEY or KEY=LOW:HIGH (units "
                                                                "allowed; default 0.5x to 2x its value, or the targets "
                                                                "file's [free] table), repeatable."),
              channel_map: Optional[Path] = typer.Option(None, "--map", help=MAP_HELP),
              dbc: Optional[Path] = typer.Option(None, "--dbc", help=DBC_HELP),
              set_: List[str] = typer.Option([], "--set", help="Override a parameter KEY=VALUE (units allowed), "
                                                               "repeatable."),
              params: Optional[Path] = typer.Option(None, "--params", help=PARAMS_HELP + " A preset name works "
                                                    "too (--params ebus-18t-calibrated)."),
              t_end: Optional[float] = typer.Option(None, "--t-end", help="Override the scenario's end time (s)."),
              band: Optional[tuple[float, float]] = typer.Option(None, "--band", help="LOW HIGH (Hz) of the spectra "
                                                                 "compared (default 2 20)."),
              max_evaluations: int = typer.Option(0, "--max-evaluations", help="Budget of twin evaluations (default "
                                                  "60 for a recording, 300 for targets)."),
              out: Optional[Path] = typer.Option(None, "--out", help="Write the fitted values as a parameter file "
                                                                     "(TOML) for --params."),
              explain: bool = typer.Option(False, "--explain", help="Also print which parameter moves which "
                                                                    "spectral feature (a recording only)."),
              progress: bool = typer.Option(True, "--progress/--no-progress", help="Show the fit's progress."),
              as_json: bool = typer.Option(False, "--json", help=JSON_HELP)) -> None:
    """Fit uncertain parameters of the bus twin so that its run of the scenario reproduces the recording's spectral
    shapes in the drive's band (or, with --targets, the features a report states); report standard errors,
    correlations and which parameters the data cannot determine."""
    from ..studies.calibrate import check_fit, fitted_toml
    from ..studies.calibrate import fit as run_fit
    from ..io_utils import check_output, write_text_atomic

    settings = dict(targets=targets, scenario=scenario, free=free, channel_map=channel_map, dbc=dbc, t_end=t_end,
                    band=band, max_evaluations=max_evaluations, explain=explain)
    check_fit(recording, **settings)  # what goes with what, before the output file is checked
    if out is not None:
        check_output(out, suffixes=(".toml",))
    settings.update(overrides=key_values(set_, "--set"), params_file=params)
    if progress and not as_json:
        from rich.progress import Progress, TextColumn, TimeElapsedColumn

        with Progress(TextColumn("{task.description}"), TimeElapsedColumn(), transient=True) as bar:
            task = bar.add_task("calibrate")
            fit = run_fit(recording, **settings,
                          progress=lambda k, cost: bar.update(task, description=f"run {k}, cost {cost:.4g}"))
    else:
        fit = run_fit(recording, **settings)
    if out is not None:
        write_text_atomic(out, fitted_toml(fit, str(recording if recording is not None else targets)))
    if as_json:
        print_json(fit.as_dict())
        return
    typer.echo(f"{fit.objective}; {'targets' if targets else 'channels'} {', '.join(fit.channels)}; cost "
               f"{fit.cost_initial:.4g} -> {fit.cost_final:.4g} in {fit.evaluations} runs")
    for p in fit.parameters:
        err = f" ± {p['stderr']:.3g}" if p["stderr"] is not None else ""
        flag = "" if p["identifiable"] else f"  NOT IDENTIFIABLE: {p['reason']}"
        typer.echo(f"{p['key']:<34} {p['value']:.5g}{err} {p['unit']}  (from {p['initial']:.5g}, range "
                   f"{p['low']:.4g}–{p['high']:.4g}){flag}")
    for row in fit.targets:
        typer.echo(f"  target {row['id']:<34} residual {row['residual_initial']:+.2f} -> {row['residual_final']:+.2f}"
                   " tolerances")
    for row in fit.sensitivity:
        typer.echo(f"  +10 % {row['parameter']:<30} {row['channel']:<18} peak {row['peak_shift_hz']:+.3f} Hz, "
                   f"RMS {100 * row['rms_change']:+.1f} %")
    if out is not None:
        typer.echo(f"written {out}")
