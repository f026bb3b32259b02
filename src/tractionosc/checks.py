"""Checks of plain values that the API functions share: one line naming the option, before any work.

The command line passes its options on unchecked (docs/extending.md, "Adding a command-line verb"), so that a
Python caller of the same function gets the same error; the ``field`` names are the command line's options.
"""

from __future__ import annotations

import math
from typing import Any

from .errors import UserInputError


def positive_time(value: Any, field: str = "--t-end") -> None:
    """``value`` (s) is None or a finite time > 0."""
    if value is not None and not (_is_number(value) and math.isfinite(value) and value > 0):
        raise UserInputError(f"must be a finite time > 0, got {value}", field=field)


def finite(value: Any, field: str) -> None:
    """``value`` is a finite number."""
    if not (_is_number(value) and math.isfinite(value)):
        raise UserInputError(f"must be a finite number, got {value}", field=field)


def above(value: Any, low: float, field: str) -> None:
    """``value`` is a finite number > ``low``."""
    if not (_is_number(value) and math.isfinite(value) and value > low):
        raise UserInputError(f"must be a finite number > {low:g}, got {value}", field=field)


def count(value: Any, field: str, low: int = 1) -> None:
    """``value`` is None or an integer >= ``low``."""
    if value is not None and (isinstance(value, bool) or not isinstance(value, int) or value < low):
        raise UserInputError(f"must be >= {low}, got {value}", field=field)


def band(value: Any, field: str = "--band") -> Any:
    """``value`` is None or ``(LOW, HIGH)`` with 0 <= LOW < HIGH, both finite; returned as given."""
    if value is not None and not (len(value) == 2 and all(_is_number(v) for v in value)
                                  and 0 <= value[0] < value[1] and math.isfinite(value[1])):
        raise UserInputError(f"need 0 <= LOW < HIGH (finite), got {' '.join(str(v) for v in value)}", field=field)
    return value


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)
