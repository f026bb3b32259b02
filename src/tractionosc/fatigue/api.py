"""``tractionosc damage``: a recording or a run → damage rows per channel and component (issue 28).

Inputs are read by the recording readers (a tractionosc netCDF run is a recording). Loads are torques at
the wheel in N·m; a torque channel in another frame is brought to it by the duty file's
``torque_scale`` (e.g. the reducer ratio for a rotor-side torque). Revolutions come from a rotation
channel (rad/s or rpm, times ``rotation_scale``), distance from a vehicle-speed channel. A bus run
needs no duty file: its driven wheels' ``wheel_torque.W`` are the channels, ``wheel_speed.W`` their
rotation and ``vx`` the speed, and its own parameters (``[fatigue]``) the components.

Duty file (TOML)::

    [duty]
    speed = "vehicle_speed"          # channel of the vehicle speed (damage per km)
    rotation = "wheel_speed"         # the wheel's rotation speed: one channel, or a table per torque channel
    torque_scale = 1.0               # channel torque x this = torque at the wheel
    rotation_scale = 1.0             # channel rotation x this = wheel rotation speed

S–N file (``--sn``): ``[fatigue.NAME]`` tables with the keys of the preset's (``tractionosc params show
ebus-18t``), every load with its unit (``reference_load = "7 kN*m"``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Sequence

import numpy as np

from ..errors import UserInputError
from ..units import unit_factor
from .damage import DamageResult, history_damage

MAX_EXACT_CYCLES = 2000  # distinct (range, mean) pairs listed exactly in a row; more: the matrix's cells
DUTY_KEYS = {"speed", "rotation", "torque_scale", "rotation_scale"}
LOAD_KEYS = ("reference_load", "ultimate_load")


@dataclass
class Duty:
    speed: str | None = None
    rotation: str | dict[str, str] | None = None
    torque_scale: float = 1.0
    rotation_scale: float = 1.0

    def rotation_of(self, channel: str) -> str | None:
        if isinstance(self.rotation, dict):
            return self.rotation.get(channel)
        return self.rotation


@dataclass
class DamageReport:
    rows: list[dict[str, Any]]
    results: list[tuple[str, DamageResult]] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)


def read_duty(path) -> Duty:
    """A duty file (see the module docstring), every key checked."""
    from ..params.loader import read_toml

    src = str(path)
    raw = read_toml(path)
    if set(raw) != {"duty"} or not isinstance(raw["duty"], dict):
        raise UserInputError("a duty file has one table, [duty]", source=src, allowed="[duty] with " +
                             ", ".join(sorted(DUTY_KEYS)))
    duty = raw["duty"]
    unknown = sorted(set(duty) - DUTY_KEYS)
    if unknown:
        raise UserInputError(f"unknown key duty.{unknown[0]}", source=src, allowed=", ".join(sorted(DUTY_KEYS)))
    out = Duty()
    for key in ("speed",):
        if key in duty:
            if not isinstance(duty[key], str) or not duty[key]:
                raise UserInputError("must be a channel name", source=src, field=f"duty.{key}")
            out.speed = duty[key]
    if "rotation" in duty:
        rot = duty["rotation"]
        if isinstance(rot, dict):
            if not rot or not all(isinstance(v, str) and v for v in rot.values()):
                raise UserInputError("must map torque channels to rotation channels", source=src, field="duty.rotation")
        elif not isinstance(rot, str) or not rot:
            raise UserInputError("must be a channel name or a table of them", source=src, field="duty.rotation")
        out.rotation = rot
    for key in ("torque_scale", "rotation_scale"):
        if key in duty:
            v = duty[key]
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or v <= 0:
                raise UserInputError(f"must be a positive number, got {v!r}", source=src, field=f"duty.{key}")
            setattr(out, key, float(v))
    return out


def read_sn(path) -> dict:
    """``[fatigue.NAME]`` tables of a file, every load with its unit, as validated components."""
    from pydantic import ValidationError

    from ..params.loader import convert_units, one_line_error, read_toml
    from ..params.schema import FatigueComponent

    src = str(path)
    raw = read_toml(path)
    if set(raw) != {"fatigue"} or not isinstance(raw["fatigue"], dict) or not raw["fatigue"]:
        raise UserInputError("an S-N file holds [fatigue.NAME] tables and nothing else", source=src,
                             allowed="[fatigue.reducer], [fatigue.shaft], ... (see tractionosc params show ebus-18t)")
    out = {}
    for name, table in raw["fatigue"].items():
        if not isinstance(table, dict):
            raise UserInputError("must be a table", source=src, field=f"fatigue.{name}")
        values = {k: v["value"] if isinstance(v, dict) and "value" in v else v for k, v in table.items()}
        for key in LOAD_KEYS:
            if key in values and not isinstance(values[key], str):
                raise UserInputError(f"a load needs its unit, got {values[key]!r}", source=src,
                                     field=f"fatigue.{name}.{key}", allowed='a quantity such as "7 kN*m"')
        try:
            out[name] = FatigueComponent.model_validate(convert_units(values, FatigueComponent, src, f"fatigue.{name}."))
        except ValidationError as exc:
            raise one_line_error(exc, src, prefix=f"fatigue.{name}.", model=FatigueComponent) from None
    return out


def _run_parameters(path) -> dict | None:
    """The components of a tractionosc bus run's own parameters, None for another file."""
    if not str(path).endswith(".nc"):
        return None
    import xarray as xr

    try:
        with xr.open_dataset(path, engine="netcdf4") as ds:
            text = ds.attrs.get("parameters")
    except Exception:  # read again (and refused) by the recording reader
        return None
    if not text:
        return None
    from ..params.loader import build_parameters
    from ..toml_input import parse_toml

    try:
        return dict(build_parameters(parse_toml(text, str(path)), origin=f"{path} (its parameters)").values.fatigue)
    except UserInputError:
        return None


