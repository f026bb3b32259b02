"""The law protocol: one formula, three forms (SymPy, NumPy, numba-compiled).

A law is a frozen dataclass whose fields are its parameters (SI values; each field's metadata
names its physical kind for unit conversion at the boundary). Its single definition is the static
method :meth:`Law.formula`, written against a math namespace (:mod:`tractionosc.symbolic.namespaces`).
From it come

* :meth:`Law.expression` — the SymPy expression (parameters as symbols, or substituted);
* :meth:`Law.__call__` — vectorised NumPy evaluation;
* :meth:`Law.compiled` — a numba ``njit`` scalar function generated from the SymPy expression by
  ``lambdify`` (no hand-written second copy).

Validity conditions are checked in ``__post_init__`` and raise :class:`LawDomainError`.
Laws register themselves by family name with :func:`register_law`.

A law also says what it means at a contact (:mod:`tractionosc.models.contact` reads only this, never the
law's class): its :attr:`Law.role` (a friction force, or a brake torque that is no contact law), whether it
has a static limit (:meth:`Law.static_limit`) and then its kinetic magnitude (:meth:`Law.kinetic_magnitude`)
— which gives the exact stick-slip switch —, its extra states and their rates (:attr:`Law.states`,
:meth:`Law.state_rates`), whether the model it makes is stiff (:attr:`Law.stiff`), its force in steady
sliding (:meth:`Law.steady_force`) and its own reference load (:attr:`Law.reference_load`).
"""

from __future__ import annotations

import dataclasses
from functools import cached_property
from typing import Any, Callable, ClassVar, Mapping

import numpy as np
import sympy as sp

from ..errors import LawDomainError, UserInputError
from ..symbolic.namespaces import NUMPY, SYMPY
from ..units import to_si

LAWS: dict[str, type["Law"]] = {}


def register_law(cls: type["Law"]) -> type["Law"]:
    """Class decorator: make ``cls`` available under ``cls.family`` to :func:`make_law`."""
    if cls.family in LAWS:
        raise RuntimeError(f"law family {cls.family!r} registered twice")
    LAWS[cls.family] = cls
    return cls


def param(kind: str, doc: str, default: Any = dataclasses.MISSING) -> Any:
    """A law parameter field: ``kind`` is its unit kind (see :data:`tractionosc.units.SI_UNITS`)."""
    return dataclasses.field(default=default, metadata={"kind": kind, "doc": doc})


