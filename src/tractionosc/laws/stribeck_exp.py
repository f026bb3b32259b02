"""Exponential Stribeck curve (SPEC §2; Armstrong-Hélouvry 1994, Canudas de Wit et al. 1995).

``F(v) = sgn(v) [F_c + (F_s - F_c) exp(-(|v|/v_s)^δ)] + σ2 v`` with ``F_s >= F_c > 0``,
``v_s > 0``, ``δ > 0``, ``σ2 >= 0``. ``v`` is the sliding velocity; ``F(0±) = ±F_s``.
"""

from __future__ import annotations

import dataclasses
from typing import Any, ClassVar, Mapping

from ..errors import LawDomainError
from .base import Law, param, register_law


def stribeck_magnitude(speed: Any, p: Mapping[str, Any], xp: Any) -> Any:
    """``g(|v|) = F_c + (F_s - F_c) exp(-(|v|/v_s)^δ)``; shared with LuGre's steady state."""
    return p["Fc"] + (p["Fs"] - p["Fc"]) * xp.exp(-((speed / p["vs"]) ** p["delta"]))


def check_stribeck(Fs: float, Fc: float, vs: float, delta: float, sigma2: float) -> None:
    """Refuse parameters outside the exponential Stribeck law's domain (Fs >= Fc > 0, vs > 0, delta > 0, sigma2
    >= 0)."""
    allowed = "Fs >= Fc > 0, vs > 0, delta > 0, sigma2 >= 0"
    if not Fc > 0:
        raise LawDomainError(f"Fc must be > 0, got {Fc}", field="Fc", allowed=allowed)
    if not Fs >= Fc:
        raise LawDomainError(f"Fs = {Fs} is below Fc = {Fc}", field="Fs", allowed=allowed)
    if not vs > 0:
        raise LawDomainError(f"vs must be > 0, got {vs}", field="vs", allowed=allowed)
    if not delta > 0:
        raise LawDomainError(f"delta must be > 0, got {delta}", field="delta", allowed=allowed)
    if not sigma2 >= 0:
        raise LawDomainError(f"sigma2 must be >= 0, got {sigma2}", field="sigma2", allowed=allowed)


@register_law
@dataclasses.dataclass(frozen=True)
class StribeckExponential(Law):
    """``F = sgn(v)[F_c + (F_s - F_c) e^{-(|v|/v_s)^δ}] + σ2 v``."""

    family: ClassVar[str] = "stribeck-exp"
    summary: ClassVar[str] = "F = sgn(v)[Fc + (Fs - Fc) exp(-(|v|/vs)^delta)] + sigma2 v"
    example: ClassVar[dict] = {"Fs": 1.5, "Fc": 1.0, "vs": 0.1, "delta": 2.0, "sigma2": 0.4}
    example_range: ClassVar[tuple[float, float]] = (-0.5, 0.5)

    Fs: float = param("force", "static (breakaway) force F_s (N)")
    Fc: float = param("force", "Coulomb force F_c (N)")
    vs: float = param("speed", "Stribeck speed v_s (m/s)")
    delta: float = param("dimensionless", "Stribeck exponent δ", 2.0)
    sigma2: float = param("damping", "viscous coefficient σ2 (N s/m)", 0.0)

    def check(self) -> None:
        check_stribeck(self.Fs, self.Fc, self.vs, self.delta, self.sigma2)

    @staticmethod
    def formula(x: Mapping[str, Any], p: Mapping[str, Any], xp: Any) -> Any:
        v = x["v"]
        return xp.sign(v) * stribeck_magnitude(xp.abs(v), p, xp) + p["sigma2"] * v

    def static_limit(self, p: Mapping[str, Any]) -> Any:
        """F_s, the force at v = 0±."""
        return p["Fs"]
