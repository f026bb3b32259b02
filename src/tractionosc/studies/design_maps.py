"""The report's design maps (issue 13): the paper's dry turn over two 3 × 3 grids against road friction, each
with active damping off and on, every cell simulated and linearised inside the inner wheel's oscillation zone
(:func:`tractionosc.sweeps.maps.design_map`)."""

from __future__ import annotations

import os
from dataclasses import dataclass

import xarray as xr

#: The maps: (name, x grid, y grid); each is made with active damping off and on.
MAPS = (("cm-mu", "drive.shaft_stiffness=0.8e5:2e5:3", "road.mu=0.4:0.9:3"),
        ("rear-load-mu", "vehicle.rear_axle_load=9 t:13 t:3", "road.mu=0.4:0.9:3"))
SCENARIO = "turn-accel-dry"
AT = 8.0  # s: the operating point inside the oscillation zone of the inner wheel


@dataclass(frozen=True)
class DesignMap:
    name: str
    active_damping: bool
    map: xr.Dataset  #: :func:`tractionosc.sweeps.maps.design_map`'s cells


def design_maps(maps=MAPS, workers: int | None = None) -> list[DesignMap]:
    """Every map of ``maps`` with active damping off, then on (closed loop, so that it enters the modes)."""
    from ..sweeps.maps import design_map

    workers = workers or min(2, os.cpu_count() or 1)
    out = []
    for name, x, y in maps:
        for damping in (False, True):
            sets = {"active_damping.enabled": True} if damping else {}
            out.append(DesignMap(name, damping, design_map(SCENARIO, x, y, sets=sets, at=AT, closed_loop=True,
                                                           workers=workers)))
    return out
