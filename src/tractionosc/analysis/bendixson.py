"""The paper's method (its §2.1, SPEC §4.1): Bendixson's divergence on 2-D slices, and eq. (3).

For a slice (position y₁, velocity y₂) of a model ẏ = f(y), the paper forms
``Q = ∂f₁/∂y₁ + ∂f₂/∂y₂`` with the other states frozen, and classifies it over the region of the
mode as identically zero, sign-constant or sign-variable. Bendixson's criterion excludes closed
orbits *of the planar slice* where Q keeps one sign and is not ≡ 0; erratum 6: Q ≡ 0 means the
slice is conservative (a centre) and the criterion is silent — it does not "mean the possibility of
auto-oscillation", and a 2-D slice of an 8-D system proves nothing about the whole system, which
is why :mod:`.hopf` answers the same question rigorously.

The model is taken with the paper's assumptions: no dampers (``damping = shaft_damping = 0``),
all physical parameters positive. The sign of Q is proved by SymPy where it can; otherwise it is
sampled on a grid of the mode's region (the result says which). The locus Q = 0 is solved for the
slice's sliding variable; for the Stribeck polynomial it is the roots of eq. (15) in z = V₂sk²,
with the discriminant of eq. (16)/(17) (erratum 2).

Eq. (3) as printed: ``L = f‴/16 + f″/(16ω)``, f the slice's velocity equation as a function of its
velocity, ω the slice's natural frequency √(−∂f/∂y₁); L < 0 read as soft, L > 0 as hard.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping

import numpy as np
import sympy as sp

from ..models.base import T, SymbolicModel

PAPER_ZERO = ("damping", "shaft_damping")


@dataclass(frozen=True)
class SliceResult:
    position: str
    velocity: str
    Q: sp.Expr
    classification: str  # "zero", "sign-constant", "sign-variable"
    sign: str  # "+", "-", "±" or "0"
    method: str  # "symbolic" or "sampled (N points)"
    locus: list[sp.Expr]
    discriminant: sp.Expr | None
    L: sp.Expr
    L_sign: str  # sign of L over the sliding interval examined

    def locus_text(self, variable: str) -> str:
        if self.classification == "zero":
            return "Q ≡ 0 everywhere"
        if not self.locus:
            return "none in the region"
        return ", ".join(f"{variable} = {sp.sstr(r)}" for r in self.locus)


def slices(model: SymbolicModel) -> list[tuple[str, str]]:
    """Every (position, velocity) pair of a model: states whose derivative is another state."""
    out = []
    for name in model.state_names:
        rhs = model.rhs[name]
        for other in model.state_names:
            if other != name and rhs == model.symbols[other]:
                out.append((name, other))
    return out


def paper_field(model: SymbolicModel) -> sp.Matrix:
    """The vector field as the paper writes it for its Bendixson slices: t = 0 and the terms it drops
    (PAPER_ZERO) set to zero."""
    field = model.vector_field("smooth").xreplace({T: 0})
    zero = {model.symbols[n]: 0 for n in PAPER_ZERO if n in model.symbols}
    return field.xreplace(zero)


def slice_divergence(model: SymbolicModel, position: str, velocity: str, *, sliding: sp.Expr,
                     region: Mapping[str, np.ndarray], sliding_name: str = "V2sk",
                     values: Mapping[str, float] | None = None) -> SliceResult:
    """Q, its classification over ``region`` (state name → equal-length arrays of sample points), locus,
    discriminant, L.

    ``sliding`` is the slice's sliding variable as an expression of the states (e.g. V₂ − ω_k r);
    the locus is expressed in it. ``values`` are the parameter values used for sampling.
    """
    field = paper_field(model)
    idx = {n: i for i, n in enumerate(model.state_names)}
    y1, y2 = model.symbols[position], model.symbols[velocity]
    f1, f2 = field[idx[position]], field[idx[velocity]]
    Q = sp.factor(sp.cancel(sp.diff(f1, y1) + sp.diff(f2, y2)))
    zero = Q == 0
    sign, method = "0", "symbolic"
    if zero:
        classification = "zero"
    else:
        if Q.is_positive:
            classification, sign = "sign-constant", "+"
        elif Q.is_negative:
            classification, sign = "sign-constant", "-"
        else:
            classification, sign, method = _sampled_sign(model, Q, region, values)
    # locus of Q = 0 in the sliding variable
    s = sp.Symbol(sliding_name, real=True)
    locus: list[sp.Expr] = []
    discriminant = None
    if not zero:
        in_s = _in_sliding(model, Q, sliding, s)
        if in_s is not None:
            numerator = sp.numer(sp.together(in_s))
            poly = sp.Poly(sp.expand(numerator), s) if numerator.has(s) else None
            if poly is not None:
                roots = [sp.simplify(r) for r in sp.solve(numerator, s)]
                states = set(model.state_symbols())
                locus = sorted({r for r in roots if r.is_real is not False and not (r.free_symbols & states)},
                               key=sp.default_sort_key)
                # eq. (15): a quadratic in z = s² once the factor s^k is divided out → discriminant, eq. (16)
                terms = {d: c for (d,), c in poly.terms()}
                low = min(terms)
                shifted = {d - low: c for d, c in terms.items()}
                if max(shifted) == 4 and all(d % 2 == 0 for d in shifted):
                    z = sp.Symbol("z", positive=True)
                    quadratic = sum(c * z ** (d // 2) for d, c in shifted.items())
                    discriminant = sp.factor(sp.discriminant(quadratic, z))
    # eq. (3) as printed, on this slice
    omega2 = -sp.diff(f2, y1)
    omega = sp.sqrt(omega2) if omega2 != 0 else sp.Integer(1)
    L = sp.diff(f2, y2, 3) / 16 + sp.diff(f2, y2, 2) / (16 * omega)
    L_sign = _sampled_sign(model, L, region, values)[1] if L != 0 else "0"
    return SliceResult(position, velocity, Q, classification, sign, method, locus, discriminant, L, L_sign)


def _subs(model: SymbolicModel, values: Mapping[str, float] | None) -> dict:
    vals = dict(model.parameters)
    vals.update(values or {})
    return {model.symbols[k]: v for k, v in vals.items() if k in model.symbols}


def _sampled_sign(model: SymbolicModel, expr: sp.Expr, region: Mapping[str, np.ndarray],
                  values: Mapping[str, float] | None) -> tuple[str, str, str]:
    subs = _subs(model, values)
    expr = expr.xreplace(subs)
    names = [n for n in region]
    syms = [model.symbols[n] for n in names]
    fn = sp.lambdify(syms, expr, "numpy")
    points = [np.asarray(region[n], float) for n in names]  # equal-length arrays: one point per index
    with np.errstate(all="ignore"):
        vals = np.asarray(fn(*points), dtype=float) * np.ones_like(points[0])
    vals = vals[np.isfinite(vals)]
    scale = np.max(np.abs(vals)) if vals.size else 0.0
    tol = 1e-12 * scale
    pos, neg = bool(np.any(vals > tol)), bool(np.any(vals < -tol))
    method = f"sampled ({vals.size} points)"
    if pos and neg:
        return "sign-variable", "±", method
    if pos:
        return "sign-constant", "+", method
    if neg:
        return "sign-constant", "-", method
    return "zero", "0", method


def _in_sliding(model: SymbolicModel, Q: sp.Expr, sliding: sp.Expr, s: sp.Symbol) -> sp.Expr | None:
    """Q rewritten in the sliding variable (eliminating one state); other states may remain as factors."""
    best = None
    for sym in sorted(sliding.free_symbols & set(model.state_symbols()), key=lambda x: x.name, reverse=True):
        solved = sp.solve(sp.Eq(s, sliding), sym)
        if solved:
            candidate = sp.factor(sp.cancel(Q.xreplace({sym: solved[0]})))
            if not (candidate.free_symbols & set(model.state_symbols())):
                return candidate
            best = best or candidate
    return best