@dataclasses.dataclass(frozen=True)
class Law:
    """Base class of every friction and tire law (see module docstring)."""

    family: ClassVar[str] = ""
    #: names of the independent variables, in call order
    variables: ClassVar[tuple[str, ...]] = ("v",)
    #: what the law returns and its unit kind
    output: ClassVar[tuple[str, str]] = ("F", "force")
    #: unit kind of each variable
    variable_kinds: ClassVar[tuple[str, ...]] = ("speed",)
    summary: ClassVar[str] = ""
    #: a documented parameter set used by ``laws plot`` and the report when none is given
    example: ClassVar[dict] = {}
    #: the variable range in which :attr:`example` is worth drawing
    example_range: ClassVar[tuple[float, float]] = (-1.0, 1.0)
    #: keys that, when given, make :attr:`example` not apply (the example's other values belong to its form)
    example_replaced_by: ClassVar[tuple[str, ...]] = ()
    #: ``"friction"``: a force at a contact; ``"brake"``: a torque of wheel speed (eq. 20), not a contact law
    role: ClassVar[str] = "friction"
    #: the law's own states beside the model's (name, unit, description), in the order of :attr:`variables`
    states: ClassVar[tuple[tuple[str, str, str], ...]] = ()

    def state_nominals(self) -> dict[str, float]:
        """The magnitude of each of the law's states (tolerance scale; an exported FMU's ``nominal``)."""
        return {}
    #: a model with this law is stiff (fast internal dynamics): the engine picks an implicit solver
    stiff: ClassVar[bool] = False

    # ---- the one definition -------------------------------------------------------------
    @staticmethod
    def formula(x: Mapping[str, Any], p: Mapping[str, Any], xp: Any) -> Any:  # pragma: no cover
        raise NotImplementedError

    def check(self) -> None:
        """Raise :class:`LawDomainError` if the parameters violate the law's validity condition."""

    # ---- contact semantics (see module docstring) --------------------------------------------
    def static_limit(self, p: Mapping[str, Any]) -> Any | None:
        """The static (breakaway) limit in terms of the parameter mapping ``p`` (values or symbols, the keys of
        :meth:`parameters`), or None: the law has no stick phase."""
        return None

    def kinetic_magnitude(self, speed: Any, p: Mapping[str, Any], xp: Any) -> Any:
        """The magnitude of the sliding force at sliding speed ``speed > 0`` (the kinetic curve the exact switch
        uses while sliding); by default the formula at ``v = speed``."""
        return self.formula({"v": speed}, p, xp)

    def state_rates(self, x: Mapping[str, Any], p: Mapping[str, Any], xp: Any) -> dict[str, Any]:
        """Time derivatives of the law's own :attr:`states` at the variables ``x``."""
        return {}

    def steady_force(self, v: Any) -> Any:
        """The force in steady sliding at ``v`` (a law with states: with them at rest); by default the law."""
        return self(v)

    @property
    def reference_load(self) -> float | None:
        """The normal load the law's force is for (N), where it has one; None: a force law without a load."""
        return None

    def self_check(self) -> list[str]:
        """Measured checks of the law's defining property (Markdown text for the report); none by default."""
        return []

    # ---- generated forms ----------------------------------------------------------------
    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            if f.metadata.get("kind") and not isinstance(value, (int, float, np.floating)):
                raise LawDomainError(f"parameter {f.name} must be a number, got {value!r}", field=f.name)
            if isinstance(value, float) and not np.isfinite(value):
                raise LawDomainError(f"parameter {f.name} must be finite", field=f.name)
        self.check()

    @classmethod
    def parameter_names(cls) -> tuple[str, ...]:
        return tuple(f.name for f in dataclasses.fields(cls) if f.metadata.get("kind"))

    def parameters(self) -> dict[str, float]:
        """Numeric parameter values used by :meth:`formula` (override to add derived ones)."""
        return {n: float(getattr(self, n)) for n in self.parameter_names()}

    def parameter_kinds(self) -> dict[str, str]:
        """Unit kind of each entry of :meth:`parameters` (the field's kind where the names match)."""
        kinds = {f.name: f.metadata.get("kind", "") for f in dataclasses.fields(self)}
        return {n: kinds.get(n, "") for n in self.parameters()}

    def variable_symbols(self) -> dict[str, sp.Symbol]:
        return {n: sp.Symbol(n, real=True) for n in self.variables}

    def parameter_symbols(self) -> dict[str, sp.Symbol]:
        return {n: sp.Symbol(n, positive=True) for n in self.parameters()}

    def expression(self, *, substitute: bool = True) -> sp.Expr:
        """SymPy expression of the law in :attr:`variables`; with ``substitute=False`` the
        parameters stay symbols (for analysis under sign assumptions)."""
        x = self.variable_symbols()
        p = self.parameter_symbols() if not substitute else {
            k: sp.Float(v) if not float(v).is_integer() else sp.Integer(int(v)) for k, v in self.parameters().items()}
        return self.formula(x, p, SYMPY)

    def __call__(self, *args: Any) -> Any:
        """Vectorised NumPy evaluation; positional arguments in the order of :attr:`variables`."""
        if len(args) != len(self.variables):
            raise TypeError(f"{self.family} takes {len(self.variables)} argument(s) {self.variables}")
        x = {n: np.asarray(a, dtype=float) for n, a in zip(self.variables, args)}
        return self.formula(x, self.parameters(), NUMPY)

    @cached_property
    def compiled(self) -> Callable[..., float]:
        """numba-compiled scalar function generated from :meth:`expression` (compiled on first use)."""
        return compile_expression(self.expression(), tuple(self.variable_symbols().values()))

    # ---- construction from files ----------------------------------------------------------
    @classmethod
    def from_mapping(cls, mapping: Mapping[str, Any], *, source: str | None = None,
                     prefix: str = "friction") -> "Law":
        """Build from a file section; unknown keys are refused and quantities converted to SI."""
        fields = {f.name: f for f in dataclasses.fields(cls) if f.init}
        unknown = sorted(set(mapping) - set(fields))
        if unknown:
            raise UserInputError(f"unknown key(s) {', '.join(unknown)} for law {cls.family!r}",
                                 source=source, field=prefix, allowed=", ".join(fields))
        kwargs: dict[str, Any] = {}
        for name, f in fields.items():
            if name not in mapping:
                if f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING:
                    raise UserInputError(f"missing key {name!r} for law {cls.family!r} ({f.metadata.get('doc', '')})",
                                         source=source, field=prefix)
                continue
            kind = f.metadata.get("kind")
            raw = mapping[name]
            kwargs[name] = to_si(raw, kind, field=f"{prefix}.{name}", source=source) if kind else raw
        try:
            return cls(**kwargs)
        except LawDomainError as exc:
            raise UserInputError(exc.message, source=source, field=f"{prefix}.{exc.field}" if exc.field else prefix,
                                 allowed=exc.allowed) from None


def compile_expression(expr: sp.Expr, args: tuple[sp.Symbol, ...]) -> Callable[..., float]:
    """Generate a numba ``njit`` scalar function of ``args`` from a SymPy expression."""
    import numba

    fn = sp.lambdify(args, expr, modules="math", cse=True)
    return numba.njit(cache=False, fastmath=False)(fn)


def make_law(family: str, mapping: Mapping[str, Any] | None = None, *, source: str | None = None,
             prefix: str = "friction", **kwargs: Any) -> Law:
    """Build a registered law by family name from a mapping (file section) or keywords."""
    cls = law_class(family, source=source, field=f"{prefix}.law")
    data = dict(mapping or {})
    data.update(kwargs)
    return cls.from_mapping(data, source=source, prefix=prefix)


def law_class(family: str, *, source: str | None = None, field: str = "law") -> type:
    """The registered law class of ``family``; an unknown name is one error naming ``field`` and the families."""
    from . import ensure_registered

    ensure_registered()
    if family not in LAWS:
        raise UserInputError(f"unknown law {family!r}", source=source, field=field, allowed=", ".join(sorted(LAWS)))
    return LAWS[family]
