"""Turning a §2 law into a :class:`~tractionosc.models.base.Contact` of a model.

The model supplies the law's argument as expressions of its states: the sliding velocity ``w``
(signed so that the force on the body it acts on is ``F = law(w)``), and, for the slip-based
laws, the slip ``s`` in the mode's definition with its sign factor, or the ISO slip ``kappa``.
The law's parameters become model parameters named ``friction.<name>`` (SymPy symbols, so one
compiled model serves every parameter value). What the law means at the contact is the law's own
word (:mod:`tractionosc.laws.base`: ``role``, ``static_limit``, ``kinetic_magnitude``, ``states`` and
``state_rates``, ``stiff``), never its class: a law with a static limit gets the exact stick-slip switch
(its kinetic magnitude while sliding, its static limit for breakaway), its own states become model
states, and where its smooth form contains ``sgn(w)`` the smooth variant replaces it by
``tanh(w/ε)`` (``friction.eps_smooth``), which is stated in the results' metadata.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import sympy as sp

from ..errors import UserInputError
from ..laws import Law
from ..symbolic.namespaces import SYMPY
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
    if law.role != "friction":
        raise UserInputError(f"{law.family} is a {law.role} law, not a tyre/belt friction law", field=f"{prefix}.law")
    w = sliding_velocity
    expr, mapping, symbols, params = _renamed(law, prefix)
    units = _units(law, [k.split(".", 1)[1] for k in params], prefix)
    own = {k.split(".", 1)[1]: sym for k, sym in symbols.items()}  # the law's parameters as model symbols
    var = law.variable_symbols()
    extra: list[tuple[StateSpec, sp.Symbol, sp.Expr]] = []
    kinetic = static = None
    first = law.variables[0]
    if first == "v":  # a law of the sliding velocity, with its own states after it
        states = {name: sp.Symbol(name, real=True) for name, _, _ in law.states}
        smooth = expr.xreplace({var["v"]: w, **{var[n]: states[n] for n in states}})
        rates = law.state_rates({"v": w, **states}, own, SYMPY)
        nominals = law.state_nominals()
        extra = [(StateSpec(name, unit, desc, nominals.get(name, 1.0)), states[name], rates[name])
                 for name, unit, desc in law.states]
        static = law.static_limit(own)
        if static is not None:
            speed = sp.Symbol("speed", positive=True)
            kinetic = sp.sympify(law.kinetic_magnitude(speed, own, SYMPY)).xreplace({speed: sp.Abs(w)})
        if smooth.has(sp.sign):
            eps = sp.Symbol(f"{prefix}.eps_smooth", positive=True)
            symbols[eps.name] = eps
            params[eps.name] = eps_smooth
            units[eps.name] = "m/s"
            smooth = smooth.replace(sp.sign, lambda a: sp.tanh(a / eps))
    elif first == "s":
        if slip is None:
            raise UserInputError(f"law {law.family!r} needs a slip, which this model does not define",
                                 field=f"{prefix}.law")
        # the slips of eqs. (5), (6) are positive when the contact slides forward (braking side):
        # the force on the wheel is then backward, F = -law(s)
        smooth = -expr.xreplace({var["s"]: slip})
    elif first == "kappa":
        if kappa is None:
            raise UserInputError(f"law {law.family!r} needs the longitudinal slip, which this model does not define",
                                 field=f"{prefix}.law")
        smooth = expr.xreplace({var["kappa"]: kappa})
    else:
        raise UserInputError(f"law {law.family!r} is a law of {first!r}: a contact takes a law of the sliding "
                             f"velocity v, the slip s or kappa", field=f"{prefix}.law")
    contact = Contact(force=force, sliding_velocity=w, smooth_force=smooth, kinetic_magnitude=kinetic,
                      static_limit=static, stiff=law.stiff)
    return ContactParts(contact, params, units, symbols, extra, description=law.summary)
