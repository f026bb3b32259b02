"""Oscillator run files for ``tractionosc simulate`` (TOML; SPEC §3, §10).

::

    [model]                 type = belt-oscillator | traction | braking | complex | locked-wheel, + its keys
    [friction]              law = <family>, + the law's keys (units allowed)
    [brake]                 complex braking only: law = "brake-poly", k, omega1, omega2 (eq. 20)
    [initial]               state = value (missing states start at 0)
    [run]                   t_end, sample_rate, rtol, atol, solver, max_step, step, stick_slip, max_steps

Every key is checked: unknown keys, wrong units and out-of-range values raise one
:class:`~tractionosc.errors.UserInputError` naming the file and the key.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping

from ..errors import UserInputError
from ..laws import make_law
from ..models import belt_oscillator, drive_model, locked_wheel
from ..models.base import SymbolicModel
from ..io_utils import read_input
from ..params.loader import read_toml
from ..units import to_si
from .engine import RunSettings

MODEL_KEYS: dict[str, dict[str, tuple[str, Any]]] = {
    "belt-oscillator": {"mass": ("mass", ...), "stiffness": ("stiffness", ...), "damping": ("damping", 0.0),
                        "belt_speed": ("speed", ...)},
    "drive": {"sprung_mass": ("mass", ...), "wheel_mass": ("mass", ...), "stiffness": ("stiffness", ...),
              "damping": ("damping", 0.0), "wheel_inertia": ("inertia", ...), "rotor_inertia": ("inertia", ...),
              "shaft_stiffness": ("torsional_stiffness", ...), "shaft_damping": ("torsional_damping", 0.0),
              "radius": ("length", ...), "motor_torque": ("torque", ...)},
    "locked-wheel": {"sprung_mass": ("mass", ...), "wheel_mass": ("mass", ...), "stiffness": ("stiffness", ...),
                     "damping": ("damping", 0.0), "road_speed": ("speed", 0.0)},
}
MODEL_TYPES = ("belt-oscillator", "traction", "braking", "complex", "locked-wheel")
RUN_KEYS = {"t_end": ("time", ...), "sample_rate": ("frequency", 1000.0), "rtol": ("dimensionless", 1e-8),
            "atol": ("dimensionless", 1e-10), "solver": (None, "auto"), "max_step": ("time", math.inf),
            "step": ("time", None), "stick_slip": (None, "exact"), "max_steps": (None, 50_000_000),
            "eps_smooth": ("speed", 1e-4)}
SECTIONS = ("model", "friction", "brake", "initial", "run")


@dataclass(frozen=True)
class SimulationConfig:
    model: SymbolicModel
    initial: dict[str, float]
    settings: RunSettings
    source: str
    text: str


def _section(data: Mapping[str, Any], name: str, source: str, required: bool = True) -> dict[str, Any]:
    if name not in data:
        if required:
            raise UserInputError(f"missing section [{name}]", source=source)
        return {}
    value = data[name]
    if not isinstance(value, dict):
        raise UserInputError("must be a table", source=source, field=name)
    return dict(value)


def _read_keys(section: Mapping[str, Any], spec: Mapping[str, tuple[str | None, Any]], prefix: str,
               source: str) -> dict[str, Any]:
    unknown = sorted(set(section) - set(spec))
    if unknown:
        raise UserInputError(f"unknown key(s) {', '.join(unknown)}", source=source, field=prefix,
                             allowed=", ".join(spec))
    out: dict[str, Any] = {}
    for key, (kind, default) in spec.items():
        if key not in section:
            if default is ...:
                raise UserInputError("missing key", source=source, field=f"{prefix}.{key}")
            out[key] = default
            continue
        raw = section[key]
        out[key] = to_si(raw, kind, field=f"{prefix}.{key}", source=source) if kind else raw
    return out


def load_simulation(path: str | Path, *, t_end: float | None = None) -> SimulationConfig:
    """Read a run file (oscillator sections) or a system file ([system] ...); ``t_end`` overrides run.t_end."""
    source = str(path)
    data = read_toml(path)
    text = read_input(path, "toml").decode("utf-8")
    if t_end is not None and isinstance(data.get("run", {}), dict):
        data = dict(data, run={**data.get("run", {}), "t_end": t_end})
    if "system" in data:  # a user system file (model type "system"), as read by `hopf` and `cycles`
        return build_system_simulation(data, source=source, text=text)
    return build_simulation(data, source=source, text=text)


def build_system_simulation(data: Mapping[str, Any], *, source: str, text: str = "") -> SimulationConfig:
    """A run of a user system file: its model, initial state and [run] settings."""
    from ..models.system import build_system, initial_of

    model = build_system(data, source=source)
    run_values = _read_keys(_section(data, "run", source, required=False) or {"t_end": None}, RUN_KEYS, "run", source)
    run_values.pop("eps_smooth")
    if run_values["t_end"] is None:
        raise UserInputError("missing key (or give --t-end)", source=source, field="run.t_end")
    try:
        settings = RunSettings(**run_values)
    except UserInputError as exc:
        raise UserInputError(exc.message, source=source, field=exc.field, allowed=exc.allowed) from None
    return SimulationConfig(model=model, initial=initial_of(data, model, source), settings=settings, source=source,
                            text=text)


def build_simulation(data: Mapping[str, Any], *, source: str, text: str = "") -> SimulationConfig:
    """A run of an oscillator run file: model, law, initial state and settings, every key checked."""
    unknown = sorted(set(data) - set(SECTIONS))
    if unknown:
        raise UserInputError(f"unknown section(s) {', '.join(unknown)}", source=source,
                             allowed=", ".join(SECTIONS))
    model_section = _section(data, "model", source)
    mtype = model_section.pop("type", None)
    if mtype not in MODEL_TYPES:
        raise UserInputError(f"unknown or missing model type {mtype!r}", source=source, field="model.type",
                             allowed=", ".join(MODEL_TYPES))
    run_values = _read_keys(_section(data, "run", source), RUN_KEYS, "run", source)
    eps_smooth = run_values.pop("eps_smooth")
    for key in ("max_steps",):
        if not isinstance(run_values[key], int) or isinstance(run_values[key], bool):
            raise UserInputError("must be an integer", source=source, field=f"run.{key}")
    for key in ("solver", "stick_slip"):
        if not isinstance(run_values[key], str):
            raise UserInputError("must be a string", source=source, field=f"run.{key}")
    try:
        settings = RunSettings(**run_values)
    except UserInputError as exc:
        raise UserInputError(exc.message, source=source, field=exc.field, allowed=exc.allowed) from None
    friction = _section(data, "friction", source)
    family = friction.pop("law", None)
    if not isinstance(family, str):
        raise UserInputError("missing key 'law'", source=source, field="friction.law")
    law = make_law(family, friction, source=source)
    brake_section = _section(data, "brake", source, required=(mtype == "complex"))
    if brake_section and mtype != "complex":
        raise UserInputError("[brake] applies to model type 'complex' only", source=source, field="brake")
    key = "drive" if mtype in ("traction", "braking", "complex") else mtype
    values = _read_keys(model_section, MODEL_KEYS[key], "model", source)
    try:
        if mtype == "belt-oscillator":
            model = belt_oscillator(law, eps_smooth=eps_smooth, **values)
        elif mtype == "locked-wheel":
            model = locked_wheel(law, eps_smooth=eps_smooth, **values)
        else:
            brake = None
            if mtype == "complex":
                blaw = brake_section.pop("law", "brake-poly")
                if blaw != "brake-poly":
                    raise UserInputError(f"unknown brake law {blaw!r}", source=source, field="brake.law",
                                         allowed="brake-poly")
                brake = make_law("brake-poly", brake_section, source=source, prefix="brake")
            model = drive_model(law, mode=mtype, brake=brake, eps_smooth=eps_smooth, **values)
    except UserInputError as exc:
        if exc.source:
            raise
        raise UserInputError(exc.message, source=source, field=exc.field, allowed=exc.allowed) from None
    initial_section = _section(data, "initial", source, required=False)
    initial: dict[str, float] = {}
    for name, value in initial_section.items():
        if name not in model.state_names:
            raise UserInputError(f"unknown state {name!r}", source=source, field=f"initial.{name}",
                                 allowed=", ".join(model.state_names))
        spec = model.states[model.index(name)]
        kind = {"m": "length", "m/s": "speed", "rad": "angle", "rad/s": "angular_speed"}.get(spec.unit)
        initial[name] = to_si(value, kind or "dimensionless", field=f"initial.{name}", source=source)
    return SimulationConfig(model=model, initial=initial, settings=settings, source=source, text=text)
