"""The bus twin's analyses of a run: modes, the nature of its zones, suppression compared."""

from __future__ import annotations

from pathlib import Path
from typing import List, Optional

import typer

from .common import app, JSON_HELP, PARAMS_HELP, print_json, key_values


@app.command()
def modes(scenario: str = typer.Argument(..., help="Bus scenario id or scenario TOML file."),
          at: float = typer.Option(0.0, "--at", help="Time (s) of the operating point; the scenario is run up to it."),
          set_: List[str] = typer.Option([], "--set", help="Override a parameter KEY=VALUE (units allowed), repeatable."),
          params: Optional[Path] = typer.Option(None, "--params", help=PARAMS_HELP),
          oscillatory: bool = typer.Option(False, "--oscillatory", help="Only modes with a non-zero frequency."),
          closed_loop: bool = typer.Option(False, "--closed-loop", help="Linearise plant and controllers together "
                                           "(default: the plant with the controllers' signals held, the open loop); "
                                           "with a sampled controller, the sampled-data loop's one-tick map."),
          along: Optional[int] = typer.Option(None, "--along", help="Instead of one operating point, N spread over "
                                              "the run: at each the least damped drive-line, axle and any mode."),
          as_json: bool = typer.Option(False, "--json", help=JSON_HELP)) -> None:
    """Linearise the bus twin at an operating point and print its modes (frequency, damping, dominant states),
    of the open loop or, with --closed-loop, of plant and controllers together; with --along N, the least damped
    modes at N points along the run."""
    from ..bus.api import scenario_damping_along, scenario_modes

    if along is not None:
        rows = scenario_damping_along(scenario, points=along, overrides=key_values(set_, "--set"),
                                      params_file=params, closed_loop=closed_loop)
        if as_json:
            print_json(rows)
            return
        typer.echo(f"least damped modes of the {'closed' if closed_loop else 'open'} loop along the run")
        typer.echo(f"{'t [s]':>7} {'vx [m/s]':>9} {'slip':>14}   {'drive line':<22} {'axle':<22} any")
        for r in rows:
            cells = []
            for key in ("drive_line", "axle", "any"):
                m = r[key]
                cells.append("—" if m is None else f"{m['damping_ratio']:+.3f} at {m['frequency_hz']:.2f} Hz")
            slip = "/".join(f"{s:.3f}" for s in r["slip"])
            any_ = r["any"]
            states = f" ({', '.join(any_['dominant_states'][:2])})" if any_ else ""
            typer.echo(f"{r['t']:7.2f} {r['vx']:9.2f} {slip:>14}   {cells[0]:<22} {cells[1]:<22} {cells[2]}{states}")
        return
    rows = scenario_modes(scenario, at=at, overrides=key_values(set_, "--set"), params_file=params,
                          closed_loop=closed_loop)
    if oscillatory:
        rows = [r for r in rows if r["frequency_hz"] > 0]
    if as_json:
        print_json([{k: r[k] for k in ("frequency_hz", "damping_ratio", "dominant_states", "loop", "drive_line")}
                     for r in rows])
        return
    loop = rows[0]["loop"] if rows else ("closed" if closed_loop else "open")
    typer.echo(f"modes of the {loop} loop at t = {at:g} s"
               + (" (the control unit's one-tick map, λ = ln μ / T)" if loop == "sampled-data" else ""))
    for r in rows:
        typer.echo(f"{r['frequency_hz']:8.3f} Hz  damping {r['damping_ratio']:+7.3f}  {', '.join(r['dominant_states'])}")


