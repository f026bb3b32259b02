"""Tyre forces from any friction law of SPEC §2 instead of the ``.tir`` file (scenario ``[tire_law]``).

A law of §2 gives the longitudinal force of one wheel as a function of its variable: the slip
(``rational``, ``pacejka``: the transient κ' of :mod:`.tire`) or the sliding speed (``coulomb``,
``stribeck-poly``, ``stribeck-exp``, ``expression``, ``lugre`` through its steady-sliding curve:
the slip velocity ``ω r_e − v_x``, taken as ``κ' max(|v_x|, v_low)`` so that it relaxes like the
slip). Its force is read as the force at a reference load and scaled with the actual load of each
wheel, ``F_x = (F_z / F_ref) F_law(x)``: ``F_ref`` is the law's own load parameter where it has one
(``rational``: ``fz``; ``pacejka``: its load) and otherwise the static load of a rear (driven)
wheel, the wheel the paper's drive model F(V₂sk) describes. The lateral force stays the file's pure-slip F_y(α'), reduced by the
friction ellipse ``sqrt(1 − (F_x/F_x,max)²)`` with ``F_x,max`` the law's largest force over the
table. The law is tabulated once (4001 points, value and slope) and read by the compiled twin with
the same C¹ Hermite interpolation as the road; the brake law (eq. 20) is a torque, not a tyre law.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Mapping

import numpy as np

from ..errors import UserInputError
from ..laws import make_law

N_POINTS = 4001
SLIP_RANGE = 1.5  # |κ'| (the transient-slip windup limit)
SPEED_RANGE = 40.0  # m/s of slip velocity
SLIP_KIND = 0
SPEED_KIND = 1


@dataclass(frozen=True)
class LawTable:
    family: str
    kind: int
    x0: float
    dx: float
    force: np.ndarray  # N at the reference load
    slope: np.ndarray
    peak: float
    reference_load: float | None  # the law's own ``fz`` (N), if it has one
    law: Any = None  # the law object itself (rigs compare the twin against it)

    def as_vector(self) -> np.ndarray:
        """Values then slopes: the block of the parameter vector."""
        return np.concatenate([self.force, self.slope])


def tabulate(mapping: Mapping[str, Any], *, source: str) -> LawTable:
    """A §2 law given in a scenario's [tire_law] table, tabulated for the compiled twin."""
    data = dict(mapping)
    family = data.pop("law", None)
    if not isinstance(family, str):
        raise UserInputError("missing key", source=source, field="tire_law.law",
                             allowed="a law family of `tractionosc laws list` except brake-poly")
    from ..laws import LAWS, ensure_registered

    ensure_registered()
    if family in LAWS and LAWS[family].role != "friction":
        raise UserInputError(f"{family} is a {LAWS[family].role} law, not a tyre force law", source=source,
                             field="tire_law.law", allowed="a law family of `tractionosc laws list` with role friction")
    law = make_law(family, data, source=source, prefix="tire_law")
    kind_name = law.variable_kinds[0]
    if kind_name == "dimensionless":
        kind, span = SLIP_KIND, SLIP_RANGE
    elif kind_name == "speed":
        kind, span = SPEED_KIND, SPEED_RANGE
    else:
        raise UserInputError(f"law {family!r} has a {kind_name} variable", source=source, field="tire_law.law",
                             allowed="a law of slip or of sliding speed")
    x = np.linspace(-span, span, N_POINTS)
    force = np.asarray(law.steady_force(x), float) * np.ones_like(x)  # a law with states: in steady sliding
    if not np.all(np.isfinite(force)):
        raise UserInputError(f"law {family!r} is not finite over ±{span:g}", source=source, field="tire_law")
    dx = x[1] - x[0]
    slope = np.gradient(force, dx, edge_order=2)
    ref = law.reference_load
    return LawTable(family, kind, float(x[0]), float(dx), force, slope, float(np.max(np.abs(force))),
                    float(ref) if ref else None, law)
