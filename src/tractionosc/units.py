"""Quantities at the boundary (SPEC §1): ``"70 km/h"``, ``"2000 rpm"``, ``"275 mm"`` become SI floats once.

Inside the package every number is SI (m, s, kg, N, N·m, rad, rad/s). A value given as a plain
number is taken to be SI already; a string is parsed by pint and converted to the SI unit of the
expected dimension, or refused with a message naming the field and the expected unit.
"""

from __future__ import annotations

import math
import re
from functools import lru_cache
from typing import Any

from .errors import UserInputError

#: Canonical SI unit for each physical kind the parameter files use. The key is what schemas name.
SI_UNITS: dict[str, str] = {
    "dimensionless": "dimensionless",
    "length": "m",
    "area": "m**2",
    "mass": "kg",
    "time": "s",
    "speed": "m/s",
    "acceleration": "m/s**2",
    "angle": "rad",
    "angular_speed": "rad/s",
    "force": "N",
    "torque": "N*m",
    "power": "W",
    "frequency": "Hz",
    "stiffness": "N/m",
    "damping": "N*s/m",
    "torsional_stiffness": "N*m/rad",
    "torsional_damping": "N*m*s/rad",
    "inertia": "kg*m**2",
    "pressure": "Pa",
    "current": "A",
    "voltage": "V",
    "torque_per_current": "N*m/A",
    "road_roughness": "m**3",
    "per_length": "1/m",
    "inverse_speed": "s/m",
}

_MAX_TEXT = 100
# what a quantity may contain before pint sees it: numbers, unit names, * / ** ^ ( ) and spaces
_QUANTITY_TEXT = re.compile(r"[0-9A-Za-zµ°%_.,+\-*/^() ]+")


@lru_cache(maxsize=1)
def _registry():
    import pint  # imported lazily: pint costs ~0.25 s and most commands never parse a quantity

    ureg = pint.UnitRegistry(autoconvert_offset_to_baseunit=True)
    return ureg


def unit_label(kind: str) -> str:
    """Human label of the SI unit of ``kind`` ("N*m" → "N·m")."""
    return SI_UNITS[kind].replace("**2", "²").replace("**3", "³").replace("*", "·")


def to_si(value: Any, kind: str, *, field: str | None = None, source: str | None = None) -> float:
    """Convert ``value`` (number or ``"number unit"`` string) to a float in the SI unit of ``kind``.

    Numbers are returned unchanged (they are SI by convention). Strings must carry a unit of the
    right dimension; a bare numeric string is accepted as SI. Booleans, NaN and other types are
    refused. Raises :class:`UserInputError` naming ``field`` and ``source``.
    """
    if kind not in SI_UNITS:
        raise KeyError(kind)
    if isinstance(value, bool):
        raise UserInputError(f"expected a number or a quantity in {unit_label(kind)}, got a boolean",
                             source=source, field=field)
    if isinstance(value, (int, float)):
        number = float(value)
    elif isinstance(value, str):
        number = _parse_quantity(value, kind, field=field, source=source)
    else:
        raise UserInputError(
            f"expected a number or a quantity string such as \"12 {SI_UNITS[kind]}\", got {type(value).__name__}",
            source=source, field=field)
    if not math.isfinite(number):
        raise UserInputError(f"value must be finite, got {value!r}", source=source, field=field)
    return number


def _parse_quantity(text: str, kind: str, *, field: str | None, source: str | None) -> float:
    text = text.strip()
    if len(text) > _MAX_TEXT:
        raise UserInputError(f"quantity text longer than {_MAX_TEXT} characters", source=source, field=field)
    try:
        return float(text)
    except ValueError:
        pass
    if not _QUANTITY_TEXT.fullmatch(text) or "__" in text:
        raise UserInputError(f"cannot read quantity {text!r}", source=source, field=field,
                             allowed=f"a number followed by a unit of {kind}, e.g. \"1 {SI_UNITS[kind]}\"")
    import pint

    ureg = _registry()
    target = SI_UNITS[kind]
    try:
        quantity = ureg.Quantity(text)
    except (pint.errors.PintError, ValueError, TypeError, AttributeError, SyntaxError, AssertionError,
            KeyError, IndexError) as exc:
        raise UserInputError(f"cannot read quantity {text!r} ({exc})", source=source, field=field,
                             allowed=f"a number followed by a unit of {kind}, e.g. \"1 {target}\"") from None
    if not isinstance(quantity, ureg.Quantity):
        return float(quantity)
    try:
        converted = quantity.to(target)
    except pint.errors.DimensionalityError:
        raise UserInputError(
            f"{text!r} is not a {kind.replace('_', ' ')}", source=source, field=field,
            allowed=f"units convertible to {unit_label(kind)}") from None
    # 15 significant digits: "2550 mm" is 2.55 m, not 2.5500000000000003 (still exact to 1e-15)
    return float(f"{float(converted.magnitude):.15g}")


