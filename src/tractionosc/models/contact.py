"""Turning a §2 law into a :class:`~tractionosc.models.base.Contact` of a model.

The model supplies the law's argument as expressions of its states: the sliding velocity ``w``
(signed so that the force on the body it acts on is ``F = law(w)``), and, for the slip-based
laws, the slip ``s`` in the mode's definition with its sign factor, or the ISO slip ``kappa``.
The law's parameters become model parameters named ``friction.<name>`` (SymPy symbols, so one
compiled model serves every parameter value). Laws with stiction (Coulomb, exponential Stribeck,
an expression law whose curve starts above zero) also get their exact kinetic magnitude and
static limit; in the smooth variant their ``sgn(w)`` is replaced by ``tanh(w/ε)`` (Coulomb: its own
ε; others: ``friction.eps_smooth``), which is stated in the results' metadata.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import sympy as sp

from ..errors import UserInputError
from ..laws import Coulomb, ExpressionLaw, Law, LuGre, Pacejka, StribeckExponential
from ..laws.stribeck import BrakeTorque
from .base import Contact, StateSpec

DEFAULT_EPS_SMOOTH = 1e-4  # m/s


@dataclass
class ContactParts:
    contact: Contact
    parameters: dict[str, float]
    units: dict[str, str]
    symbols: dict[str, sp.Symbol]
    extra_states: list[tuple[StateSpec, sp.Symbol, sp.Expr]] = field(default_factory=list)
    description: str = ""


def _renamed(law: Law, prefix: str):
    expr = law.expression(substitute=False)
    values = law.parameters()
    symbols: dict[str, sp.Symbol] = {}
    mapping = {}
    for name, sym in law.parameter_symbols().items():
        if isinstance(sym, sp.Symbol):
            new = sp.Symbol(f"{prefix}.{name}", positive=True)
            symbols[f"{prefix}.{name}"] = new
            mapping[sym] = new
    params = {f"{prefix}.{n}": float(values[n]) for n in values if f"{prefix}.{n}" in symbols}
    return expr.xreplace(mapping), mapping, symbols, params


def _units(law: Law, names, prefix: str) -> dict[str, str]:
    from ..units import SI_UNITS

    kinds = law.parameter_kinds()
    return {f"{prefix}.{n}": SI_UNITS.get(kinds.get(n, ""), "") for n in names}


def build_contact(law: Law, *, sliding_velocity: sp.Expr, force: sp.Symbol, slip: sp.Expr | None = None,
                  kappa: sp.Expr | None = None, prefix: str = "friction",
                  eps_smooth: float = DEFAULT_EPS_SMOOTH) -> ContactParts:
    """Contact for ``law`` acting through the force symbol ``force`` (see module docstring)."""
    if isinstance(law, BrakeTorque):
        raise UserInputError("brake-poly is a brake torque law (eq. 20), not a tyre/belt friction law",
                             field=f"{prefix}.law")
    w = sliding_velocity
    expr, mapping, symbols, params = _renamed(law, prefix)
    units = _units(law, [k.split(".", 1)[1] for k in params], prefix)
    var = {n: law.variable_symbols()[n] for n in law.variables}
    extra: list[tuple[StateSpec, sp.Symbol, sp.Expr]] = []
    kinetic = static = None

    if isinstance(law, LuGre):
        z = sp.Symbol("z", real=True)
        dz = law.z_rate({"v": w, "z": z}, {k.split(".", 1)[1]: s for k, s in symbols.items()}, _sympy_ns())
        smooth = expr.xreplace({var["v"]: w, var["z"]: z})
        extra.append((StateSpec("z", "m", "LuGre bristle deflection"), z, dz))
    elif law.variables == ("v",):
        if isinstance(law, (Coulomb, StribeckExponential, ExpressionLaw)):
            magnitude = _kinetic_magnitude(law, expr, var["v"])
            kinetic = magnitude.xreplace({var["v"]: sp.Abs(w)}) if magnitude is not None else None
            static = _static_limit(law, symbols, prefix)
            if isinstance(law, ExpressionLaw) and static is not None:
                params[static.name] = float(law.static)
                units[static.name] = "N"
        smooth = expr.xreplace({var["v"]: w})
        if kinetic is not None and not isinstance(law, Coulomb):
            eps = sp.Symbol(f"{prefix}.eps_smooth", positive=True)
            symbols[eps.name] = eps
            params[eps.name] = eps_smooth
            units[eps.name] = "m/s"
            smooth = smooth.replace(sp.sign, lambda a: sp.tanh(a / eps))
        if kinetic is None or static is None:  # no static limit: no stick phase, smooth only
            kinetic, static = None, None
    elif law.variables == ("s",):
        if slip is None:
            raise UserInputError(f"law {law.family!r} needs a slip, which this model does not define",
                                 field=f"{prefix}.law")
        # the slips of eqs. (5), (6) are positive when the contact slides forward (braking side):
        # the force on the wheel is then backward, F = -law(s)
        smooth = -expr.xreplace({var["s"]: slip})
    elif law.variables == ("kappa",):
        if kappa is None:
            raise UserInputError(f"law {law.family!r} needs the longitudinal slip, which this model does not define",
                                 field=f"{prefix}.law")
        smooth = expr.xreplace({var["kappa"]: kappa})
    else:  # pragma: no cover - every registered law is covered above
        raise UserInputError(f"law {law.family!r} cannot act as a contact", field=f"{prefix}.law")
    contact = Contact(force=force, sliding_velocity=w, smooth_force=smooth, kinetic_magnitude=kinetic,
                      static_limit=static)
    return ContactParts(contact, params, units, symbols, extra, description=law.summary)


def _kinetic_magnitude(law: Law, expr: sp.Expr, v: sp.Symbol) -> sp.Expr | None:
    """The law's value for v > 0 as an expression of v (its kinetic curve), if it has stiction."""
    speed = sp.Symbol("speed", positive=True)
    if isinstance(law, Coulomb):
        return _coulomb_kinetic(expr)
    positive = expr.xreplace({v: speed})
    positive = sp.simplify(positive.replace(sp.sign, lambda a: sp.Integer(1)).replace(sp.Abs, lambda a: a))
    at_zero = sp.limit(positive, speed, 0, "+")
    if at_zero.is_number and float(at_zero) <= 0 and not isinstance(law, ExpressionLaw):
        return None
    return positive.xreplace({speed: v})


def _coulomb_kinetic(expr: sp.Expr) -> sp.Expr:
    # the regularised Coulomb expression is R2 * tanh(v/eps) or R2 * 2/pi * atan(v/eps): its
    # kinetic magnitude is the R2 symbol
    for sym in expr.free_symbols:
        if sym.name.endswith(".R2"):
            return sym
    raise AssertionError("Coulomb expression without R2")  # pragma: no cover


def _static_limit(law: Law, symbols: dict[str, sp.Symbol], prefix: str) -> sp.Expr | None:
    if isinstance(law, Coulomb):
        return symbols[f"{prefix}.R1"]
    if isinstance(law, StribeckExponential):
        return symbols[f"{prefix}.Fs"]
    if isinstance(law, ExpressionLaw):
        if law.static is not None:
            sym = sp.Symbol(f"{prefix}.static", positive=True)
            symbols[sym.name] = sym
            return sym
        return None
    return None


def _sympy_ns():
    from ..symbolic.namespaces import SYMPY

    return SYMPY