@app.command()
def nature(scenario: str = typer.Argument(..., help="Bus scenario id or scenario TOML file."),
           set_: List[str] = typer.Option([], "--set", help="Override a parameter KEY=VALUE (units allowed), repeatable."),
           params: Optional[Path] = typer.Option(None, "--params", help=PARAMS_HELP),
           as_json: bool = typer.Option(False, "--json", help=JSON_HELP)) -> None:
    """Say of every oscillation zone of a bus run whether it is self-excited, forced or transient, with the
    evidence: the wheel torque's envelope (what a recording would say), the closed-loop drive-line damping at
    the zone, and the same run on a flat road."""
    from ..studies.api import scenario_zone_natures

    rows = scenario_zone_natures(scenario, overrides=key_values(set_, "--set"), params_file=params)
    if as_json:
        print_json(rows)
        return
    if not rows:
        typer.echo("no oscillation zone")
    for r in rows:
        e = r["nature_evidence"]
        zeta = "none" if e["closed_loop_damping"] is None else f"{e['closed_loop_damping']:.3f}"
        typer.echo(f"{r['wheel']} {r['start_s']:.2f}–{r['end_s']:.2f} s, {r['frequency_hz']:.3g} Hz: {r['nature']} "
                   f"(signal {e['signal']}, envelope contrast {e['signal_evidence']['contrast']:.2f}; closed-loop "
                   f"drive-line damping {zeta}; flat road {e['smooth_road_amplitude_Nm']:.0f} of "
                   f"{e['rough_road_amplitude_Nm']:.0f} N·m)")


@app.command()
def suppress(scenarios: Optional[List[str]] = typer.Argument(None, help="Bus scenario ids or files (default: every "
                                                                       "shipped scenario)."),
             strategy: List[str] = typer.Option([], "--strategy", help="active_damping, inertia_decoupling "
                                                "(active damping with the rotor following the wheel), "
                                                "drivability_filter (the pedal shaped), combined (the three), "
                                                "regen_limiter or traction_control (the PI slip controller against "
                                                "the threshold map); repeatable (default: all)."),
             set_: List[str] = typer.Option([], "--set", help="Override a parameter KEY=VALUE in both runs (units "
                                                              "allowed), repeatable."),
             params: Optional[Path] = typer.Option(None, "--params", help=PARAMS_HELP),
             t_end: Optional[float] = typer.Option(None, "--t-end", help="Override the end time (s)."),
             linearise: bool = typer.Option(True, "--linearise/--no-linearise", help="Add the linearised loop's "
                                            "drive-line damping and gain margin (5 s into each run)."),
             natures: bool = typer.Option(True, "--natures/--no-natures", help="Add the figures by nature: the "
                                          "zones' amplitude split into self-excited, forced and transient, the "
                                          "least closed-loop drive-line and axle damping along each run, the ringing "
                                          "after every torque step, the torque reserve taken and the headroom left "
                                          "(each run also on a flat road)."),
             progress: bool = typer.Option(True, "--progress/--no-progress", help="Show a progress bar."),
             as_json: bool = typer.Option(False, "--json", help=JSON_HELP)) -> None:
    """Run each scenario with each suppression strategy off and on; print, per driven wheel, the 3-15 Hz band
    amplitude of the wheel torque off/on and its reduction, the oscillation zones, and the costs (final speed,
    time to 30 km/h, stopping distance, energy, peak torque and torque rate); then, by nature, the zones'
    amplitude (self-excited, forced, transient), the damping along the run, the ringing after torque steps
    (peak-to-peak, overshoot, 10 % settling time) and the torque reserve (docs/validation-suppression.md)."""
    from ..studies.api import suppress_scenarios
    from ..studies.suppression import STRATEGIES, table

    kwargs = dict(overrides=key_values(set_, "--set"), params_file=params, t_end=t_end, linearise=linearise,
                  natures=natures)
    if progress and not as_json:
        from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

        from ..bus.scenario import scenario_ids

        total = len(scenarios or scenario_ids()) * len(strategy or STRATEGIES)
        with Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn(),
                      transient=True) as bar:
            task = bar.add_task("suppress", total=total)
            rows = suppress_scenarios(scenarios, strategy, **kwargs,
                                      progress=lambda sid, name: bar.update(task, advance=1,
                                                                            description=f"{sid} {name}"))
    else:
        rows = suppress_scenarios(scenarios, strategy, **kwargs)
    if as_json:
        print_json(rows)
        return
    for line in table(rows):
        typer.echo(line)
