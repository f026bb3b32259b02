"""Rational adhesion curve, eq. (7) corrected (SPEC §2 erratum 3).

The printed eq. (7), ``μ = 2 μ_p s_p (s/s_p² + s²)``, is garbled; the model of the paper's
reference [16] is the rational curve

    μ(s) = 2 μ_p s_p s / (s_p² + s²),      F = μ(s) F_z,

odd in s, with its peak ``μ(s_p) = μ_p`` (and ``μ(-s_p) = -μ_p``), slope ``2 μ_p / s_p`` at 0 and
``μ -> 0`` as ``|s| -> inf``. The slip s is whichever definition of SPEC §1 the caller uses (the
paper pairs it with eq. (6) in traction and eq. (5) in braking; see :mod:`tractionosc.slip`).
"""

from __future__ import annotations

import dataclasses
from typing import Any, ClassVar, Mapping

import numpy as np

from ..errors import LawDomainError
from .base import Law, param, register_law


@register_law
@dataclasses.dataclass(frozen=True)
class RationalAdhesion(Law):
    """``F = F_z 2 μ_p s_p s / (s_p² + s²)``."""

    family: ClassVar[str] = "rational"
    variables: ClassVar[tuple[str, ...]] = ("s",)
    variable_kinds: ClassVar[tuple[str, ...]] = ("dimensionless",)
    summary: ClassVar[str] = "F = Fz * 2 mu_p s_p s / (s_p^2 + s^2), peak mu_p at s = s_p (eq. 7 corrected)"
    example: ClassVar[dict] = {"mu_p": 0.8, "s_p": 0.1, "fz": 1.0}
    example_range: ClassVar[tuple[float, float]] = (-1.0, 1.0)

    mu_p: float = param("dimensionless", "peak adhesion coefficient μ_p")
    s_p: float = param("dimensionless", "slip at the peak s_p")
    fz: float = param("force", "vertical load F_z (N)", 1.0)

    def check(self) -> None:
        allowed = "mu_p > 0, s_p > 0, fz > 0"
        for name in ("mu_p", "s_p", "fz"):
            if not getattr(self, name) > 0:
                raise LawDomainError(f"{name} must be > 0, got {getattr(self, name)}", field=name, allowed=allowed)

    @staticmethod
    def formula(x: Mapping[str, Any], p: Mapping[str, Any], xp: Any) -> Any:
        s = x["s"]
        return p["fz"] * 2 * p["mu_p"] * p["s_p"] * s / (p["s_p"] ** 2 + s**2)

    def mu(self, s: Any) -> Any:
        """Adhesion coefficient μ(s) (the law divided by F_z)."""
        return self(s) / self.fz

    @property
    def reference_load(self) -> float:
        """F_z, the load the law's force is for."""
        return self.fz

    def self_check(self) -> list[str]:
        """The numerical peak of μ(s) against μ_p at s_p."""
        s = np.linspace(0, 1, 1000001)
        mu = self.mu(s)
        return [f"numerical peak μ = {mu.max():.6f} at s = {s[np.argmax(mu)]:.5f} (μ_p = {self.mu_p:g}, "
                f"s_p = {self.s_p:g})"]
