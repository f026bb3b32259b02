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
# A quantity is a number and a unit, never an arithmetic expression on numbers ("9**9**9 m/s" would
# make pint compute 9**9**9): the number is read by float(), the unit text must consist of unit names,
# * / ** ^ ( ) and small integer exponents, and pint parses it as units only.
_NUMBER = re.compile(r"\s*([+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?)\s*(.*)", re.ASCII | re.DOTALL)
_UNIT_TOKEN = re.compile(r"\s*(?:(?P<name>[A-Za-zµΩ°%_]+)|(?P<op>\*\*|[*/^()])|(?P<int>[+-]?[0-9]+))", re.ASCII)
_MAX_EXPONENT = 4


def _unit_text_ok(text: str) -> bool:
    """Whether ``text`` is a unit expression: names, operators, exponents of at most 4 after ** or ^."""
    pos, previous, names = 0, None, 0
    text = text.strip()
    while pos < len(text):
        m = _UNIT_TOKEN.match(text, pos)
        if m is None or m.end() == pos:
            return False
        if m.group("int") is not None:
            leading_one = previous is None and m.group("int") == "1" and text[m.end():].lstrip().startswith("/")
            if not (previous in ("**", "^") and abs(int(m.group("int"))) <= _MAX_EXPONENT) and not leading_one:
                return False
        if m.group("name"):
            if "__" in m.group("name"):
                return False
            names += 1
        previous = m.group("name") or m.group("op") or m.group("int")
        pos = m.end()
    return names > 0


def split_quantity(text: str, *, field: str | None = None, source: str | None = None,
                   example: str = "1 m/s") -> tuple[float, str]:
    """``"2.5e3 kg/m**3"`` → ``(2500.0, "kg/m**3")`` (the unit may be empty); refuses everything else."""
    if len(text) > _MAX_TEXT:
        raise UserInputError(f"quantity text longer than {_MAX_TEXT} characters", source=source, field=field)
    m = _NUMBER.fullmatch(text)
    unit = m.group(2).strip() if m else ""
    if m is None or (unit and not _unit_text_ok(unit)):
        raise UserInputError(f"cannot read quantity {text!r}", source=source, field=field,
                             allowed=f"a number and a unit, e.g. \"{example}\"")
    number = float(m.group(1))
    if not math.isfinite(number):
        raise UserInputError(f"value must be finite, got {text!r}", source=source, field=field)
    return number, unit


@lru_cache(maxsize=1)
def registry():
    """The one pint unit registry of the package (built on first use)."""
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
    if text.lower() in ("nan", "inf", "+inf", "-inf", "infinity", "-infinity"):
        raise UserInputError(f"value must be finite, got {text!r}", source=source, field=field)
    target = SI_UNITS[kind]
    number, unit = split_quantity(text, field=field, source=source, example=f"1 {target}")
    if not unit:
        return number
    return _converted(number, unit, target, text, kind.replace("_", " "), field=field, source=source)


def _converted(number: float, unit: str, target: str, text: str, what: str, *, field, source) -> float:
    import pint

    ureg = registry()
    try:
        factor = (1.0 * ureg.parse_units(logger_unit(unit))).to(target).magnitude
    except pint.errors.DimensionalityError:
        raise UserInputError(f"{text!r} is not a {what}", source=source, field=field,
                             allowed=f"units convertible to {target.replace('**', '^')}") from None
    except (pint.errors.PintError, ValueError, TypeError, AttributeError, SyntaxError, AssertionError, KeyError,
            IndexError, ZeroDivisionError) as exc:
        raise UserInputError(f"cannot read the unit of {text!r} ({str(exc)[:80]})", source=source, field=field,
                             allowed=f"a number and a unit, e.g. \"1 {target}\"") from None
    value = number * float(factor)
    if not math.isfinite(value):
        raise UserInputError(f"{text!r} overflows in {target}", source=source, field=field)
    # 15 significant digits: "2550 mm" is 2.55 m, not 2.5500000000000003 (still exact to 1e-15)
    return float(f"{value:.15g}")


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
    number, unit_text = split_quantity(text, field=field, source=source, example="200 N*m")
    if not unit_text:
        return number
    target = logger_unit(unit)
    if not target:
        raise UserInputError(f"{text!r} has a unit but the channel has none", field=field, source=source,
                             allowed="a plain number in the channel's own scale")
    return _converted(number, unit_text, target, text, f"quantity in the channel's unit {unit!r}", field=field,
                      source=source)


def unit_factor(unit: str, kind: str, *, what: str, field: str | None = None, source: str | None = None) -> float:
    """The factor that takes a channel's values in ``unit`` (as its file spells it) to the SI unit of
    ``kind``; a channel without a unit, or with one of another dimension, is refused naming ``what``."""
    import pint

    target = SI_UNITS[kind]
    label = kind.replace("_", " ")
    allowed = f"a channel in units convertible to {target.replace('**', '^')}"
    if not unit.strip():
        raise UserInputError(f"{what} has no unit: cannot tell whether it is a {label}", source=source, field=field,
                             allowed=allowed)
    try:
        factor = float((1.0 * registry().parse_units(logger_unit(unit))).to(target).magnitude)
    except pint.errors.DimensionalityError:
        raise UserInputError(f"{what} is in {unit}, not a {label}", source=source, field=field,
                             allowed=allowed) from None
    except (pint.errors.PintError, ValueError, TypeError, AttributeError, SyntaxError, AssertionError, KeyError,
            IndexError, ZeroDivisionError):
        raise UserInputError(f"{what}: cannot read its unit {unit[:40]!r}", source=source, field=field,
                             allowed=allowed) from None
    if not (math.isfinite(factor) and factor > 0):
        raise UserInputError(f"{what}: its unit {unit[:40]!r} has no finite scale", source=source, field=field)
    return factor
