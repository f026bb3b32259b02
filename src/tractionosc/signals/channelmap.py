"""Channel maps (TOML): which channel of a recording is which quantity, in which unit and scale.

::

    [wheel_speed.RL]          # role.wheel; roles: wheel_torque, wheel_speed, rotor_speed, pedal, brake_pedal
    channel = "RL"            # the channel's name in the file
    unit = "m/s"              # optional: the file's unit of it (default: the unit in the file's header)
    scale = 1.0               # optional: SI value = (raw · scale + offset) converted from unit
    offset = 0.0

Wheels are FL FR RL RR; motors (rotor_speed) RL RR; pedals have no wheel (``[pedal]``). Values are
converted to SI once, here: wheel_speed to rad/s (or m/s if given as a circumferential speed, kept
as m/s), wheel_torque to N·m, rotor_speed to rad/s, pedals to a fraction 0–1 (``%`` allowed).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..errors import UserInputError
from ..params.loader import read_toml
from ..units import logger_unit, to_si
from .recording import Channel, Recording

ROLES = {"wheel_torque": ("torque",), "wheel_speed": ("angular_speed", "speed"), "rotor_speed": ("angular_speed",),
         "pedal": ("dimensionless",), "brake_pedal": ("dimensionless",)}
WHEELS = ("FL", "FR", "RL", "RR")
KEYS = {"channel", "unit", "scale", "offset"}


@dataclass(frozen=True)
class MapEntry:
    role: str
    wheel: str | None
    channel: str
    unit: str | None
    scale: float
    offset: float

    @property
    def name(self) -> str:
        return f"{self.role}.{self.wheel}" if self.wheel else self.role


def load_map(path: str | Path) -> list[MapEntry]:
    """The entries of a channel-map TOML file, checked (roles, wheels, keys, numbers)."""
    src = str(path)
    data = read_toml(path)
    entries = []
    for role, table in data.items():
        if role not in ROLES:
            raise UserInputError(f"unknown role {role!r}", source=src, allowed=", ".join(ROLES))
        if not isinstance(table, dict):
            raise UserInputError("must be a table", source=src, field=role)
        if "channel" in table:  # a role without wheels (pedal)
            entries.append(_entry(role, None, table, src, role))
            continue
        for wheel, spec in table.items():
            if wheel not in WHEELS:
                raise UserInputError(f"unknown wheel {wheel!r}", source=src, field=f"{role}.{wheel}",
                                     allowed=", ".join(WHEELS))
            entries.append(_entry(role, wheel, spec, src, f"{role}.{wheel}"))
    if not entries:
        raise UserInputError("the map names no channel", source=src)
    return entries


def _entry(role: str, wheel: str | None, spec: Any, src: str, key: str) -> MapEntry:
    if not isinstance(spec, dict):
        raise UserInputError("must be a table with 'channel'", source=src, field=key)
    unknown = sorted(set(spec) - KEYS)
    if unknown:
        raise UserInputError(f"unknown key(s) {', '.join(unknown)}", source=src, field=key, allowed=", ".join(sorted(KEYS)))
    if not isinstance(spec.get("channel"), str):
        raise UserInputError("missing key 'channel' (the channel's name in the file)", source=src, field=key)
    for k in ("scale", "offset"):
        if k in spec and (isinstance(spec[k], bool) or not isinstance(spec[k], (int, float))
                          or not math.isfinite(spec[k])):
            raise UserInputError("must be a finite number", source=src, field=f"{key}.{k}")
    return MapEntry(role, wheel, spec["channel"], spec.get("unit"), float(spec.get("scale", 1.0)),
                    float(spec.get("offset", 0.0)))


def _factor(unit: str, kinds: tuple[str, ...], field: str) -> tuple[float, str]:
    unit = unit.strip()
    if unit in ("", "-", "1"):
        return 1.0, kinds[0]
    if unit == "%":
        return 0.01, kinds[0]
    for kind in kinds:
        try:
            return to_si(f"1 {logger_unit(unit)}", kind, field=field), kind
        except UserInputError:
            continue
    raise UserInputError(f"unit {unit!r} does not fit", field=field, allowed=" or ".join(kinds))


def apply_map(recording: Recording, entries: list[MapEntry], source: str = "") -> Recording:
    """A new recording whose channels are the mapped roles (``wheel_speed.RL``…), in SI."""
    out = Recording(recording.source, recording.format)
    for e in entries:
        ch = recording.channel(e.channel)
        factor, kind = _factor(e.unit if e.unit is not None else ch.unit, ROLES[e.role], f"{source}: {e.name}.unit")
        unit = {"torque": "N*m", "angular_speed": "rad/s", "speed": "m/s", "dimensionless": "1"}[kind]
        out.channels[e.name] = Channel(e.name, ch.time, (ch.values * e.scale + e.offset) * factor, unit, ch.source)
    return out
