"""The paper's odd quintic Stribeck law, eq. (8), and the brake characteristic of eq. (20).

``F(V) = k V (1 - g1 V² + g2 V⁴)`` with (erratum 1 of SPEC §2, eq. (9) corrected)

    g1 = (V21² + V22²) / (3 V21² V22²),     g2 = 1 / (5 V21² V22²).

With the factor 3 (missing in the printed eq. (9)):
``F'(V) = k (V² - V21²)(V² - V22²) / (V21² V22²)``, so F has a local maximum at V21 and a local
minimum at V22, and ``F(V22) = 2 k V22 (5 V21² - V22²) / (15 V21²)``. F > 0 for V > 0 iff
``V22 < sqrt(5) V21`` (eq. (10) corrected); the discriminant of eq. (15) is
``D = 9 g1² - 20 g2 = ((V22² - V21²)/(V21² V22²))² > 0`` (erratum 2). Validity check:
``0 < V21 < V22 < sqrt(5) V21`` and ``k > 0``.

Eq. (20) ``M_k(ω) = k ω (1 - g3 ω² + g4 ω⁴)`` is the same family in the wheel speed ω, with the
extrema at ω1 < ω2 and the same corrected relations and check.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any, ClassVar, Mapping

import numpy as np

from ..errors import LawDomainError
from .base import Law, param, register_law

SQRT5 = math.sqrt(5.0)


def quintic_coefficients(x1: float, x2: float) -> tuple[float, float]:
    """Corrected eq. (9): ``(g1, g2)`` placing the extrema of ``k x (1 - g1 x² + g2 x⁴)`` at x1, x2."""
    return (x1**2 + x2**2) / (3 * x1**2 * x2**2), 1.0 / (5 * x1**2 * x2**2)


def check_quintic(k: float, x1: float, x2: float, names: tuple[str, str, str]) -> None:
    """The validity condition ``k > 0``, ``0 < x1 < x2 < sqrt(5) x1``, with the reason on failure."""
    kn, n1, n2 = names
    allowed = f"{kn} > 0 and 0 < {n1} < {n2} < sqrt(5)*{n1}"
    if not k > 0:
        raise LawDomainError(f"{kn} must be > 0, got {k}", field=kn, allowed=allowed)
    if not x1 > 0:
        raise LawDomainError(f"{n1} must be > 0, got {x1}", field=n1, allowed=allowed)
    if not x2 > x1:
        raise LawDomainError(f"{n2} = {x2} must exceed {n1} = {x1}: the maximum at {n1} must come before "
                             f"the minimum at {n2}", field=n2, allowed=allowed)
    if not x2 < SQRT5 * x1:
        raise LawDomainError(
            f"{n2} = {x2} >= sqrt(5)*{n1} = {SQRT5 * x1:.6g}: the local minimum "
            f"F({n2}) = 2k{n2}(5{n1}^2 - {n2}^2)/(15{n1}^2) would be <= 0, so the force would reverse "
            f"sign while sliding", field=n2, allowed=allowed)


@register_law
@dataclasses.dataclass(frozen=True)
class StribeckPolynomial(Law):
    """Eq. (8) with the corrected eq. (9): ``F = k V (1 - g1 V² + g2 V⁴)``, odd in V (sliding speed)."""

    family: ClassVar[str] = "stribeck-poly"
    summary: ClassVar[str] = "F = k V (1 - g1 V^2 + g2 V^4), max at V21, min at V22 (eq. 8, corrected eq. 9)"
    example: ClassVar[dict] = {"k": 1.0, "V21": 1.0, "V22": 2.0}
    example_range: ClassVar[tuple[float, float]] = (-3.0, 3.0)

    k: float = param("damping", "initial slope k (N s/m)")
    V21: float = param("speed", "speed of the local maximum V21 (m/s)")
    V22: float = param("speed", "speed of the local minimum V22 (m/s)")

    def check(self) -> None:
        check_quintic(self.k, self.V21, self.V22, ("k", "V21", "V22"))

    @property
    def g1(self) -> float:
        return quintic_coefficients(self.V21, self.V22)[0]

    @property
    def g2(self) -> float:
        return quintic_coefficients(self.V21, self.V22)[1]

    def parameters(self) -> dict[str, float]:
        return {"k": self.k, "V21": self.V21, "V22": self.V22}

    @staticmethod
    def formula(x: Mapping[str, Any], p: Mapping[str, Any], xp: Any) -> Any:
        v = x["v"]
        g1 = (p["V21"] ** 2 + p["V22"] ** 2) / (3 * p["V21"] ** 2 * p["V22"] ** 2)
        g2 = 1 / (5 * p["V21"] ** 2 * p["V22"] ** 2)
        return p["k"] * v * (1 - g1 * v**2 + g2 * v**4)

    def derivative(self, v: Any) -> Any:
        """Closed form ``F'(V) = k (V² - V21²)(V² - V22²)/(V21² V22²)``."""
        return self.k * (v**2 - self.V21**2) * (v**2 - self.V22**2) / (self.V21**2 * self.V22**2)

    @property
    def force_at_minimum(self) -> float:
        """Closed form ``F(V22) = 2 k V22 (5 V21² - V22²) / (15 V21²)`` (> 0 by the check)."""
        return 2 * self.k * self.V22 * (5 * self.V21**2 - self.V22**2) / (15 * self.V21**2)

    @property
    def discriminant(self) -> float:
        """``D = 9 g1² - 20 g2`` of eq. (15) (erratum 2: equals ((V22² - V21²)/(V21² V22²))²)."""
        return 9 * self.g1**2 - 20 * self.g2

    def self_check(self) -> list[str]:
        """The numerical extrema against V21, V22, the closed-form F(V22) and D (errata 1, 2)."""
        v = np.linspace(0, 1.2 * self.V22, 200001)
        f = self(v)
        i_max = np.argmax(f[v < 0.5 * (self.V21 + self.V22)])
        sel = v > 0.5 * (self.V21 + self.V22)
        i_min = np.argmin(f[sel])
        return [f"numerical local max at V = {v[i_max]:.5f} (V21 = {self.V21:g}); local min at "
                f"V = {v[sel][i_min]:.5f} (V22 = {self.V22:g}); F(V22) = {self(self.V22):.6g} "
                f"vs closed form {self.force_at_minimum:.6g}; D = {self.discriminant:.6g} vs "
                f"((V22²−V21²)/(V21²V22²))² = {((self.V22**2 - self.V21**2) / (self.V21**2 * self.V22**2))**2:.6g}"]


