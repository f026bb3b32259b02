"""Coulomb friction with stiction (SPEC §2, the paper's Fig. 2a).

While sticking the friction force can take any value with ``|F| <= R1`` (static limit); when
sliding it is ``F = R2 sgn(v)`` with ``R1 >= R2 > 0``. ``v`` is the sliding velocity of the body
relative to the surface; the force *on the body* is ``-F`` (it opposes sliding). The exact law is
non-smooth, so the simulation engine treats it as a switch with events; :meth:`Coulomb.formula`
is the **regularised** kinetic curve used where a smooth function is needed:

* ``regularisation = "tanh"``: ``F = R2 tanh(v/eps)``
* ``regularisation = "atan"``: ``F = R2 (2/pi) atan(v/eps)``

Both tend to ``R2 sgn(v)`` pointwise for ``v != 0`` as ``eps -> 0`` (tested), with error
``<= R2 * 2 exp(-2|v|/eps)`` for tanh and ``~ R2 * 2 eps/(pi |v|)`` for atan.
"""

from __future__ import annotations

import dataclasses
from typing import Any, ClassVar, Mapping

import numpy as np

from ..errors import LawDomainError
from .base import Law, param, register_law

REGULARISATIONS = ("tanh", "atan")


@register_law
@dataclasses.dataclass(frozen=True)
class Coulomb(Law):
    """Coulomb static/kinetic friction; exact switch in the engine, regularised here."""

    family: ClassVar[str] = "coulomb"
    summary: ClassVar[str] = "|F| <= R1 sticking, F = R2 sgn(v) sliding; regularised R2 tanh(v/eps)"
    example: ClassVar[dict] = {"static": 1.0, "kinetic": 0.6, "eps": 0.01}
    example_range: ClassVar[tuple[float, float]] = (-0.2, 0.2)

    static: float = param("force", "R1, static friction limit (N)")
    kinetic: float = param("force", "R2, kinetic friction force (N)")
    eps: float = param("speed", "regularisation speed eps (m/s) of the smooth form", 1e-3)
    regularisation: str = dataclasses.field(default="tanh", metadata={"doc": "tanh or atan"})

    def check(self) -> None:
        if not self.kinetic > 0:
            raise LawDomainError(f"kinetic friction must be > 0, got {self.kinetic}", field="kinetic",
                                 allowed="R1 >= R2 > 0")
        if not self.static >= self.kinetic:
            raise LawDomainError(f"static limit {self.static} is below the kinetic force {self.kinetic}",
                                 field="static", allowed="R1 >= R2 > 0")
        if not self.eps > 0:
            raise LawDomainError(f"eps must be > 0, got {self.eps}", field="eps", allowed="eps > 0")
        if self.regularisation not in REGULARISATIONS:
            raise LawDomainError(f"unknown regularisation {self.regularisation!r}", field="regularisation",
                                 allowed=" or ".join(REGULARISATIONS))

    def parameters(self) -> dict[str, float]:
        return {"R1": self.static, "R2": self.kinetic, "eps": self.eps,
                "atan": 1.0 if self.regularisation == "atan" else 0.0}

    def parameter_kinds(self) -> dict[str, str]:
        return {"R1": "force", "R2": "force", "eps": "speed", "atan": ""}

    @staticmethod
    def formula(x: Mapping[str, Any], p: Mapping[str, Any], xp: Any) -> Any:
        v = x["v"]
        if float(p["atan"]) == 1.0:
            return p["R2"] * 2 / xp.pi * xp.atan(v / p["eps"])
        return p["R2"] * xp.tanh(v / p["eps"])

    def parameter_symbols(self):
        import sympy as sp

        syms = super().parameter_symbols()
        syms["atan"] = sp.Integer(1 if self.regularisation == "atan" else 0)
        return syms

    # ---- contact semantics: the exact switch -----------------------------------------------
    def static_limit(self, p: Mapping[str, Any]) -> Any:
        """R1."""
        return p["R1"]

    def kinetic_magnitude(self, speed: Any, p: Mapping[str, Any], xp: Any) -> Any:
        """R2 (the formula is the regularised curve; the kinetic force itself is constant)."""
        return p["R2"]

    def self_check(self) -> list[str]:
        """The regularised curve's distance from the exact one for three ε."""
        v = np.array([1e-2, 1e-1])
        errs = [float(np.max(np.abs(Coulomb(self.static, self.kinetic, eps)(v) - self.sliding_force(v))))
                for eps in (1e-2, 1e-3, 1e-4)]
        return ["max |regularised − exact| at v ∈ {0.01, 0.1} m/s for ε = 1e-2, 1e-3, 1e-4: "
                + ", ".join(f"{e:.3g}" for e in errs) + " N"]

    # ---- exact (switch) form ------------------------------------------------------------
    def sliding_force(self, v: Any) -> Any:
        """Exact kinetic force ``R2 sgn(v)`` (zero at ``v = 0``, where the stick branch applies)."""
        return self.kinetic * np.sign(v)

    def can_stick(self, required_force: Any) -> Any:
        """True where the force needed to keep sticking stays within the static limit ``R1``."""
        return np.abs(required_force) <= self.static
