"""LuGre dynamic friction (Canudas de Wit, Olsson, Åström, Lischinsky, IEEE TAC 40(3), 1995).

Internal bristle state z (m)::

    dz/dt = v - σ0 |v| z / g(v),     g(v) = F_c + (F_s - F_c) exp(-(|v|/v_s)^δ)
    F     = σ0 z + σ1 dz/dt + σ2 v

with v the sliding velocity. At steady sliding ``z = sgn(v) g(v)/σ0`` and ``F = sgn(v) g(v) + σ2 v``,
the exponential Stribeck curve (tested). σ0 is large (10⁵ N/m typical), which makes the model
stiff: simulate it with an implicit solver.
"""

from __future__ import annotations

import dataclasses
from functools import cached_property
from typing import Any, Callable, ClassVar, Mapping

import numpy as np

from ..errors import LawDomainError
from ..symbolic.namespaces import NUMPY, SYMPY
from .base import Law, compile_expression, param, register_law
from .stribeck_exp import check_stribeck, stribeck_magnitude


@register_law
@dataclasses.dataclass(frozen=True)
class LuGre(Law):
    """LuGre friction force ``F(v, z)`` and bristle dynamics ``dz/dt(v, z)``."""

    family: ClassVar[str] = "lugre"
    variables: ClassVar[tuple[str, ...]] = ("v", "z")
    variable_kinds: ClassVar[tuple[str, ...]] = ("speed", "length")
    summary: ClassVar[str] = "dz/dt = v - s0|v|z/g(v), F = s0 z + s1 dz/dt + s2 v (Canudas de Wit 1995)"
    example: ClassVar[dict] = {"sigma0": 1e5, "sigma1": 316.0, "sigma2": 0.4, "Fc": 1.0, "Fs": 1.5, "vs": 0.01}
    example_range: ClassVar[tuple[float, float]] = (-0.05, 0.05)

    sigma0: float = param("stiffness", "bristle stiffness σ0 (N/m)")
    sigma1: float = param("damping", "bristle damping σ1 (N s/m)")
    sigma2: float = param("damping", "viscous coefficient σ2 (N s/m)")
    Fc: float = param("force", "Coulomb force F_c (N)")
    Fs: float = param("force", "static force F_s (N)")
    vs: float = param("speed", "Stribeck speed v_s (m/s)")
    delta: float = param("dimensionless", "Stribeck exponent δ", 2.0)
    states: ClassVar[tuple[tuple[str, str, str], ...]] = (("z", "m", "LuGre bristle deflection"),)
    stiff: ClassVar[bool] = True  # σ0 ~ 1e5 N/m: the bristle relaxes in microseconds

    def state_rates(self, x: Mapping[str, Any], p: Mapping[str, Any], xp: Any) -> dict[str, Any]:
        """``dz/dt``."""
        return {"z": self.z_rate(x, p, xp)}

    def steady_force(self, v: Any) -> Any:
        """The steady-sliding curve (bristle at rest): :meth:`steady_state`."""
        return self.steady_state(v)

    def self_check(self) -> list[str]:
        """The force with the bristle at its steady deflection against the Stribeck curve."""
        v = np.linspace(-0.05, 0.05, 11)
        v = v[v != 0]
        gap = np.max(np.abs(self(v, self.steady_bristle(v)) - self.steady_state(v)))
        return [f"max |F(v, z_ss) − Stribeck curve| = {gap:.3g} N over 10 speeds"]

    def state_nominals(self) -> dict[str, float]:
        """The bristle deflection's scale: F_s/σ0, its value at the static limit."""
        return {"z": self.Fs / self.sigma0}

    def check(self) -> None:
        check_stribeck(self.Fs, self.Fc, self.vs, self.delta, self.sigma2)
        allowed = "sigma0 > 0, sigma1 >= 0"
        if not self.sigma0 > 0:
            raise LawDomainError(f"sigma0 must be > 0, got {self.sigma0}", field="sigma0", allowed=allowed)
        if not self.sigma1 >= 0:
            raise LawDomainError(f"sigma1 must be >= 0, got {self.sigma1}", field="sigma1", allowed=allowed)

    @staticmethod
    def z_rate(x: Mapping[str, Any], p: Mapping[str, Any], xp: Any) -> Any:
        v, z = x["v"], x["z"]
        return v - p["sigma0"] * xp.abs(v) * z / stribeck_magnitude(xp.abs(v), p, xp)

    @staticmethod
    def formula(x: Mapping[str, Any], p: Mapping[str, Any], xp: Any) -> Any:
        return p["sigma0"] * x["z"] + p["sigma1"] * LuGre.z_rate(x, p, xp) + p["sigma2"] * x["v"]

    def bristle_rate(self, v: Any, z: Any) -> Any:
        return self.z_rate({"v": np.asarray(v, float), "z": np.asarray(z, float)}, self.parameters(), NUMPY)

    def bristle_rate_expression(self):
        return self.z_rate(self.variable_symbols(), self._substituted(), SYMPY)

    def _substituted(self):
        import sympy as sp

        return {k: sp.Float(v) for k, v in self.parameters().items()}

    @cached_property
    def compiled_bristle_rate(self) -> Callable[[float, float], float]:
        return compile_expression(self.bristle_rate_expression(), tuple(self.variable_symbols().values()))

    def steady_state(self, v: Any) -> Any:
        """Steady-sliding force ``sgn(v) g(v) + σ2 v`` (the exponential Stribeck curve)."""
        v = np.asarray(v, float)
        return np.sign(v) * stribeck_magnitude(np.abs(v), self.parameters(), NUMPY) + self.sigma2 * v

    def steady_bristle(self, v: Any) -> Any:
        """Steady bristle deflection ``z = sgn(v) g(v) / σ0``."""
        v = np.asarray(v, float)
        return np.sign(v) * stribeck_magnitude(np.abs(v), self.parameters(), NUMPY) / self.sigma0
