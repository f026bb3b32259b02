"""The ``tractionosc`` command. It parses arguments, calls the Python API and prints; no work of its own.

Every user error (bad file, key, value or argument, and a solver failure the user's data causes) ends
as one line on stderr, ``tractionosc: error: ...``, and exit status 2, never a traceback.
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path
from typing import Any, List, Optional

import typer
from typer.exceptions import TyperException

from .errors import AnalysisError, UserInputError

app = typer.Typer(name="tractionosc", no_args_is_help=True, add_completion=False, pretty_exceptions_enable=False,
                  rich_markup_mode=None,
                  help="Predict, simulate, detect and suppress friction-induced auto-oscillations in per-wheel "
                       "electric traction drives (reference vehicle: an 18 t electric city bus).")
params_app = typer.Typer(no_args_is_help=True, help="Parameter presets and files.")
laws_app = typer.Typer(no_args_is_help=True, help="Friction and tyre laws of SPEC §2.")
tire_app = typer.Typer(no_args_is_help=True, help="Magic Formula tyres from .tir files.")
app.add_typer(params_app, name="params")
app.add_typer(laws_app, name="laws")
scenarios_app = typer.Typer(no_args_is_help=True, help="Scenarios of the bus digital twin (SPEC §6.1).")
rig_app = typer.Typer(no_args_is_help=True, help="One subsystem of the bus twin on its test rig, against its "
                      "known answer (measured, expected, relative error).")
app.add_typer(rig_app, name="rig")
app.add_typer(tire_app, name="tire")
app.add_typer(scenarios_app, name="scenarios")

JSON_HELP = "Print machine-readable JSON on stdout."


def _print_json(data: Any) -> None:
    from .io_utils import strict_json

    typer.echo(json.dumps(strict_json(data), indent=2, allow_nan=False))


def _version_callback(value: bool) -> None:
    if value:
        from . import __version__

        typer.echo(f"tractionosc {__version__}")
        raise typer.Exit()


@app.callback()
def _root(version: bool = typer.Option(False, "--version", callback=_version_callback, is_eager=True,
                                       help="Print the version and exit.")) -> None:
    """tractionosc command line."""


def _key_values(items: List[str], option: str) -> dict[str, Any]:
    """``["a=1", "b=2 m/s"]`` → ``{"a": 1.0, "b": "2 m/s"}`` (numbers parsed, other text kept)."""
    out: dict[str, Any] = {}
    for item in items:
        key, sep, value = item.partition("=")
        key, value = key.strip(), value.strip()
        if not sep or not key:
            raise UserInputError(f"expected KEY=VALUE, got {item!r}", field=option)
        lowered = value.lower()
        if lowered in ("true", "false"):
            out[key] = lowered == "true"
            continue
        try:
            out[key] = int(value) if value.lstrip("+-").isdigit() else float(value)
        except ValueError:
            out[key] = value.strip("'\"")
    return out


def _figure_out(path: Optional[Path], field: str) -> Optional[Path]:
    """A figure path checked before any work (folder writable, target replaceable, a suffix matplotlib writes)."""
    from .io_utils import FIGURE_SUFFIXES, check_output

    return None if path is None else check_output(path, suffixes=FIGURE_SUFFIXES, field=field)



def _grid_values(text: Optional[str], option: str) -> list[float]:
    import numpy as np

    if text is None:
        return [0.0]
    parts = text.split(":")
    try:
        if len(parts) == 1:
            if not math.isfinite(float(parts[0])):
                raise ValueError
            return [float(parts[0])]
        if len(parts) != 3:
            raise ValueError
        start, stop, count = float(parts[0]), float(parts[1]), int(parts[2])
    except ValueError:
        raise UserInputError(f"cannot read {text!r}", field=option,
                             allowed="START:STOP:COUNT with numbers and an integer COUNT >= 1, or one number") from None
    if count < 1 or count > 100000 or not (np.isfinite(start) and np.isfinite(stop)):
        raise UserInputError(f"bad range {text!r}", field=option, allowed="finite START, STOP and 1 <= COUNT <= 100000")
    return [float(x) for x in np.linspace(start, stop, count)]


# ---- reproduce ------------------------------------------------------------------------------------
@app.command()
def reproduce(out: Path = typer.Option(Path("report"), "--out", help="Folder of the report."),
              progress: bool = typer.Option(True, "--progress/--no-progress", help="Show a progress bar."),
              as_json: bool = typer.Option(False, "--json", help=JSON_HELP)) -> None:
    """Run the main job on the shipped defaults and write summary.md, index.html (interactive, self-contained) and
    the figures into the report folder."""
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

    from .io_utils import check_output_folder
    from .reproduce import run_reproduce

    check_output_folder(out)
    if progress and not as_json:
        with Progress(TextColumn("{task.description:<40}"), BarColumn(), TextColumn("{task.completed}/{task.total}"),
                      TimeElapsedColumn(), transient=False) as bar:
            task = bar.add_task("reproduce", total=None)

            def report(label: str, done: int, total: int) -> None:
                bar.update(task, description=label, completed=done, total=total)

            result = run_reproduce(out, progress=report)
    else:
        result = run_reproduce(out)
    if as_json:
        _print_json({"outdir": str(result.outdir), "summary": str(result.summary), "html": str(result.html),
                     "figures": [str(p) for p in result.figures], "seconds": result.seconds})
    else:
        typer.echo(f"report: {result.summary} and {result.html} ({len(result.figures)} figures, {result.seconds:.1f} s)")


PARAMS_HELP = ("Parameter file (TOML) laid over the scenario's preset: a full preset or a partial one (its [axles] "
               "and [motors] replace the preset's whole); the scenario's [parameters] and --set apply on top.")


# ---- simulate -------------------------------------------------------------------------------------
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
    from .bus.api import is_scenario, simulate_scenario
    from .io_utils import NETCDF_SUFFIXES, check_output
    from .simulate.api import simulate_file

    check_output(out, suffixes=NETCDF_SUFFIXES)
    if t_end is not None and not (math.isfinite(t_end) and t_end > 0):
        raise UserInputError(f"must be a finite time > 0, got {t_end}", field="--t-end")
    if is_scenario(config):
        overrides = _key_values(set_, "--set")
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
            _print_json(summary)
        else:
            typer.echo(f"{summary['out']}: {summary['scenario']}, {summary['samples']} samples to "
                       f"t = {summary['t_final']:.2f} s ({summary['steps']} steps, {summary['wall_seconds']:.2f} s)")
            for wheel, row in summary["damage_per_km"].items():
                parts = ", ".join(f"{c} {v:.3g}" for c, v in row.items() if v is not None)
                if parts:
                    typer.echo(f"  damage per km, {wheel}: {parts} (tractionosc damage {summary['out']})")
        return
    from .io_utils import path_exists

    if not path_exists(config):
        from .bus.scenario import scenario_ids

        raise UserInputError(f"no scenario or file named {config!r}", allowed="a run file or a scenario: "
                             + ", ".join(scenario_ids()))
    if set_ or params is not None:
        option = "--set" if set_ else "--params"
        raise UserInputError(f"{option} applies to bus scenarios only; edit the run file instead", field=option)
    summary = simulate_file(Path(config), out, t_end=t_end)
    if as_json:
        _print_json(summary)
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
    from .fmu import export_fmu

    result = export_fmu(config, out)
    if as_json:
        _print_json(result.summary())
    else:
        s = result.summary()
        typer.echo(f"{s['out']}: FMI 2.0 ME + CS for {s['platform']}, {len(s['states'])} states, {len(s['outputs'])} "
                   f"outputs, {len(s['parameters'])} parameters, stick-slip: {s['stick_slip']}")


RIG_SCENARIO = typer.Option("straight-accel-dry", "--scenario", help="Scenario whose parameters the rig uses "
                                                                  "(road friction, tyre law, layout).")
RIG_SET = typer.Option([], "--set", help="Override a parameter KEY=VALUE (units allowed), repeatable.")
RIG_PARAMS = typer.Option(None, "--params", help="Parameter file laid over the scenario's preset.")
RIG_JSON = typer.Option(False, "--json", help="Print the result as JSON.")


def _quantity(value: Optional[str], kind: str, option: str) -> Optional[float]:
    from .units import to_si

    return None if value is None else to_si(value, kind, field=option)


def _rig(name: str, scenario: str, set_: List[str], params: Optional[Path], as_json: bool, **settings: Any) -> None:
    from .bus.api import run_rig

    result = run_rig(name, scenario=scenario, overrides=_key_values(set_, "--set"), params_file=params, **settings)
    if as_json:
        _print_json(result)
        return
    typer.echo(f"{result['rig']}: " + ", ".join(f"{k} {v}" for k, v in result["settings"].items()))
    for key, value in result["measured"].items():
        ref = result["expected"].get(key)
        tail = f"  expected {ref:.6g}  relative error {result['relative_error'][key]:.1e}" if ref is not None else ""
        typer.echo(f"  {key:<24} {value:.6g}{tail}")


@rig_app.command("wheel-drum")
def rig_wheel_drum(wheel: Optional[str] = typer.Option(None, "--wheel", help="Wheel FL FR RL RR (default: the "
                                                                               "first motor's)."),
                   speed: str = typer.Option("10 m/s", "--speed", help="Drum surface speed."),
                   load: str = typer.Option("50 kN", "--load", help="Vertical load on the wheel position."),
                   torque: Optional[str] = typer.Option(None, "--torque", help="Drive torque at the wheel."),
                   motor_torque: Optional[str] = typer.Option(None, "--motor-torque", help="Air-gap torque of the "
                                                              "wheel's motor (through reducer and drive line)."),
                   slip: Optional[float] = typer.Option(None, "--slip", help="Hold the wheel at this slip."),
                   duration: str = typer.Option("5 s", "--duration", help="Time to the steady state."),
                   scenario: str = RIG_SCENARIO, set_: List[str] = RIG_SET, params: Optional[Path] = RIG_PARAMS,
                   as_json: bool = RIG_JSON) -> None:
    """A wheel on a drum at a given torque, motor torque or slip: steady slip and force against the tyre file
    (or the scenario's §2 law), shaft torque against η i T_m."""
    _rig("wheel-drum", scenario, set_, params, as_json, wheel=wheel, speed=_quantity(speed, "speed", "--speed"),
         load=_quantity(load, "force", "--load"), torque=_quantity(torque, "torque", "--torque"),
         motor_torque=_quantity(motor_torque, "torque", "--motor-torque"), slip=slip,
         duration=_quantity(duration, "time", "--duration"))


@rig_app.command("quarter-car")
def rig_quarter_car(corner: str = typer.Option("FL", "--corner", help="Corner of an independent axle."),
                    frequency: str = typer.Option("1 Hz", "--frequency", help="Shaker frequency."),
                    amplitude: str = typer.Option("1 mm", "--amplitude", help="Shaker (road height) amplitude."),
                    duration: str = typer.Option("12 s", "--duration", help="Run time; the last 4 s are measured."),
                    scenario: str = RIG_SCENARIO, set_: List[str] = RIG_SET, params: Optional[Path] = RIG_PARAMS,
                    as_json: bool = RIG_JSON) -> None:
    """A corner on a shaker: body transmissibility against the linear two-mass transfer function, contact loss."""
    _rig("quarter-car", scenario, set_, params, as_json, corner=corner,
         frequency=_quantity(frequency, "frequency", "--frequency"),
         amplitude=_quantity(amplitude, "length", "--amplitude"), duration=_quantity(duration, "time", "--duration"))


@rig_app.command("drive-line")
def rig_drive_line(motor: Optional[str] = typer.Option(None, "--motor", help="Motor name (default: the first)."),
                   wheel: str = typer.Option("locked", "--wheel", help="The wheel: locked or free of the road."),
                   twist: float = typer.Option(0.01, "--twist", help="Initial twist of the drive line (rad)."),
                   duration: str = typer.Option("2 s", "--duration", help="Run time."),
                   scenario: str = RIG_SCENARIO, set_: List[str] = RIG_SET, params: Optional[Path] = RIG_PARAMS,
                   as_json: bool = RIG_JSON) -> None:
    """A motor's drive line ringing on a locked or free wheel: frequency and decrement against the two-inertia
    oscillator."""
    _rig("drive-line", scenario, set_, params, as_json, motor=motor, wheel=wheel, twist=twist,
         duration=_quantity(duration, "time", "--duration"))


@rig_app.command("cleat")
def rig_cleat(height: str = typer.Option("20 mm", "--height", help="Height of the step."),
              wavelength: str = typer.Option("1 m", "--wavelength", help="Wavelength of the sinusoidal road."),
              grade: float = typer.Option(0.02, "--grade", help="Constant grade (rise over run) for the tilt check."),
              scenario: str = RIG_SCENARIO, set_: List[str] = RIG_SET, params: Optional[Path] = RIG_PARAMS,
              as_json: bool = RIG_JSON) -> None:
    """The road as the tyre feels it: the two-point follower over a step and a sine against its closed forms, and
    the tilted contact force on a grade against the grade resistance."""
    _rig("cleat", scenario, set_, params, as_json, height=_quantity(height, "length", "--height"),
         wavelength=_quantity(wavelength, "length", "--wavelength"), grade=grade)


@rig_app.command("links")
def rig_links(deflection: str = typer.Option("15 mm", "--deflection", help="Forward contact deflection of both "
                                             "rear tyres (a traction force)."),
              scenario: str = RIG_SCENARIO, set_: List[str] = RIG_SET, params: Optional[Path] = RIG_PARAMS,
              as_json: bool = RIG_JSON) -> None:
    """The rear axle's links on a traction force: the vertical force pair between body and axle (anti-squat) with
    the torques reacted on the housing or on the body, against F_x tan(theta) and the housing's T / l_ic."""
    _rig("links", scenario, set_, params, as_json, deflection=_quantity(deflection, "length", "--deflection"))


@rig_app.command("windup")
def rig_windup(torque: str = typer.Option("10 kN*m", "--torque", help="Shaft torque at each rear wheel."),
               scenario: str = RIG_SCENARIO, set_: List[str] = RIG_SET, params: Optional[Path] = RIG_PARAMS,
               as_json: bool = RIG_JSON) -> None:
    """The rear housing's wind-up on its links (mechanisms.axle_windup): the drives' reaction on the housing
    against -sum T, the static wind-up and the force pair it causes against sum T / l_ic, the housing's and drive
    lines' frequencies with the wheels held against the Lagrangian eigenvalues."""
    _rig("windup", scenario, set_, params, as_json, torque=_quantity(torque, "torque", "--torque"))


@scenarios_app.command("list")
def scenarios_list(as_json: bool = typer.Option(False, "--json", help=JSON_HELP)) -> None:
    """List the shipped bus scenarios (SPEC §6.1)."""
    from .bus.api import list_scenarios

    rows = list_scenarios()
    if as_json:
        _print_json(rows)
        return
    for row in rows:
        typer.echo(f"{row['id']:<22} {row['title']}  [{row['t_end_s']:g} s, from {row['initial_speed_kmh']:g} km/h, "
                   f"mu {row['road_mu']}]")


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
    from .bus.api import scenario_damping_along, scenario_modes

    if not math.isfinite(at):
        raise UserInputError(f"--at must be a finite time, got {at}", field="--at")
    if along is not None:
        rows = scenario_damping_along(scenario, points=along, overrides=_key_values(set_, "--set"),
                                      params_file=params, closed_loop=closed_loop)
        if as_json:
            _print_json(rows)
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
    rows = scenario_modes(scenario, at=at, overrides=_key_values(set_, "--set"), params_file=params,
                          closed_loop=closed_loop)
    if oscillatory:
        rows = [r for r in rows if r["frequency_hz"] > 0]
    if as_json:
        _print_json([{k: r[k] for k in ("frequency_hz", "damping_ratio", "dominant_states", "loop", "drive_line")}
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
    from .bus.api import scenario_zone_natures

    rows = scenario_zone_natures(scenario, overrides=_key_values(set_, "--set"), params_file=params)
    if as_json:
        _print_json(rows)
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
             strategy: List[str] = typer.Option([], "--strategy", help="active_damping, regen_limiter or "
                                                "traction_control (the PI slip controller against the threshold "
                                                "map); repeatable (default: all)."),
             set_: List[str] = typer.Option([], "--set", help="Override a parameter KEY=VALUE in both runs (units "
                                                              "allowed), repeatable."),
             params: Optional[Path] = typer.Option(None, "--params", help=PARAMS_HELP),
             t_end: Optional[float] = typer.Option(None, "--t-end", help="Override the end time (s)."),
             linearise: bool = typer.Option(True, "--linearise/--no-linearise", help="Add the linearised loop's "
                                            "drive-line damping and gain margin (5 s into each run)."),
             progress: bool = typer.Option(True, "--progress/--no-progress", help="Show a progress bar."),
             as_json: bool = typer.Option(False, "--json", help=JSON_HELP)) -> None:
    """Run each scenario with each suppression strategy off and on; print, per driven wheel, the 3-15 Hz band
    amplitude of the wheel torque off/on and its reduction, the oscillation zones, and the costs (final speed,
    time to 30 km/h, stopping distance, energy, peak torque and torque rate)."""
    from .bus.api import suppress_scenarios
    from .bus.suppression import STRATEGIES, table

    if t_end is not None and not (math.isfinite(t_end) and t_end > 0):
        raise UserInputError(f"must be a finite time > 0, got {t_end}", field="--t-end")
    kwargs = dict(overrides=_key_values(set_, "--set"), params_file=params, t_end=t_end, linearise=linearise)
    if progress and not as_json:
        from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

        from .bus.scenario import scenario_ids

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
        _print_json(rows)
        return
    for line in table(rows):
        typer.echo(line)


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
          out: Path = typer.Option(..., "--out", help="The store (a folder: one Parquet file per case); a sweep "
                                                      "file also writes one table (.nc, .parquet)."),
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

    from .io_utils import check_output
    from .sweeps.api import is_sweep_file, plan_study

    if workers is not None and workers < 1:
        raise UserInputError(f"must be >= 1, got {workers}", field="--workers")
    if out.suffix.lower() in (".nc", ".parquet"):  # one summary table of a sweep file, as before stores existed
        from .simulate.sweep import load_sweep, read_summary, run_sweep

        if not is_sweep_file(target) or grid or cases or resume or scheduler != "processes":
            raise UserInputError("a .nc or .parquet table is written for a sweep file on local processes; give a "
                                 "store folder for --grid, --cases, --resume or Dask", field="--out")
        check_output(out, suffixes=(".nc", ".parquet"))
        plan = load_sweep(target)
        with _case_bar(progress and not as_json, len(plan.cases)) as bar:
            path = run_sweep(plan, out, workers=workers, progress=lambda d, n: bar(d, 0, n, math.nan))
        if as_json:
            _print_json(read_summary(path))
        else:
            typer.echo(f"{path}: {len(plan.cases)} cases")
        return
    from .sweeps import run_study
    from .sweeps.executors import check_scheduler

    check_scheduler(scheduler)
    study = plan_study(target, grids=grid, cases_file=cases, sets=_key_values(set_, "--set"), t_end=t_end, at=at,
                       closed_loop=closed_loop, params_file=str(params) if params else None)
    n = workers or os.cpu_count() or 1
    with _case_bar(progress and not as_json, len(study.cases)) as bar:
        rows = run_study(study, out, scheduler=scheduler, workers=n, resume=resume,
                         progress=lambda p: bar(p.done, p.failed, p.total, p.seconds_left))
    if as_json:
        _print_json(rows)
    else:
        failed = sum(r["status"] == "failed" for r in rows)
        typer.echo(f"{out}: {len(rows)} cases ({failed} failed)")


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

    from .io_utils import check_output
    from .simulate.results import write_netcdf
    from .sweeps.maps import design_map, map_json, plot_map

    if workers is not None and workers < 1:
        raise UserInputError(f"must be >= 1, got {workers}", field="--workers")
    check_output(out, suffixes=(".nc",))
    if plot is not None:
        check_output(plot, suffixes=(".png", ".svg", ".pdf"), field="--plot")
    ds = design_map(scenario, x, y, metric=metric, sets=_key_values(set_, "--set"), t_end=t_end, at=at,
                    closed_loop=closed_loop, params_file=str(params) if params else None, scheduler=scheduler,
                    workers=workers or os.cpu_count() or 1)
    write_netcdf(ds, out)
    if plot is not None:
        plot_map(ds, plot)
    if as_json:
        _print_json(map_json(ds))
    else:
        safe = int(ds["safe"].values.sum())
        typer.echo(f"{out}: {ds.sizes['y']} × {ds.sizes['x']} cells, {safe} safe by {metric}")


# ---- analysis -------------------------------------------------------------------------------------
@app.command()
def analyze(preset: str = typer.Option("ebus-18t", "--preset", help="Parameter preset of the wheel analysed."),
            corner: bool = typer.Option(False, "--corner", help="Instead: one rear corner of the preset with its "
                                        "tyre file, at frozen speeds: Hopf points and l1 on its steady-slip branch "
                                        "through the adhesion peak (issue 24: does the bus's drive line self-excite?)."),
            mu: List[float] = typer.Option([], "--mu", help="--corner: road mu (repeatable; default 0.8, 0.35, 0.2)."),
            speed: List[float] = typer.Option([], "--speed", help="--corner: frozen vehicle speed in m/s "
                                              "(repeatable; default 3, 8, 15)."),
            plot: Optional[Path] = typer.Option(None, "--plot", help="--corner: draw the stability map (least "
                                                "damping ratio over speed and slip, zeta = 0 marked) to this file."),
            as_json: bool = typer.Option(False, "--json", help=JSON_HELP)) -> None:
    """The paper's ten conclusions (SPEC §4.6): its Bendixson/eq. (3) reading beside Hopf analysis and simulation;
    with --corner, the paper's §2 question asked of the bus's own drive line and tyre file."""
    from .analysis.conclusions import conclusions_table

    if corner:
        from .analysis.corner import corner_analysis, critical_speed

        mus = mu or (0.8, 0.35, 0.2)
        rows = corner_analysis(preset, mus=mus, speeds=speed or (3.0, 8.0, 15.0))
        critical = [critical_speed(preset, m) for m in mus]
        if plot is not None:
            from .analysis.corner import corner_map
            from .report.corner_figures import plot_corner_map

            plot_corner_map([corner_map(preset, m) for m in mus], plot, title=f"{preset}: one rear corner, .tir tyre")
        if as_json:
            _print_json({"corners": rows, "critical_speeds": critical})
            return
        for r in rows:
            hopf = "; ".join(f"{h['criticality']} Hopf ({h['excitation']} excitation) at {h['frequency_hz']:.2f} Hz, "
                             f"slip {h['slip']:.3f}, l1 {h['l1']:.3g}" for h in r["hopf"]) or "no Hopf point"
            growth = r["largest_real_eigenvalue_falling"]
            typer.echo(f"mu {r['mu']:g}, {r['speed_m_s']:g} m/s: {hopf}; least damping ratio rising branch "
                       f"{r['least_damping_rising']:+.3f}, falling {r['least_damping_falling']:+.3f}; slip runaway "
                       f"on the falling branch {growth:+.3g} 1/s")
        for c in critical:
            v = c["critical_speed_m_s"]
            typer.echo(f"mu {c['mu']:g}: " + ("the drive line is damped on the whole branch from 0.5 m/s" if v is None
                       else f"undamped somewhere past the adhesion peak below {v:.2f} m/s ({v * 3.6:.0f} km/h), "
                            "damped above (the zeta = 0 boundary in speed)"))
        return
    if mu or speed or plot is not None:
        raise UserInputError("--mu, --speed and --plot belong to --corner", field="--corner")

    if as_json:
        _print_json(conclusions_table(preset))
        return
    from rich.progress import Progress

    with Progress(transient=True) as bar:
        task = bar.add_task("rows", total=10)
        rows = conclusions_table(preset, progress=lambda d, n: bar.update(task, completed=d))
    for r in rows:
        hopf = "; ".join(f"{h['criticality']} at {h['param']} = {h['value']:.4g}" for h in r["hopf"]) or "none"
        typer.echo(f"{r['row']:>2}. {r['mode']}, {r['sliding']} sliding, {r['slice']}: Q {r['classification']}; "
                   f"paper {r['paper_excitation']}, rigorous {r['excitation']} (Hopf: {hopf}); "
                   f"{'agrees' if r['agrees'] else 'differs'}")


def _system_and_guess(file: Path):
    from .models.system import guess_of, load_system

    model, data = load_system(file)
    return model, guess_of(data, model, str(file))


def _range_check(param: str, low: float, high: float, model) -> None:
    if param not in model.parameters:
        raise UserInputError(f"unknown parameter {param!r}", field="--param", allowed=", ".join(model.parameters))
    if not (math.isfinite(low) and math.isfinite(high) and low < high):
        raise UserInputError(f"need finite LOW < HIGH, got {low} {high}", field="--range")


@app.command()
def hopf(file: Path = typer.Argument(..., help="System file (TOML): [system], [parameters], [equations], [guess]."),
         param: str = typer.Option(..., "--param", help="Parameter to vary."),
         range_: tuple[float, float] = typer.Option(..., "--range", help="LOW HIGH of the parameter."),
         as_json: bool = typer.Option(False, "--json", help=JSON_HELP)) -> None:
    """Hopf points of a user system along its equilibrium branch, with l1 and criticality."""
    from .analysis.hopf import find_hopf

    model, guess = _system_and_guess(file)
    _range_check(param, *range_, model)
    points, _ = find_hopf(model, param, range_[0], range_[1], guess=guess)
    rows = [h.to_dict() for h in points]
    if as_json:
        _print_json(rows)
        return
    if not rows:
        typer.echo(f"no Hopf point for {param} in [{range_[0]:g}, {range_[1]:g}]")
    for h in points:
        typer.echo(f"{param} = {h.value:.10g}: ω = {h.omega:.6g} rad/s, l1 = {h.l1:.6g} ({h.criticality}), "
                   f"state {', '.join(f'{k} = {v:.6g}' for k, v in h.state.items())}")


@app.command()
def cycles(file: Path = typer.Argument(..., help="System file (TOML), as for hopf."),
           param: str = typer.Option(..., "--param", help="Parameter to vary."),
           range_: tuple[float, float] = typer.Option(..., "--range", help="LOW HIGH of the parameter."),
           max_points: int = typer.Option(200, "--max-points", help="Cycles computed per branch."),
           as_json: bool = typer.Option(False, "--json", help=JSON_HELP)) -> None:
    """Continue the limit cycles born at each Hopf point: period, amplitude, stability, folds."""
    from .analysis.cycles import continue_cycles
    from .analysis.hopf import find_hopf

    model, guess = _system_and_guess(file)
    _range_check(param, *range_, model)
    if max_points < 1:
        raise UserInputError(f"must be >= 1, got {max_points}", field="--max-points")
    points, _ = find_hopf(model, param, range_[0], range_[1], guess=guess)
    out = []
    for h in points:
        branch = continue_cycles(model, h, range_[0], range_[1], max_points=max_points)
        out.append({"hopf": h.to_dict(), "folds": branch.folds, "stop": branch.stop_reason,
                    "cycles": [c.to_dict() for c in branch.cycles]})
    if as_json:
        _print_json(out)
        return
    for b in out:
        h = b["hopf"]
        typer.echo(f"from the {h['criticality']} Hopf point at {param} = {h['value']:.6g}: {len(b['cycles'])} cycles, "
                   f"folds at {b['folds'] or 'none'} ({b['stop']})")
        for c in b["cycles"][:: max(1, len(b["cycles"]) // 10)]:
            amp = ", ".join(f"{k} {v:.4g}" for k, v in c["amplitude"].items())
            typer.echo(f"  {param} = {c['value']:.6g}: T = {c['period']:.6g}, amplitude {amp}, "
                       f"{'stable' if c['stable'] else 'unstable'}")


# ---- recordings -----------------------------------------------------------------------------------
CHANNEL_HELP = "Channel to use (repeatable; default: all). With --map, the mapped roles, e.g. wheel_speed.RL."
DBC_HELP = "DBC file decoding raw CAN frames (MDF4 bus logs, BLF, ASC)."
MAP_HELP = "Channel map (TOML): which channel is which quantity, unit and scale."


def _band(band: Optional[tuple[float, float]]):
    if band is not None and not (0 <= band[0] < band[1] and math.isfinite(band[1])):
        raise UserInputError(f"need 0 <= LOW < HIGH (finite), got {band[0]} {band[1]}", field="--band")
    return band


def _notes(notes: list[str]) -> None:
    """What a reader left out, on stderr (one line each), so that stdout stays the result."""
    for note in notes:
        typer.echo(f"tractionosc: note: {note}", err=True)


DISORDER_HELP = "Time stamps that go backwards: error, or sort them."
DUPLICATES_HELP = "Repeated time stamps: error, or mean of their values."
RECORDING_HELP = "Recording: CSV, Parquet, MDF 3/4, BLF/ASC, or a tractionosc netCDF run (channels name.WHEEL)."


@app.command()
def psd(file: Path = typer.Argument(..., help=RECORDING_HELP),
        channel: List[str] = typer.Option([], "--channel", help=CHANNEL_HELP),
        dbc: Optional[Path] = typer.Option(None, "--dbc", help=DBC_HELP),
        channel_map: Optional[Path] = typer.Option(None, "--map", help=MAP_HELP),
        band: Optional[tuple[float, float]] = typer.Option(None, "--band", help="LOW HIGH (Hz) for the peak."),
        df: float = typer.Option(0.25, "--df", help="Target frequency resolution (Hz) of the Welch segments."),
        fs: Optional[float] = typer.Option(None, "--fs", help="Resampling rate (Hz); default 1/median step."),
        resample_method: str = typer.Option("linear", "--resample", help="Resampling: linear or hold."),
        nans: str = typer.Option("error", "--nans", help="NaN values: error, drop or interpolate."),
        max_gap: Optional[float] = typer.Option(None, "--max-gap", help="Longest gap (s) resampling may bridge "
                                                                       "(default 10 median steps)."),
        time_column: Optional[str] = typer.Option(None, "--time-column", help="CSV/Parquet time column (s)."),
        disorder: str = typer.Option("error", "--disorder", help=DISORDER_HELP),
        duplicates: str = typer.Option("error", "--duplicates", help=DUPLICATES_HELP),
        plot: Optional[Path] = typer.Option(None, "--plot", help="Write the spectra to this PNG, SVG, PDF or JPEG."),
        as_json: bool = typer.Option(False, "--json", help=JSON_HELP)) -> None:
    """Welch PSD per channel with window, overlap, Δf, averages and the dominant frequency ± uncertainty."""
    from .signals.api import psd_file

    if not (df > 0 and math.isfinite(df)):
        raise UserInputError(f"must be a finite number > 0, got {df}", field="--df")
    plot = _figure_out(plot, "--plot")
    result = psd_file(file, channels=channel, dbc=dbc, channel_map=channel_map, band=_band(band), df=df, fs=fs,
                      method=resample_method, nans=nans, max_gap=max_gap, time_column=time_column, disorder=disorder,
                      duplicates=duplicates)
    if plot:
        from .report.signal_figures import plot_psds

        plot_psds(result.curves, plot, band=band, title=file.name)
    _notes(result.notes)
    if as_json:
        _print_json(result.rows)
        return
    for r in result.rows:
        typer.echo(f"{r['channel']}: peak {r['peak_hz']:.4f} ± {r['peak_hz_uncertainty']:.4f} Hz "
                   f"(fs {r['fs']:.6g} Hz, Δf {r['df']:.4g} Hz, {r['window']}, {r['averages']} averages)")


@app.command()
def detect(file: Path = typer.Argument(..., help=RECORDING_HELP),
           channel: List[str] = typer.Option([], "--channel", help=CHANNEL_HELP),
           dbc: Optional[Path] = typer.Option(None, "--dbc", help=DBC_HELP),
           channel_map: Optional[Path] = typer.Option(None, "--map", help=MAP_HELP),
           band: tuple[float, float] = typer.Option((3.0, 12.0), "--band", help="Band (Hz) watched for oscillation."),
           threshold: Optional[float] = typer.Option(
               None, "--threshold", help="Relative confirmation level, times the noise floor's amplitude (default 6; "
                                         "with --min-amplitude alone, no relative level)."),
           min_amplitude: Optional[str] = typer.Option(
               None, "--min-amplitude", help="Absolute confirmation level in the channel's unit, a number or a "
                                             "quantity such as \"200 N*m\" (converted to the channel's unit)."),
           fs: Optional[float] = typer.Option(None, "--fs", help="Resampling rate (Hz); default 1/median step."),
           nans: str = typer.Option("error", "--nans", help="NaN values: error, drop or interpolate."),
           max_gap: Optional[float] = typer.Option(None, "--max-gap", help="Longest gap (s) resampling may bridge."),
           time_column: Optional[str] = typer.Option(None, "--time-column", help="CSV/Parquet time column (s)."),
           disorder: str = typer.Option("error", "--disorder", help=DISORDER_HELP),
           duplicates: str = typer.Option("error", "--duplicates", help=DUPLICATES_HELP),
           as_json: bool = typer.Option(False, "--json", help=JSON_HELP)) -> None:
    """Find auto-oscillation zones (sustained or growing, not decaying transients): start, end, frequency,
    amplitude and mean in the channel's unit, and the nature of each zone and of each channel's whole record —
    self-excited (a limit cycle: nearly constant envelope), forced (narrow-band response to random excitation:
    a Rayleigh envelope) or transient (ringing that decays) — with the statistics behind it (--json:
    nature_evidence). Relative and absolute levels both hold when both are given."""
    from .signals.api import detect_file
    from .signals.detect import DetectorSettings

    if threshold is None and min_amplitude is None:
        threshold = 6.0
    if threshold is not None and not (math.isfinite(threshold) and threshold > 1):
        raise UserInputError(f"must be a finite number > 1, got {threshold}", field="--threshold")
    low = 2.5 if threshold is None else min(2.5, 0.5 * threshold)
    settings = DetectorSettings(band=_band(band), threshold=threshold, low=low)
    result = detect_file(file, channels=channel, dbc=dbc, channel_map=channel_map, settings=settings,
                         min_amplitude=min_amplitude, fs=fs, nans=nans, max_gap=max_gap, time_column=time_column,
                         disorder=disorder, duplicates=duplicates)
    _notes(result.notes)
    if as_json:
        _print_json({"zones": result.rows, "records": result.records})
        return
    if not result.rows:
        typer.echo("no oscillation zone")
    for z in result.rows:
        unit = f" {z['unit']}" if z["unit"] else ""
        typer.echo(f"{z['channel']}: {z['start']:.3f}–{z['end']:.3f} s, {z['frequency_hz']:.3g} Hz, amplitude "
                   f"{z['amplitude']:.4g}{unit} (floor {z['floor']:.3g}), mean {z['mean']:.5g}{unit}, confirmed at "
                   f"{z['confirmed_at']:.3f} s, {z['nature']} (contrast {z['nature_evidence']['contrast']:.2f})")
    for r in result.records:
        e = r["nature_evidence"]
        typer.echo(f"{r['channel']}, whole record: {r['nature']} at {e['frequency_hz']:.3g} Hz (envelope contrast "
                   f"{e['contrast']:.2f}: 0 a limit cycle, 1 a narrow-band response; {e['rings']} ring(s))")


@app.command()
def damage(file: Path = typer.Argument(..., help=RECORDING_HELP + " A bus run needs nothing else."),
           channel: List[str] = typer.Option([], "--channel", help="Torque channel (repeatable; a run's default: "
                                                                 "every driven wheel's wheel_torque.W)."),
           component: List[str] = typer.Option([], "--component", help="Component of the parameters' [fatigue] "
                                                                     "(repeatable; default all: reducer, shaft, "
                                                                     "bearing in the preset)."),
           exponent: Optional[float] = typer.Option(None, "--exponent", help="Exponent of the damage-equivalent "
                                                                            "load (default: the component's)."),
           reference_cycles: Optional[float] = typer.Option(None, "--reference-cycles",
                                                            help="Cycle count of the damage-equivalent load "
                                                                 "(default: the component's reference_cycles)."),
           duty: Optional[Path] = typer.Option(None, "--duty", help="Duty file: speed and rotation channels, torque "
                                                                  "and rotation scales (docs/validation-fatigue.md)."),
           params: Optional[str] = typer.Option(None, "--params", help="Parameter preset or file whose [fatigue] "
                                                                     "is used (default: a run's own, else ebus-18t)."),
           sn: Optional[Path] = typer.Option(None, "--sn", help="S-N file of [fatigue.NAME] tables, loads with "
                                                              "units (instead of --params)."),
           bins: int = typer.Option(32, "--bins", help="Bins of the rainflow matrix and the load duration "
                                                      "distribution (each axis)."),
           dbc: Optional[Path] = typer.Option(None, "--dbc", help=DBC_HELP),
           channel_map: Optional[Path] = typer.Option(None, "--map", help=MAP_HELP),
           time_column: Optional[str] = typer.Option(None, "--time-column", help="CSV/Parquet time column (s)."),
           plot: Optional[Path] = typer.Option(None, "--plot", help="Write the rainflow matrices and load duration "
                                                                    "distributions to this PNG, SVG, PDF or JPEG."),
           as_json: bool = typer.Option(False, "--json", help=JSON_HELP)) -> None:
    """Fatigue of the drive line from a torque history: load duration distribution (revolutions per torque
    bin, both signs), rainflow matrix (ASTM E1049; the residue counted as half cycles), damage-equivalent
    load, Miner's damage against each component's S-N curve (ISO 6336-6 gears, ISO 281 bearings, shafts
    with Goodman), per km and per hour. Loads are torques at the wheel, N*m."""
    from .fatigue.api import damage_file

    plot = _figure_out(plot, "--plot")
    result = damage_file(file, channels=channel, components=component, exponent=exponent,
                         reference_cycles=reference_cycles, duty=duty, params=params, sn=sn, bins=bins, dbc=dbc,
                         channel_map=channel_map, time_column=time_column)
    if plot:
        from .report.fatigue_figures import plot_damage

        plot_damage(result.results, plot, title=file.name)
    _notes(result.notes)
    if as_json:
        _print_json(result.rows)
        return
    for r in result.rows:
        per_km = f", {r['damage_per_km']:.3g}/km (life {r['life_km']:.4g} km)" if r["damage_per_km"] else ""
        typer.echo(f"{r['channel']} {r['component']} ({r['method']}, k = {r['exponent']:g}): equivalent range "
                   f"{r['equivalent_range']:.5g} N*m at {r['reference_cycles']:.3g} cycles, damage {r['damage']:.4g}"
                   f"{per_km}, {r['damage_per_hour']:.3g}/h; {r['cycles_counted']:g} cycles "
                   f"({r['half_cycles']} half)")


@app.command()
def compare(recording: Path = typer.Argument(..., help=RECORDING_HELP),
            simulation: Path = typer.Argument(..., help="Simulation result (netCDF from simulate), or any recording."),
            pair: List[str] = typer.Option([], "--pair", help="RECORDING_CHANNEL=SIMULATION_VARIABLE (repeatable; "
                                                            "a variable per wheel as name.WHEEL)."),
            dbc: Optional[Path] = typer.Option(None, "--dbc", help=DBC_HELP),
            channel_map: Optional[Path] = typer.Option(None, "--map", help=MAP_HELP),
            band: tuple[float, float] = typer.Option((3.0, 12.0), "--band", help="Band (Hz) compared."),
            df: float = typer.Option(0.25, "--df", help="Frequency resolution (Hz)."),
            nans: str = typer.Option("error", "--nans", help="NaN values: error, drop or interpolate."),
            max_gap: Optional[float] = typer.Option(None, "--max-gap", help="Longest gap (s) resampling may bridge."),
            disorder: str = typer.Option("error", "--disorder", help=DISORDER_HELP),
            duplicates: str = typer.Option("error", "--duplicates", help=DUPLICATES_HELP),
            plot: Optional[Path] = typer.Option(None, "--plot", help="Write the overlaid spectra to this PNG, SVG, "
                                                                     "PDF or JPEG."),
            as_json: bool = typer.Option(False, "--json", help=JSON_HELP)) -> None:
    """Overlay spectra of a recording and a simulation; peak-frequency difference and spectral similarity."""
    from .signals.api import compare_files

    if not (df > 0 and math.isfinite(df)):
        raise UserInputError(f"must be a finite number > 0, got {df}", field="--df")
    plot = _figure_out(plot, "--plot")
    pairs = []
    for item in pair:
        a, sep, b = item.partition("=")
        if not sep or not a.strip() or not b.strip():
            raise UserInputError(f"expected RECORDING_CHANNEL=SIMULATION_VARIABLE, got {item!r}", field="--pair")
        pairs.append((a.strip(), b.strip()))
    if not pairs and channel_map is not None:
        from .signals.channelmap import load_map

        pairs = [(e.name, f"{e.role}.{e.wheel}" if e.wheel else e.role) for e in load_map(channel_map)]
    result = compare_files(recording, simulation, pairs=pairs, dbc=dbc, channel_map=channel_map, band=_band(band),
                           df=df, nans=nans, max_gap=max_gap, disorder=disorder, duplicates=duplicates)
    if plot:
        from .report.signal_figures import plot_psds

        plot_psds(result.curves, plot, band=band, title="recording against simulation", normalise=True)
    _notes(result.notes)
    if as_json:
        _print_json(result.rows)
        return
    for r in result.rows:
        typer.echo(f"{r['recording_channel']} vs {r['simulation_variable']}: peaks {r['peak_recording_hz']:.3f} / "
                   f"{r['peak_simulation_hz']:.3f} Hz (difference {r['peak_difference_hz']:+.3f} Hz), similarity "
                   f"{r['spectral_similarity']:.3f}, band RMS ratio {r['band_rms_ratio']:.3g}")


# ---- params ---------------------------------------------------------------------------------------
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
    from .bus.calibrate import BAND, calibrate as fit_twin, calibrate_targets, fitted_toml
    from .io_utils import check_output, write_text_atomic

    if (recording is None) == (targets is None):
        raise UserInputError("give a RECORDING or --targets, not both" if recording else "nothing to fit to",
                             field="RECORDING", allowed="a recording file, or --targets NAME_OR_FILE")
    if targets is not None:
        for given, name in ((scenario, "--scenario"), (channel_map, "--map"), (dbc, "--dbc"), (t_end, "--t-end"),
                            (band, "--band"), (explain or None, "--explain")):
            if given is not None:
                raise UserInputError("applies to a recording, not to --targets (each target names its scenario)",
                                     field=name)
    elif scenario is None or not free:
        raise UserInputError("a recording needs --scenario and at least one --free", field="--scenario"
                             if scenario is None else "--free")
    if max_evaluations < 0 or max_evaluations == 1:
        raise UserInputError(f"got {max_evaluations}", field="--max-evaluations", allowed="an integer >= 2")
    if out is not None:
        check_output(out, suffixes=(".toml",))
    if t_end is not None and not (math.isfinite(t_end) and t_end > 0):
        raise UserInputError(f"must be a finite time > 0, got {t_end}", field="--t-end")
    overrides = _key_values(set_, "--set")
    if targets is not None:
        def run_fit(report=None):
            return calibrate_targets(targets, free, overrides=overrides, params_file=params,
                                     max_evaluations=max_evaluations or 300, progress=report)
    else:
        def run_fit(report=None):
            return fit_twin(recording, scenario, free, channel_map=channel_map, dbc=dbc, overrides=overrides,
                            params_file=params, t_end=t_end, band=_band(band) or BAND, explain=explain,
                            max_evaluations=max_evaluations or 60, progress=report)
    if progress and not as_json:
        from rich.progress import Progress, TextColumn, TimeElapsedColumn

        with Progress(TextColumn("{task.description}"), TimeElapsedColumn(), transient=True) as bar:
            task = bar.add_task("calibrate")
            fit = run_fit(lambda k, cost: bar.update(task, description=f"run {k}, cost {cost:.4g}"))
    else:
        fit = run_fit()
    if out is not None:
        write_text_atomic(out, fitted_toml(fit, str(recording if recording is not None else targets)))
    if as_json:
        _print_json(fit.as_dict())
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


@params_app.command("show")
def params_show(name: str = typer.Argument(..., help="Preset name (e.g. ebus-18t) or path of a parameter TOML file."),
                set_: List[str] = typer.Option([], "--set", help="Override KEY=VALUE (units allowed), repeatable."),
                as_json: bool = typer.Option(False, "--json", help=JSON_HELP)) -> None:
    """Print a parameter set with units and sources."""
    from .params import load_parameters

    pset = load_parameters(name, _key_values(set_, "--set"))
    if as_json:
        _print_json(pset.to_dict())
        return
    from rich.console import Console
    from rich.table import Table

    table = Table(title=f"{pset.values.name}: {pset.values.description}", show_lines=False)
    for col in ("key", "value", "unit", "source"):
        table.add_column(col, overflow="fold")
    for row in pset.rows():
        value = row["value"]
        text = f"{value:.6g}" if isinstance(value, float) else str(value)
        table.add_row(row["key"], text, row["unit"], row["source"])
    Console(width=160).print(table)


# ---- laws -----------------------------------------------------------------------------------------
@laws_app.command("list")
def laws_list(as_json: bool = typer.Option(False, "--json", help=JSON_HELP)) -> None:
    """List the law families with their formulas and parameters."""
    import dataclasses

    from .laws import LAWS

    rows = [{"family": name, "summary": cls.summary, "variables": list(cls.variables),
             "parameters": [f.name for f in dataclasses.fields(cls) if f.init and f.name != "source"],
             "example": cls.example} for name, cls in sorted(LAWS.items())]
    if as_json:
        _print_json(rows)
        return
    for row in rows:
        typer.echo(f"{row['family']:<14} {row['summary']}")
        typer.echo(f"{'':<14} parameters: {', '.join(row['parameters'])}")


@laws_app.command("plot")
def laws_plot(family: str = typer.Argument(..., help="Law family (see `tractionosc laws list`)."),
              param: List[str] = typer.Option([], "--param", "-p",
                                              help="Parameter KEY=VALUE, units allowed (e.g. V21='0.5 m/s'); "
                                                   "for the expression law also parameters.NAME=VALUE. "
                                                   "Missing parameters take the family's example values."),
              range_: Optional[tuple[float, float]] = typer.Option(None, "--range", help="Variable range LOW HIGH."),
              out: Optional[Path] = typer.Option(None, "--out", help="PNG file (default law-FAMILY.png).")) -> None:
    """Draw a law's curve as a PNG figure."""
    from .laws import LAWS, make_law
    from .report.figures import plot_law

    if family not in LAWS:
        raise UserInputError(f"unknown law {family!r}", field="FAMILY", allowed=", ".join(sorted(LAWS)))
    out = _figure_out(out or Path(f"law-{family}.png"), "--out")
    if range_ is not None and not all(math.isfinite(v) for v in range_):
        raise UserInputError(f"must be finite, got {range_[0]} {range_[1]}", field="--range")
    given = _key_values(param, "--param")
    nested: dict[str, Any] = {}
    for key, value in given.items():
        if key.startswith("parameters."):
            nested.setdefault("parameters", {})[key.split(".", 1)[1]] = value
        else:
            nested[key] = value
    own_form = any(key in nested for key in LAWS[family].example_replaced_by)
    values = nested if own_form else {**LAWS[family].example, **nested}
    law = make_law(family, values, prefix="--param")
    if range_ is not None and not range_[0] < range_[1]:
        raise UserInputError(f"LOW must be below HIGH, got {range_[0]} {range_[1]}", field="--range")
    low, high = range_ if range_ else (None, None)
    path = plot_law(law, out, low, high)
    typer.echo(str(path))


# ---- tire -----------------------------------------------------------------------------------------
MU_HELP = ("Road peak friction coefficient at the nominal load: LMUX and LMUY are rescaled so that "
           "|PDX1*LMUX| and |PDY1*LMUY| become MU. Default: the file as it is.")


def _tire(file: str, mu_road: Optional[float]):
    from .data import tire_path
    from .laws import MagicFormulaTire

    if mu_road is not None and not (math.isfinite(mu_road) and 0 < mu_road <= 3):
        raise UserInputError(f"must be a finite friction coefficient in (0, 3], got {mu_road}", field="--mu-road")

    return MagicFormulaTire(tire_path(file), mu_road=mu_road)


TIRE_FRAME = ("Frame and signs: ISO-W (TYDEX W-axis: x forward, z up, y to the left), SI units, angles in rad; "
              "kappa = -V_sx/|V_x|, alpha = atan(V_sy/|V_x|), turn slip phit in 1/m (as MFeval's input).")


@tire_app.command("show")
def tire_show(file: str = typer.Argument(..., help="A .tir file (or the name of a shipped one)."),
              mu_road: Optional[float] = typer.Option(None, "--mu-road", help=MU_HELP),
              as_json: bool = typer.Option(False, "--json", help=JSON_HELP)) -> None:
    """The file's version and model, what it contains, keys the model does not know; nominal load, peak μx and μy,
    slip stiffnesses, radius and relaxation lengths."""
    summary = _tire(file, mu_road).summary()
    if as_json:
        _print_json(summary)
        return
    for key, value in summary.items():
        if isinstance(value, list):
            typer.echo(f"{key:<32} {'; '.join(map(str, value)) if value else '-'}")
        else:
            typer.echo(f"{key:<32} {value:.6g}" if isinstance(value, float) else f"{key:<32} {value}")


def _quantity_grid(text: Optional[str], kind: Optional[str], option: str) -> Optional[list[float]]:
    """``VALUE`` or ``START:STOP:COUNT``, with an optional unit after a space (``"700:900:3 kPa"``) where the
    input has a physical kind; the units' factors are linear (no offsets), so the grid is scaled once."""
    from .units import to_si

    if text is None:
        return None
    tokens = text.split()
    if len(tokens) not in (1, 2) or (len(tokens) == 2 and kind is None):
        raise UserInputError(f"cannot read {text!r}", field=option,
                             allowed="VALUE or START:STOP:COUNT" + (" with an optional unit" if kind else ""))
    values = _grid_values(tokens[0], option)
    if len(tokens) == 2:
        factor = to_si(f"1 {tokens[1]}", kind, field=option)
        values = [v * factor for v in values]
    return values


@tire_app.command("eval", epilog=TIRE_FRAME)
def tire_eval(file: str = typer.Argument(..., help="A .tir file (or the name of a shipped one)."),
              fz: Optional[str] = typer.Option(None, "--fz", help="Vertical load: N, or START:STOP:COUNT "
                                                                   "(default FNOMIN). A unit may follow: '30 kN'."),
              kappa: Optional[str] = typer.Option(None, "--kappa", help="Longitudinal slip, or START:STOP:COUNT (default 0)."),
              alpha: Optional[str] = typer.Option(None, "--alpha", help="Slip angle in rad, or START:STOP:COUNT (default 0)."),
              gamma: Optional[str] = typer.Option(None, "--gamma", help="Inclination (camber) in rad, or START:STOP:COUNT."),
              pressure: Optional[str] = typer.Option(None, "--pressure", help="Inflation pressure, e.g. '850 kPa' or "
                                                                             "'700:900:3 kPa' (MF 6.x; default INFLPRES)."),
              speed: Optional[str] = typer.Option(None, "--speed", help="Forward speed, e.g. '16.7 m/s' (default LONGVL)."),
              phit: Optional[str] = typer.Option(None, "--phit", help="Turn slip in 1/m, or START:STOP:COUNT (default 0)."),
              no_turn_slip: bool = typer.Option(False, "--no-turn-slip", help="Turn slip off (default: on where the file "
                                                                              "has [TURNSLIP_COEFFICIENTS])."),
              pure: bool = typer.Option(False, "--pure", help="Pure slip: no combined-slip weighting (default: the "
                                                              "file's USE_MODE)."),
              no_limits: bool = typer.Option(False, "--no-limit-checks", help="Do not clamp the inputs to the file's "
                                                                              "ranges nor apply the low-speed model."),
              mu_road: Optional[float] = typer.Option(None, "--mu-road", help=MU_HELP),
              out: Optional[Path] = typer.Option(None, "--out", help="Write the table to FILE (.csv, .npz or .nc) "
                                                                    "instead of printing it."),
              as_json: bool = typer.Option(False, "--json", help=JSON_HELP)) -> None:
    """Steady-state forces, moments, radii, contact patch, stiffnesses and friction of a tyre on the outer product of
    the inputs (F_z outermost, then κ, α, γ, p, V_x, φ_t): rows with the inputs and fx, fy, mx, my, mz, trail,
    residual_moment, loaded_radius, effective_radius, deflection, vertical_stiffness, contact_length,
    contact_width, kxk, kya, sigma_x, sigma_y, mu_x, mu_y, omega."""
    from .laws.pacejka.api import modes_used, table_rows, tire_table, write_table

    if out is not None:
        from .io_utils import check_output

        out = check_output(out, suffixes=(".csv", ".npz", ".nc"), field="--out")
    values = {"fz": _quantity_grid(fz, "force", "--fz"), "kappa": _quantity_grid(kappa, None, "--kappa"),
              "alpha": _quantity_grid(alpha, None, "--alpha"), "gamma": _quantity_grid(gamma, None, "--gamma"),
              "pressure": _quantity_grid(pressure, "pressure", "--pressure"),
              "vx": _quantity_grid(speed, "speed", "--speed"), "phit": _quantity_grid(phit, None, "--phit")}
    tire = _tire(file, mu_road)
    modes = dict(turn_slip=False if no_turn_slip else None, combined=False if pure else None, limit_checks=not no_limits)
    table = tire_table(tire, **values, **modes)
    stated = modes_used(tire, **modes)
    if out is not None:
        typer.echo(str(write_table(table, out, attrs=stated)))
        return
    if as_json:
        _print_json(table_rows(table))
        return
    cols = ("fz", "kappa", "alpha", "gamma", "fx", "fy", "mx", "my", "mz", "loaded_radius")
    typer.echo(f"# {stated['model']}, {stated['slip']} slip, turn slip {'on' if stated['turn_slip'] else 'off'}, "
               f"limit checks {'on' if stated['limit_checks'] else 'off'}; {stated['frame']} (--json: every output)")
    typer.echo(" ".join(f"{c:>13}" for c in cols))
    for row in table_rows(table, cols):
        typer.echo(" ".join(f"{row[c]:13.6g}" for c in cols))


@tire_app.command("plot")
def tire_plot(file: str = typer.Argument(..., help="A .tir file (or the name of a shipped one)."),
              load: List[float] = typer.Option([], "--load", help="Vertical load in N, repeatable "
                                                                   "(default 0.5, 1, 1.5 × FNOMIN)."),
              mu_road: Optional[float] = typer.Option(None, "--mu-road", help=MU_HELP),
              out: Optional[Path] = typer.Option(None, "--out", help="PNG file (default tire-NAME.png).")) -> None:
    """Draw Fx–κ and Fy–α curves at several loads."""
    from .report.figures import plot_tire

    if any(not (math.isfinite(l) and l > 0) for l in load):
        raise UserInputError("loads must be finite and > 0", field="--load")
    out = _figure_out(out or Path(f"tire-{Path(file).stem}.png"), "--out")
    tire = _tire(file, mu_road)
    path = plot_tire(tire, out, load or None)
    typer.echo(str(path))


def _interrupt_in(exc: BaseException) -> BaseException | None:
    """The KeyboardInterrupt or Terminated in ``exc``'s chain of causes, if there is one."""
    from .interrupts import Terminated

    seen = set()
    while exc is not None and id(exc) not in seen:
        if isinstance(exc, (KeyboardInterrupt, Terminated)):
            return exc
        seen.add(id(exc))
        exc = exc.__cause__ or exc.__context__
    return None


def main(argv: Optional[list[str]] = None) -> int:
    """Entry point: run the app; user errors and solver failures become one line and exit status 2;
    Ctrl-C exits 130, SIGTERM 143, each after removing any temporary file."""
    import signal
    import threading

    from .interrupts import Terminated, ended_by, raise_terminated, report
    from .errors import SolverError

    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGTERM, raise_terminated)
    # numpy's overflow and invalid-value warnings are lines on stderr before the one line of a refusal (a user's
    # system overflowing on its way to "no equilibrium"): every result is checked for finiteness instead
    import warnings

    warnings.filterwarnings("ignore", category=RuntimeWarning)
    try:  # noqa: SIM105
        result = app(args=argv, prog_name="tractionosc", standalone_mode=False)
        if result == 130:  # typer returns Ctrl-C as 130 (no command of ours returns a number)
            report("interrupted")
        return int(result) if isinstance(result, int) else 0
    except typer.Exit as exc:
        return exc.exit_code
    except typer.Abort:
        typer.echo("tractionosc: aborted", err=True)
        return 130
    except TyperException as exc:  # usage errors: unknown option, bad value, missing argument
        if type(exc).__name__ == "NoArgsIsHelpError":  # a group called bare: show its help (typer tests by name too)
            typer.echo(exc.format_message())
            return 0
        typer.echo(f"tractionosc: error: {' '.join(exc.format_message().split())}", err=True)
        return 2
    except UserInputError as exc:
        typer.echo(f"tractionosc: error: {exc.one_line()}", err=True)
        return 2
    except AnalysisError as exc:  # no equilibrium, a singular point: the user's system or guess
        typer.echo(f"tractionosc: error: analysis failed: {' '.join(str(exc).split())}", err=True)
        return 2
    except SolverError as exc:  # from the user's data (parameters, equations, limits): a user error too
        typer.echo(f"tractionosc: error: solver failed: {' '.join(str(exc).split())}", err=True)
        return 2
    except (KeyboardInterrupt, Terminated) as exc:
        return ended_by(exc)
    except SystemError as exc:
        # a signal that arrives while numba-compiled code calls back into Python comes out wrapped as
        # "returned a result with an exception set": it is still the user's Ctrl-C or SIGTERM
        cause = _interrupt_in(exc)
        if cause is None:
            raise
        return ended_by(cause)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