def components_for(path, *, params=None, sn=None) -> dict:
    """The components to rate: an S–N file's, a parameter file's, a run's own, or the preset's."""
    if sn is not None:
        return read_sn(sn)
    if params is not None:
        from ..params import load_parameters

        comps = dict(load_parameters(params).values.fatigue)
    else:
        comps = _run_parameters(path)
        if not comps:
            from ..params import load_parameters

            comps = dict(load_parameters("ebus-18t").values.fatigue)
    if not comps:
        raise UserInputError("the parameters list no [fatigue] components", field="--params",
                             allowed="a parameter file with [fatigue.NAME] tables, or --sn FILE")
    return comps


def _cycles_list(res: DamageResult) -> tuple[list, bool]:
    c = res.cycles
    pairs: dict[tuple[float, float], float] = {}
    for r, m, n in zip(c.range.tolist(), c.mean.tolist(), c.count.tolist()):
        pairs[(r, m)] = pairs.get((r, m), 0.0) + n
        if len(pairs) > MAX_EXACT_CYCLES:
            break
    if len(pairs) <= MAX_EXACT_CYCLES:
        return [[r, m, n] for (r, m), n in sorted(pairs.items())], False
    rc = 0.5 * (res.range_edges[1:] + res.range_edges[:-1])
    mc = 0.5 * (res.mean_edges[1:] + res.mean_edges[:-1])
    i, j = np.nonzero(res.matrix)
    return [[float(rc[a]), float(mc[b]), float(res.matrix[a, b])] for a, b in zip(i, j)], True


def _finite(x):
    return None if x is None or not math.isfinite(x) else float(x)


