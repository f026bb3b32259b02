"""The cases of a sweep: grids from the command line (``--grid KEY=LO:HI:N``), lists from a file (``--cases``).

``KEY=LO:HI:N`` is N evenly spaced values from LO to HI (both included; units allowed and kept, ``vehicle.mass=15
t:19 t:5``); ``KEY=A,B,C`` lists the values. Several grids make their cartesian product, the first key varying
slowest, so case numbers are stable for a given command. A cases file is a CSV with one column per key (a
header line, one case per row) or a TOML file of ``[[cases]]`` tables. Values stay as the user wrote them
(numbers, or text with units) and are checked where they are used, by the parameter loader of the target.
"""

from __future__ import annotations

import csv
import io
import itertools
import math
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import UserInputError
from ..io_utils import read_input
from ..units import split_quantity

MAX_CASES = 100_000
MAX_GRID_POINTS = 10_000


def _number(text: str, *, field: str) -> tuple[float, str]:
    number, unit = split_quantity(text.strip(), field=field)
    if not math.isfinite(number):
        raise UserInputError(f"{text!r} is not a finite number", field=field)
    return number, unit


def _value(number: float, unit: str) -> Any:
    v = float(f"{number:.12g}")
    return f"{v:g} {unit}" if unit else v


def parse_grid(text: str, *, field: str = "--grid") -> tuple[str, list[Any]]:
    """``KEY=LO:HI:N`` or ``KEY=A,B,C`` → (key, values)."""
    key, sep, spec = text.partition("=")
    key = key.strip()
    if not sep or not key or not spec.strip():
        raise UserInputError(f"{text!r} is not KEY=LO:HI:N or KEY=A,B,C", field=field)
    parts = spec.split(":")
    if len(parts) == 3:
        lo, lo_unit = _number(parts[0], field=f"{field} {key}")
        hi, hi_unit = _number(parts[1], field=f"{field} {key}")
        try:
            n = int(parts[2])
        except ValueError:
            raise UserInputError(f"N = {parts[2]!r} is not an integer", field=f"{field} {key}") from None
        if not 1 <= n <= MAX_GRID_POINTS:
            raise UserInputError(f"N = {n}", field=f"{field} {key}", allowed=f"1 <= N <= {MAX_GRID_POINTS}")
        if lo_unit != hi_unit:
            raise UserInputError(f"LO and HI in different units ({lo_unit or 'none'}, {hi_unit or 'none'})",
                                 field=f"{field} {key}", allowed="the same unit for both")
        if n == 1 and lo != hi:
            raise UserInputError("N = 1 needs LO = HI", field=f"{field} {key}")
        return key, [_value(v, lo_unit) for v in np.linspace(lo, hi, n)]
    if len(parts) == 1:
        items = spec.split(",")
        if len(items) > MAX_GRID_POINTS:
            raise UserInputError(f"{len(items):,} values", field=f"{field} {key}",
                                 allowed=f"at most {MAX_GRID_POINTS:,}")
        values = []
        for item in items:
            number, unit = _number(item, field=f"{field} {key}")
            values.append(_value(number, unit))
        return key, values
    raise UserInputError(f"{spec!r} is neither LO:HI:N nor A,B,C", field=f"{field} {key}")


def grid_cases(grids: list[str]) -> tuple[list[str], list[dict[str, Any]]]:
    """The cartesian product of ``--grid`` options: (keys, cases)."""
    axes = [parse_grid(g) for g in grids]
    keys = [k for k, _ in axes]
    if len(set(keys)) != len(keys):
        raise UserInputError(f"a key given twice: {', '.join(keys)}", field="--grid")
    total = math.prod(len(v) for _, v in axes)
    if total > MAX_CASES:
        raise UserInputError(f"{total:,} cases", field="--grid", allowed=f"at most {MAX_CASES:,}")
    return keys, [dict(zip(keys, combo)) for combo in itertools.product(*(v for _, v in axes))]


def file_cases(path: str | Path) -> tuple[list[str], list[dict[str, Any]]]:
    """The cases of a CSV or TOML ``[[cases]]`` file: (keys, cases)."""
    path = Path(path)
    source = str(path)
    if path.suffix.lower() == ".toml":
        from ..params.loader import read_toml

        data = read_toml(path)
        cases = data.get("cases")
        if set(data) - {"cases"} or not isinstance(cases, list) or not cases or \
                not all(isinstance(c, dict) and c for c in cases):
            raise UserInputError("must hold only [[cases]] tables of KEY = value", source=source, field="cases")
        for i, c in enumerate(cases):
            for k, v in c.items():
                if isinstance(v, bool) or not isinstance(v, (int, float, str)):
                    raise UserInputError(f"case {i}: {k} must be a number or text with a unit", source=source,
                                         field=f"cases[{i}].{k}")
    elif path.suffix.lower() == ".csv":
        try:
            text = read_input(path, "cases").decode("utf-8")
        except UnicodeDecodeError:
            raise UserInputError("not UTF-8 text", source=source) from None
        rows = list(csv.reader(io.StringIO(text)))
        rows = [r for r in rows if any(c.strip() for c in r)]
        if len(rows) < 2:
            raise UserInputError("needs a header line of keys and at least one case", source=source)
        header = [h.strip() for h in rows[0]]
        if not all(header) or len(set(header)) != len(header):
            raise UserInputError("the header must name each key once", source=source, field="line 1")
        cases = []
        for line, row in enumerate(rows[1:], start=2):
            if len(row) != len(header):
                raise UserInputError(f"{len(row)} values for {len(header)} keys", source=source, field=f"line {line}")
            case = {}
            for k, cell in zip(header, row):
                number, unit = _number(cell, field=f"{source} line {line} {k}")
                case[k] = _value(number, unit)
            cases.append(case)
    else:
        raise UserInputError(f"{path.name!r} is not a cases file", field="--cases", allowed=".csv or .toml")
    if len(cases) > MAX_CASES:
        raise UserInputError(f"{len(cases):,} cases", source=source, allowed=f"at most {MAX_CASES:,}")
    keys = list(dict.fromkeys(k for c in cases for k in c))
    return keys, [dict(c) for c in cases]
