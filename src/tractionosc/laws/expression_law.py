"""User expression law (SPEC §2): a kinetic curve written in a file, plus a static limit.

The user writes the magnitude ``f(v)`` of the kinetic friction as a safe expression of the sliding
speed ``v >= 0`` and named constants (``[friction.parameters]``); the law is the odd extension
``F(v) = sgn(v) f(|v|)``. ``static`` is the stiction limit used by the engine's exact switch
(``static >= f(0+)`` is required, evaluated numerically). Parsed by
:func:`tractionosc.symbolic.parse_expression`: no ``eval``, no ``sympify``.
"""

from __future__ import annotations

import dataclasses
from functools import cached_property
from typing import Any, Callable, ClassVar, Mapping

import numpy as np
import sympy as sp

from ..errors import LawDomainError, UserInputError
from ..symbolic.expression import check_name, parse_expression
from ..units import to_si
from .base import Law, register_law


@register_law
@dataclasses.dataclass(frozen=True)
class ExpressionLaw(Law):
    """``F(v) = sgn(v) f(|v|)`` with ``f`` a user expression in ``v`` and named parameters."""

    family: ClassVar[str] = "expression"
    summary: ClassVar[str] = "F = sgn(v) f(|v|), f written by the user as a safe expression"
    example: ClassVar[dict] = {"kinetic": "Fc + (Fs - Fc)*exp(-v/vs) + c*v", "static": 1.5,
                               "parameters": {"Fc": 1.0, "Fs": 1.5, "vs": 0.05, "c": 0.4}}
    example_range: ClassVar[tuple[float, float]] = (-0.5, 0.5)
    example_replaced_by: ClassVar[tuple[str, ...]] = ("kinetic",)  # its parameters belong to its expression

    kinetic: str = dataclasses.field(metadata={"doc": "expression of the sliding speed v >= 0 (N)"})
    static: float | None = dataclasses.field(default=None, metadata={"doc": "static limit (N)"})
    constants: Mapping[str, float] = dataclasses.field(default_factory=dict,
                                                       metadata={"doc": "named constants"})
    source: str | None = dataclasses.field(default=None, compare=False, repr=False)

    def __post_init__(self) -> None:
        for name, value in self.constants.items():
            check_name(name, what="parameter", source=self.source)
            if name in ("v", "static"):
                raise UserInputError(f"parameter name {name!r} is reserved (the sliding speed, the static limit)",
                                     source=self.source, field="friction.parameters")
            if not isinstance(value, (int, float)) or isinstance(value, bool) or not np.isfinite(value):
                raise UserInputError(f"parameter {name!r} must be a finite number, got {value!r}",
                                     source=self.source, field=f"friction.parameters.{name}")
        parsed = self._parsed  # parse now so that errors surface when the law is built
        kinetic_at_zero = float(self(np.array([1e-12]))[0])
        if not np.isfinite(kinetic_at_zero):
            raise UserInputError("kinetic expression is not finite at v = 0+", source=self.source,
                                 field="friction.kinetic")
        if self.static is not None and not self.static >= kinetic_at_zero:
            raise UserInputError(f"static limit {self.static} is below the kinetic force at v = 0+ "
                                 f"({kinetic_at_zero:.6g})", source=self.source, field="friction.static",
                                 allowed="static >= f(0+)")
        del parsed

    @cached_property
    def _parsed(self):
        return parse_expression(self.kinetic, ["v", *self.constants], source=self.source,
                                field_name="friction.kinetic",
                                symbols={"v": sp.Symbol("v", nonnegative=True)})

    def parameters(self) -> dict[str, float]:
        """The user's named constants, and the static limit where one is given (as ``static``)."""
        out = {k: float(v) for k, v in self.constants.items()}
        if self.static is not None:
            out["static"] = float(self.static)
        return out

    def parameter_kinds(self) -> dict[str, str]:
        """No unit kinds for the user's constants; ``static`` is a force."""
        return {n: ("force" if n == "static" else "") for n in self.parameters()}

    def static_limit(self, p: Mapping[str, Any]) -> Any | None:
        """The given ``static`` limit (no stick phase without one)."""
        return p["static"] if self.static is not None else None

    def kinetic_magnitude(self, speed: Any, p: Mapping[str, Any], xp: Any) -> Any:
        """The user's expression ``f`` at ``speed`` with the constants of ``p`` (symbols or values)."""
        magnitude = self._parsed.expr.subs({self._parsed.symbols[k]: p[k] for k in self.constants})
        return magnitude.subs(sp.Symbol("v", nonnegative=True), speed)

    def expression(self, *, substitute: bool = True) -> sp.Expr:
        speed = sp.Symbol("v", nonnegative=True)
        v = self.variable_symbols()["v"]
        magnitude = self._parsed.expr
        if substitute:
            magnitude = magnitude.subs({self._parsed.symbols[k]: sp.Float(val)
                                        for k, val in self.constants.items()})
        else:
            magnitude = magnitude.subs({self._parsed.symbols[k]: sp.Symbol(k, positive=True)
                                        for k in self.constants})
        return sp.sign(v) * magnitude.subs(speed, sp.Abs(v))

    @cached_property
    def _numeric(self) -> Callable[..., Any]:
        return sp.lambdify((self.variable_symbols()["v"],), self.expression(), modules="numpy")

    def __call__(self, v: Any) -> Any:
        with np.errstate(all="ignore"):
            return np.asarray(self._numeric(np.asarray(v, dtype=float)), dtype=float) * np.ones_like(v, dtype=float)

    @classmethod
    def from_mapping(cls, mapping: Mapping[str, Any], *, source: str | None = None,
                     prefix: str = "friction") -> "ExpressionLaw":
        allowed = {"kinetic", "static", "parameters"}
        unknown = sorted(set(mapping) - allowed)
        if unknown:
            raise UserInputError(f"unknown key(s) {', '.join(unknown)} for law 'expression'", source=source,
                                 field=prefix, allowed=", ".join(sorted(allowed)))
        if "kinetic" not in mapping:
            raise UserInputError("missing key 'kinetic' (the kinetic force as an expression of v)",
                                 source=source, field=prefix)
        constants = mapping.get("parameters", {})
        if not isinstance(constants, Mapping):
            raise UserInputError("must be a table of name = number", source=source, field=f"{prefix}.parameters")
        static = mapping.get("static")
        if static is not None:
            static = to_si(static, "force", field=f"{prefix}.static", source=source)
        try:
            return cls(kinetic=mapping["kinetic"], static=static, constants=dict(constants), source=source)
        except LawDomainError as exc:
            raise UserInputError(exc.message, source=source, field=prefix) from None
