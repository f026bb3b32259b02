"""User ODE systems written in a file (SPEC §4.5): states, parameters, right-hand sides as safe expressions.

::

    [system]
    name = "brusselator"
    states = ["x", "y"]
    [parameters]
    A = 1.0
    B = 2.0
    [equations]               # right-hand sides (tractionosc.symbolic.parse_expression: no eval)
    x = "A - (B + 1)*x + x**2*y"
    y = "B*x - x**2*y"
    [guess]                   # optional starting point for the equilibrium
    x = 1.0
    y = 2.0
    [initial]                 # optional, for simulate (default: the guess)
    [run]                     # optional, for simulate (t_end, sample_rate, rtol, atol, solver, ...)

The result is a :class:`~tractionosc.models.base.SymbolicModel`, so the same file drives
``simulate``, ``hopf`` and ``cycles``. Time may appear as ``t``.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Mapping

import sympy as sp

from ..errors import UserInputError
from ..symbolic.expression import check_name, parse_expression
from .base import T, StateSpec, SymbolicModel

SECTIONS = {"system", "parameters", "equations", "guess", "initial", "run"}
MAX_STATES = 50


def build_system(data: Mapping[str, Any], *, source: str) -> SymbolicModel:
    """A :class:`SymbolicModel` from the tables of a system file (see the module docstring); every name and
    expression checked."""
    unknown = sorted(set(data) - SECTIONS)
    if unknown:
        raise UserInputError(f"unknown section(s) {', '.join(unknown)}", source=source, allowed=", ".join(sorted(SECTIONS)))
    system = data.get("system")
    if not isinstance(system, dict):
        raise UserInputError("missing section [system]", source=source)
    extra = sorted(set(system) - {"name", "states", "description"})
    if extra:
        raise UserInputError(f"unknown key(s) {', '.join(extra)}", source=source, field="system",
                             allowed="name, states, description")
    name = system.get("name", "system")
    if not isinstance(name, str) or not name.strip() or len(name) > 80:
        raise UserInputError("must be a non-empty string of at most 80 characters", source=source, field="system.name")
    states = system.get("states")
    if not isinstance(states, list) or not states or not all(isinstance(s, str) for s in states):
        raise UserInputError("must be a non-empty list of state names", source=source, field="system.states")
    if len(states) > MAX_STATES:
        raise UserInputError(f"{len(states)} states", source=source, field="system.states",
                             allowed=f"at most {MAX_STATES}")
    if len(set(states)) != len(states):
        raise UserInputError("state names repeat", source=source, field="system.states")
    for s in states:
        check_name(s, what="state", source=source)
        if s == "t":
            raise UserInputError("'t' is reserved for time", source=source, field="system.states")
    params = data.get("parameters", {})
    if not isinstance(params, dict):
        raise UserInputError("must be a table of name = number", source=source, field="parameters")
    values: dict[str, float] = {}
    for key, value in params.items():
        check_name(key, what="parameter", source=source)
        if key in states or key == "t":
            raise UserInputError(f"parameter {key!r} clashes with a state or with t", source=source,
                                 field=f"parameters.{key}")
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            raise UserInputError(f"must be a finite number, got {value!r}", source=source, field=f"parameters.{key}")
        values[key] = float(value)
    equations = data.get("equations")
    if not isinstance(equations, dict):
        raise UserInputError("missing section [equations]", source=source)
    missing = [s for s in states if s not in equations]
    if missing:
        raise UserInputError(f"no equation for state(s) {', '.join(missing)}", source=source, field="equations")
    extra = sorted(set(equations) - set(states))
    if extra:
        raise UserInputError(f"equation(s) for unknown state(s) {', '.join(extra)}", source=source, field="equations",
                             allowed=", ".join(states))
    symbols = {n: sp.Symbol(n, real=True) for n in [*states, *values]}
    symbols_t = dict(symbols, t=T)
    rhs: dict[str, sp.Expr] = {}
    for s in states:
        parsed = parse_expression(equations[s], [*states, *values, "t"], source=source, field_name=f"equations.{s}",
                                  symbols=symbols_t)
        rhs[s] = _checked(parsed.expr, equations[s], source, f"equations.{s}")
    return SymbolicModel(
        name=name, description=str(system.get("description", f"user system {name}")),
        states=tuple(StateSpec(s, "", f"state {s}") for s in states), parameters=values,
        parameter_units={k: "" for k in values}, symbols=symbols, rhs=rhs, metadata={"source": source})


#: Exponents that hold a state or parameter, nested: x**(x**x) is 2. Deeper towers make the symbolic
#: derivatives (Jacobian, the Hopf coefficient's third derivatives) explode in size.
MAX_TOWER = 2


def _tower(expr: sp.Expr) -> int:
    if isinstance(expr, sp.Pow) and expr.exp.free_symbols:
        return 1 + max(_tower(expr.base), _tower(expr.exp))
    return max((_tower(a) for a in expr.args), default=0)


def _checked(expr: sp.Expr, text: str, source: str, field: str) -> sp.Expr:
    """Refuse what no solver can integrate: complex or infinite constants, towers of powers."""
    if expr.has(sp.zoo, sp.oo, -sp.oo, sp.nan):
        raise UserInputError(f"{text!r} is infinite or undefined (a division by zero or an overflowing constant)",
                             source=source, field=field)
    if expr.has(sp.I) or expr.is_real is False:
        raise UserInputError(f"{text!r} is complex for real states and parameters (e.g. a root or log of a "
                             "negative number)", source=source, field=field, allowed="a real right-hand side")
    if _tower(expr) > MAX_TOWER:
        raise UserInputError(f"{text!r} nests powers with variable exponents {_tower(expr)} deep", source=source,
                             field=field, allowed=f"at most {MAX_TOWER}")
    return expr


def _numbers(data: Mapping[str, Any], section: str, model: SymbolicModel, source: str) -> dict[str, float]:
    table = data.get(section, {})
    if not isinstance(table, dict):
        raise UserInputError("must be a table of state = number", source=source, field=section)
    out = {}
    for key, value in table.items():
        if key not in model.state_names:
            raise UserInputError(f"unknown state {key!r}", source=source, field=f"{section}.{key}",
                                 allowed=", ".join(model.state_names))
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            raise UserInputError(f"must be a finite number, got {value!r}", source=source, field=f"{section}.{key}")
        out[key] = float(value)
    return out


def guess_of(data: Mapping[str, Any], model: SymbolicModel, source: str) -> dict[str, float]:
    """The [guess] table as state values (the equilibrium search's start)."""
    return _numbers(data, "guess", model, source)


def initial_of(data: Mapping[str, Any], model: SymbolicModel, source: str) -> dict[str, float]:
    """The [initial] table as state values, or the guess when there is none."""
    return _numbers(data, "initial", model, source) if "initial" in data else guess_of(data, model, source)


def load_system(path: str | Path):
    """``(model, data)`` from a system file."""
    from ..params.loader import read_toml

    data = read_toml(path)
    return build_system(data, source=str(path)), data
