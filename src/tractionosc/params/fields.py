"""Field helper for parameter schemas: every quantity declares its unit kind and its constraints."""

from __future__ import annotations

from typing import Any

from pydantic import ConfigDict, Field

#: strict: a number is a number and a boolean a boolean (`shaft_stiffness = true` is not 1 N·m/rad, `dual_tires = "yes"`
#: is not true); an int is still taken for a float.
FROZEN = ConfigDict(frozen=True, extra="forbid", validate_default=True, allow_inf_nan=False, strict=True)


def quantity(kind: str, description: str, default: Any = ..., **constraints: Any) -> Any:
    """A float field in SI; ``kind`` names its unit (see :data:`tractionosc.units.SI_UNITS`).

    ``constraints`` are pydantic's ``gt``/``ge``/``lt``/``le``. The loader converts ``"12 km/h"``
    strings of this kind to SI before validation.
    """
    return Field(default, description=description, json_schema_extra={"kind": kind}, **constraints)


def kind_of(field_info: Any) -> str | None:
    """The unit kind a schema field declares (see :func:`quantity`), or None."""
    extra = field_info.json_schema_extra
    return extra.get("kind") if isinstance(extra, dict) else None