def result_row(channel: str, unit: str, res: DamageResult, *, with_cycles: bool = True) -> dict[str, Any]:
    """One JSON-ready row (no NaN: null where a value is undefined)."""
    row = {"channel": channel, "component": res.component, "method": res.method, "unit": unit,
           "exponent": res.exponent, "reference_cycles": res.reference_cycles,
           "equivalent_range": res.equivalent_range, "damage": res.damage,
           "damage_by_sign": res.damage_by_sign, "damage_per_km": _finite(res.damage_per_km),
           "damage_per_hour": _finite(res.damage_per_hour),
           "life_km": _finite(1.0 / res.damage_per_km) if res.damage_per_km else None,
           "life_hours": _finite(1.0 / res.damage_per_hour) if res.damage_per_hour else None,
           "duration_s": res.duration, "distance_m": res.distance, "revolutions": res.revolutions,
           "cycles_counted": res.cycles_counted, "half_cycles": res.half_cycles,
           "residue": "half cycles (ASTM E1049 5.4.4): each pair of consecutive residue reversals counts 0.5"}
    if with_cycles:
        cycles, binned = _cycles_list(res)
        row["cycles"] = cycles
        row["cycles_binned"] = binned
        row["ldd"] = [[float(a), float(b), float(r)] for a, b, r in
                      zip(res.torque_edges[:-1], res.torque_edges[1:], res.ldd)]
    return row


def _values(rec, name: str, kind: str, what: str, scale: float = 1.0):
    ch = rec.channel(name)
    factor = unit_factor(ch.unit, kind, what=f"channel {name!r}", source=rec.source, field=what)
    v = ch.values * (factor * scale)
    if not np.all(np.isfinite(v)):
        raise UserInputError(f"channel {name!r} has NaN or infinite values", source=rec.source)
    return ch.time, v


def damage_file(path, *, channels: Sequence[str] = (), components: Sequence[str] = (), exponent=None,
                reference_cycles=None, duty=None, params=None, sn=None, bins: int = 32,
                chunk: int = 1 << 20, dbc=None, channel_map=None, time_column=None) -> DamageReport:
    """Rows per channel and component (see :func:`result_row`), each counted in chunks of ``chunk`` samples.
    ``dbc``, ``channel_map`` and ``time_column`` read a recording as ``tractionosc detect`` does."""
    from ..signals.api import load

    if exponent is not None and (not math.isfinite(exponent) or exponent <= 0):
        raise UserInputError(f"must be a positive number, got {exponent:g}", field="--exponent")
    if reference_cycles is not None and (not math.isfinite(reference_cycles) or reference_cycles <= 0):
        raise UserInputError(f"must be a positive number, got {reference_cycles:g}", field="--reference-cycles")
    if not 2 <= bins <= 1000:
        raise UserInputError(f"{bins} bins", field="--bins", allowed="2 to 1000")
    if params is not None and sn is not None:
        raise UserInputError("give --params or --sn, not both", field="--sn")
    the_duty = read_duty(duty) if duty is not None else None
    comps = components_for(path, params=params, sn=sn)
    if components:
        missing = [c for c in components if c not in comps]
        if missing:
            raise UserInputError(f"no component {missing[0]!r}", field="--component", allowed=", ".join(comps))
        comps = {c: comps[c] for c in components}
    rec = load(path, dbc=dbc, channel_map=channel_map, time_column=time_column)
    is_run = rec.format == "netcdf" and any(c.startswith("wheel_torque.") for c in rec.names)
    if the_duty is None:
        if not is_run and not channels:
            raise UserInputError("name the torque channels (--channel) and, for revolutions and distance, a duty "
                                 "file (--duty)", source=str(path))
        the_duty = Duty(speed="vx" if is_run else None)
    if not channels:
        channels = [c for c in rec.names if c.startswith("wheel_torque.") and np.any(rec.channel(c).values != 0)]
        if not channels:
            raise UserInputError("no driven wheel's torque in the run", source=str(path))
    report = DamageReport([])
    for name in channels:
        t, torque = _values(rec, name, "torque", "--channel", the_duty.torque_scale)
        if torque.size < 3 or np.ptp(torque) == 0:
            why = f"is too short for one load cycle ({torque.size} samples)" if torque.size < 3 else \
                "does not vary: no load cycle to count"
            raise UserInputError(f"channel {name!r} {why}", source=str(path), allowed="a history with at least one cycle")
        rotation = the_duty.rotation_of(name)
        if rotation is None and is_run and name.startswith("wheel_torque."):
            rotation = "wheel_speed." + name.split(".", 1)[1]
        omega = speed = None
        if rotation is not None:
            tr, w = _values(rec, rotation, "angular_speed", "duty.rotation", the_duty.rotation_scale)
            omega = np.interp(t, tr, w)
        if the_duty.speed is not None:
            ts, v = _values(rec, the_duty.speed, "speed", "duty.speed")
            speed = np.interp(t, ts, v)
        for cname, comp in comps.items():
            if comp.method == "ldd" and omega is None:
                raise UserInputError(f"component {cname!r} counts revolutions: name the rotation channel of {name!r}",
                                     field="--duty", allowed="a duty file with duty.rotation")
            res = history_damage(cname, comp, torque, t, omega=omega, speed=speed, exponent=exponent,
                                 reference_cycles=reference_cycles, bins=bins, chunk=chunk, keep_cycles=True)
            if res.cycles_counted < 1.0:
                raise UserInputError(f"channel {name!r} holds {res.cycles_counted:g} load cycles: too short for one "
                                     "cycle (up and down again)", source=str(path),
                                     allowed="a history with at least three turning points")
            report.rows.append(result_row(name, "N*m", res))
            report.results.append((name, res))
    report.notes = [f"{rec.source}: skipped {s}" for s in rec.skipped]
    return report


