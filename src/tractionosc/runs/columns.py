"""Which columns of a run's per-wheel and per-motor arrays belong to the driven wheels (the run's ``motor_wheel``
coordinate): selectors the studies, the sweeps and the report share; they run nothing."""

from __future__ import annotations

from ..bus.layout import WHEELS


def motor_of(ds, wheel: str) -> int:
    """Column of the first motor that drives ``wheel`` in a run's per-motor arrays."""
    return list(ds["motor_wheel"].values).index(wheel)


def driven_columns(ds) -> list[int]:
    """Wheel columns of the wheels that carry a motor in the run ``ds``."""
    driven = set(ds["motor_wheel"].values)
    return [i for i, w in enumerate(WHEELS) if w in driven]
