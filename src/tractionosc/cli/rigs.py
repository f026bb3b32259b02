"""The bus twin's subsystems on their test rigs, and the scenario list."""

from __future__ import annotations

from pathlib import Path
from typing import Any, List, Optional

import typer

from .common import scenarios_app, rig_app, JSON_HELP, print_json, key_values


RIG_SCENARIO = typer.Option("straight-accel-dry", "--scenario", help="Scenario whose parameters the rig uses "
                                                                  "(road friction, tyre law, layout).")
RIG_SET = typer.Option([], "--set", help="Override a parameter KEY=VALUE (units allowed), repeatable.")
RIG_PARAMS = typer.Option(None, "--params", help="Parameter file laid over the scenario's preset.")
RIG_JSON = typer.Option(False, "--json", help="Print the result as JSON.")


def quantity(value: Optional[str], kind: str, option: str) -> Optional[float]:
    """``value`` with its unit in SI (``kind`` of :data:`tractionosc.units.SI_UNITS`), or None."""
    from ..units import to_si

    return None if value is None else to_si(value, kind, field=option)


def _rig(name: str, scenario: str, set_: List[str], params: Optional[Path], as_json: bool, **settings: Any) -> None:
    from ..bus.api import run_rig

    result = run_rig(name, scenario=scenario, overrides=key_values(set_, "--set"), params_file=params, **settings)
    if as_json:
        print_json(result)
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
    _rig("wheel-drum", scenario, set_, params, as_json, wheel=wheel, speed=quantity(speed, "speed", "--speed"),
         load=quantity(load, "force", "--load"), torque=quantity(torque, "torque", "--torque"),
         motor_torque=quantity(motor_torque, "torque", "--motor-torque"), slip=slip,
         duration=quantity(duration, "time", "--duration"))


@rig_app.command("quarter-car")
def rig_quarter_car(corner: str = typer.Option("FL", "--corner", help="Corner of an independent axle."),
                    frequency: str = typer.Option("1 Hz", "--frequency", help="Shaker frequency."),
                    amplitude: str = typer.Option("1 mm", "--amplitude", help="Shaker (road height) amplitude."),
                    duration: str = typer.Option("12 s", "--duration", help="Run time; the last 4 s are measured."),
                    scenario: str = RIG_SCENARIO, set_: List[str] = RIG_SET, params: Optional[Path] = RIG_PARAMS,
                    as_json: bool = RIG_JSON) -> None:
    """A corner on a shaker: body transmissibility against the linear two-mass transfer function, contact loss."""
    _rig("quarter-car", scenario, set_, params, as_json, corner=corner,
         frequency=quantity(frequency, "frequency", "--frequency"),
         amplitude=quantity(amplitude, "length", "--amplitude"), duration=quantity(duration, "time", "--duration"))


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
         duration=quantity(duration, "time", "--duration"))


@rig_app.command("cleat")
def rig_cleat(height: str = typer.Option("20 mm", "--height", help="Height of the step."),
              wavelength: str = typer.Option("1 m", "--wavelength", help="Wavelength of the sinusoidal road."),
              grade: float = typer.Option(0.02, "--grade", help="Constant grade (rise over run) for the tilt check."),
              scenario: str = RIG_SCENARIO, set_: List[str] = RIG_SET, params: Optional[Path] = RIG_PARAMS,
              as_json: bool = RIG_JSON) -> None:
    """The road as the tyre feels it: the two-point follower over a step and a sine against its closed forms, and
    the tilted contact force on a grade against the grade resistance."""
    _rig("cleat", scenario, set_, params, as_json, height=quantity(height, "length", "--height"),
         wavelength=quantity(wavelength, "length", "--wavelength"), grade=grade)


@rig_app.command("links")
def rig_links(deflection: str = typer.Option("15 mm", "--deflection", help="Forward contact deflection of both "
                                             "rear tyres (a traction force)."),
              scenario: str = RIG_SCENARIO, set_: List[str] = RIG_SET, params: Optional[Path] = RIG_PARAMS,
              as_json: bool = RIG_JSON) -> None:
    """The rear axle's links on a traction force: the vertical force pair between body and axle (anti-squat) with
    the torques reacted on the housing or on the body, against F_x tan(theta) and the housing's T / l_ic."""
    _rig("links", scenario, set_, params, as_json, deflection=quantity(deflection, "length", "--deflection"))


@rig_app.command("windup")
def rig_windup(torque: str = typer.Option("10 kN*m", "--torque", help="Shaft torque at each rear wheel."),
               scenario: str = RIG_SCENARIO, set_: List[str] = RIG_SET, params: Optional[Path] = RIG_PARAMS,
               as_json: bool = RIG_JSON) -> None:
    """The rear housing's wind-up on its links (mechanisms.axle_windup): the drives' reaction on the housing
    against -sum T, the static wind-up and the force pair it causes against sum T / l_ic, the housing's and drive
    lines' frequencies with the wheels held against the Lagrangian eigenvalues."""
    _rig("windup", scenario, set_, params, as_json, torque=quantity(torque, "torque", "--torque"))


@scenarios_app.command("list")
def scenarios_list(as_json: bool = typer.Option(False, "--json", help=JSON_HELP)) -> None:
    """List the shipped bus scenarios (SPEC §6.1)."""
    from ..bus.api import list_scenarios

    rows = list_scenarios()
    if as_json:
        print_json(rows)
        return
    for row in rows:
        typer.echo(f"{row['id']:<22} {row['title']}  [{row['t_end_s']:g} s, from {row['initial_speed_kmh']:g} km/h, "
                   f"mu {row['road_mu']}]")