#: The components whose damage every bus run, sweep row and suppression row carries (item 3 of issue 28).
RUN_COMPONENTS = ("reducer", "shaft")


def run_results(ds, fatigue: dict, components: Sequence[str] | None = None):
    """``(wheel, component, DamageResult or None)`` for each driven wheel of a bus run ``ds`` (the §9.1 dataset in
    memory) and each of ``components`` (default: all) that ``fatigue`` lists; None where the torque holds no
    cycle (too short, not finite, constant)."""
    torque = ds["wheel_torque"]
    t = np.asarray(ds["time"].values, float)
    speed = np.asarray(ds["vx"].values, float)
    wheels = [str(w) for w in ds["motor_wheel"].values] if "motor_wheel" in ds.coords else []
    for wheel in dict.fromkeys(wheels):
        x = np.asarray(torque.sel(wheel=wheel).values, float)
        omega = np.asarray(ds["wheel_speed"].sel(wheel=wheel).values, float)
        countable = t.size >= 3 and np.all(np.isfinite(x)) and np.ptp(x) > 0
        for name in fatigue if components is None else components:
            comp = fatigue.get(name)
            if comp is not None:
                yield wheel, name, history_damage(name, comp, x, t, omega=omega, speed=speed) if countable else None


def run_damage(ds, fatigue: dict, *, components: Sequence[str] = RUN_COMPONENTS) -> dict[str, dict[str, float]]:
    """Damage per km of each driven wheel of a bus run: ``{wheel: {component: damage_per_km}}`` for the
    ``components`` that ``fatigue`` (the run's ``[fatigue]``) lists; NaN where the run covers no distance or
    the torque holds no cycle."""
    out: dict[str, dict[str, float]] = {}
    for wheel, name, res in run_results(ds, fatigue, components):
        per_km = res.damage_per_km if res is not None else None
        out.setdefault(wheel, {})[name] = float(per_km) if per_km is not None else float("nan")
    return out


def damage_columns(damage: dict[str, dict[str, float]]) -> dict[str, float]:
    """Flat ``damage_per_km_COMPONENT.WHEEL`` columns of :func:`run_damage`'s result (rows, attributes)."""
    return {f"damage_per_km_{c}.{w}": v for w, row in damage.items() for c, v in row.items()}