@register_law
@dataclasses.dataclass(frozen=True)
class BrakeTorque(Law):
    """Eq. (20): brake torque ``M_k(ω) = k ω (1 - g3 ω² + g4 ω⁴)``, same corrected relations as (9)."""

    family: ClassVar[str] = "brake-poly"
    variables: ClassVar[tuple[str, ...]] = ("omega",)
    variable_kinds: ClassVar[tuple[str, ...]] = ("angular_speed",)
    output: ClassVar[tuple[str, str]] = ("M_k", "torque")
    role: ClassVar[str] = "brake"  # a torque of wheel speed: the twin's [brake_law], not a contact law
    summary: ClassVar[str] = "M_k = k w (1 - g3 w^2 + g4 w^4), max at w1, min at w2 (eq. 20)"
    example: ClassVar[dict] = {"k": 1.0, "omega1": 1.0, "omega2": 2.0}
    example_range: ClassVar[tuple[float, float]] = (-3.0, 3.0)

    k: float = param("torsional_damping", "initial slope k (N m s/rad)")
    omega1: float = param("angular_speed", "wheel speed of the torque maximum (rad/s)")
    omega2: float = param("angular_speed", "wheel speed of the torque minimum (rad/s)")

    def check(self) -> None:
        check_quintic(self.k, self.omega1, self.omega2, ("k", "omega1", "omega2"))

    def parameters(self) -> dict[str, float]:
        return {"k": self.k, "omega1": self.omega1, "omega2": self.omega2}

    @staticmethod
    def formula(x: Mapping[str, Any], p: Mapping[str, Any], xp: Any) -> Any:
        w = x["omega"]
        g3 = (p["omega1"] ** 2 + p["omega2"] ** 2) / (3 * p["omega1"] ** 2 * p["omega2"] ** 2)
        g4 = 1 / (5 * p["omega1"] ** 2 * p["omega2"] ** 2)
        return p["k"] * w * (1 - g3 * w**2 + g4 * w**4)

    def self_check(self) -> list[str]:
        """The numerical maximum against ω1."""
        w = np.linspace(0, 1.2 * self.omega2, 200001)
        m = self(w)
        return [f"numerical max at ω = {w[np.argmax(m[w < 0.5 * (self.omega1 + self.omega2)])]:.5f} "
                f"(ω1 = {self.omega1:g})"]