#: How loggers and DBC files spell units that pint reads otherwise (``Nm`` is a nanometre to pint) or
#: not at all. Keys are compared after stripping spaces; values are pint spellings.
LOGGER_UNITS: dict[str, str] = {
    "Nm": "N*m", "N.m": "N*m", "N·m": "N*m", "kNm": "kN*m", "kN.m": "kN*m", "kN·m": "kN*m",
    "1/min": "rpm", "U/min": "rpm", "min-1": "rpm", "min^-1": "rpm", "RPM": "rpm", "r/min": "rpm",
    "kph": "km/h", "km/hr": "km/h", "kmh": "km/h", "KPH": "km/h", "°/s": "deg/s", "deg/sec": "deg/s",
    "sec": "s", "%": "percent",
}


def logger_unit(unit: str) -> str:
    """A unit as a logger or DBC writes it, in pint's spelling (``"Nm"`` → ``"N*m"``)."""
    text = unit.strip()
    return LOGGER_UNITS.get(text.replace(" ", ""), text)


def to_unit(value: Any, unit: str, *, field: str | None = None, source: str | None = None) -> float:
    """``value`` (a number, taken to be in ``unit`` already, or a quantity string) as a float in ``unit``.

    ``unit`` is the unit of a channel as its file gives it (see :func:`logger_unit`). A quantity with a
    unit needs a channel with a unit of the same dimension; the text is read by the same guarded
    parser as :func:`to_si` (a number and a unit, never an arithmetic expression on numbers).
    """
    if isinstance(value, bool):
        raise UserInputError("expected a number or a quantity, got a boolean", source=source, field=field)
    if isinstance(value, (int, float)):
        number = float(value)
    elif isinstance(value, str):
        text = value.strip()
        try:
            number = float(text)
        except ValueError:
            number = _convert_text(text, unit, field=field, source=source)
    else:
        raise UserInputError(f"expected a number or a quantity, got {type(value).__name__}", source=source, field=field)
    if not math.isfinite(number):
        raise UserInputError(f"value must be finite, got {value!r}", source=source, field=field)
    return number


def _convert_text(text: str, unit: str, *, field: str | None, source: str | None) -> float:
    import pint

    if len(text) > _MAX_TEXT or not _QUANTITY_TEXT.fullmatch(text) or "__" in text or "**" in text.split(" ", 1)[0]:
        raise UserInputError(f"cannot read quantity {text!r}", field=field, source=source,
                             allowed="a number followed by a unit, e.g. \"200 N*m\"")
    number_text, _, unit_text = text.partition(" ")
    try:
        magnitude = float(number_text)
    except ValueError:
        raise UserInputError(f"cannot read quantity {text!r}", field=field, source=source,
                             allowed="a number, a space and a unit, e.g. \"200 N*m\"") from None
    target = logger_unit(unit)
    if not target:
        raise UserInputError(f"{text!r} has a unit but the channel has none", field=field, source=source,
                             allowed="a plain number in the channel's own scale")
    ureg = _registry()
    try:
        factor = ureg.Quantity(1.0, logger_unit(unit_text)).to(target).magnitude
    except pint.errors.DimensionalityError:
        raise UserInputError(f"{text!r} does not convert to the channel's unit {unit!r}", field=field,
                             source=source) from None
    except (pint.errors.PintError, ValueError, TypeError, AttributeError, SyntaxError, AssertionError, KeyError,
            IndexError) as exc:
        raise UserInputError(f"cannot read unit in {text!r} or {unit!r} ({exc})", field=field, source=source) from None
    return float(f"{magnitude * float(factor):.15g}")
