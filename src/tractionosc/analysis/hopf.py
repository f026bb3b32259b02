"""Equilibria, Hopf points and the first Lyapunov coefficient (SPEC §4.2).

* :func:`follow_equilibria` — pseudo-arclength continuation of ``f(x, α) = 0`` in one parameter
  with the exact (SymPy) Jacobian, passing folds; eigenvalues along the branch.
* :func:`find_hopf` — Hopf points on the branch: a complex pair crossing the imaginary axis
  (neutral saddles, λ₁ + λ₂ = 0 with real λ, are excluded), refined by bisection.
* :func:`first_lyapunov` — Kuznetsov's n-dimensional formula (*Elements of Applied Bifurcation
  Theory*, 3rd ed., eq. (3.20)) with A q = iω q, Aᵀ p = −iω p, ⟨q, q⟩ = 1, ⟨p, q⟩ = 1
  (⟨u, v⟩ = ū·v) and the multilinear forms B, C from exact symbolic derivatives::

      l₁ = Re[⟨p, C(q,q,q̄)⟩ − 2⟨p, B(q, A⁻¹B(q,q̄))⟩ + ⟨p, B(q̄, (2iωI − A)⁻¹B(q,q))⟩] / (2ω)

  l₁ < 0: supercritical (soft excitation, a small stable cycle), l₁ > 0: subcritical (hard).
* :func:`guckenheimer_holmes` — for planar systems, the coefficient a of Guckenheimer & Holmes
  (1983) eq. (3.4.11) after the linear change to ẋ = −ωy + f, ẏ = ωx + g. With the normalisation
  above and the change of coordinates √2·(Re q, −Im q), l₁ = 2a (tested on van der Pol, Rayleigh,
  the Brusselator).
* predicted amplitude near the Hopf point: the normal form ṙ = μ r + ω l₁ r³ gives
  r = √(−μ/(ω l₁)) with μ = Re λ(α); state j oscillates with amplitude 2 r |q_j|.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property
from typing import Mapping, Sequence

import numpy as np
import sympy as sp

from ..errors import AnalysisError, UserInputError  # noqa: F401 (AnalysisError re-exported: cycles, conclusions)
from ..models.base import T, SymbolicModel


class SymbolicDerivatives:
    """f, ∂f/∂x, ∂f/∂α, and the second and third derivative tensors of a model, lambdified once."""

    def __init__(self, model: SymbolicModel, param: str | None) -> None:
        if param is not None and param not in model.parameters:
            raise UserInputError(f"unknown parameter {param!r} of {model.name}", field="--param",
                                 allowed=", ".join(model.parameters))
        self.model = model
        self.param = param
        xs = model.state_symbols()
        ps = model.parameter_symbols()
        field_ = model.vector_field("smooth").xreplace({T: 0})
        self.n = len(xs)
        self._args = (xs, ps)
        self._f = sp.lambdify(self._args, list(field_), "numpy")
        jac = field_.jacobian(xs)
        self._jac = sp.lambdify(self._args, jac, "numpy")
        self._field = field_
        self._xs = xs
        self._ps = ps
        if param is not None:
            self._dalpha = sp.lambdify(self._args, list(sp.diff(field_, model.symbols[param])), "numpy")

    def f(self, x, p):
        return np.array(self._f(list(x), list(p)), dtype=float).ravel()

    def jac(self, x, p):
        return np.array(self._jac(list(x), list(p)), dtype=float).reshape(self.n, self.n)

    def dalpha(self, x, p):
        return np.array(self._dalpha(list(x), list(p)), dtype=float).ravel()

    @cached_property
    def _second(self):
        xs = self._xs
        exprs = [[[sp.diff(fi, a, b) for b in xs] for a in xs] for fi in self._field]
        return sp.lambdify(self._args, exprs, "numpy")

    @cached_property
    def _third(self):
        xs = self._xs
        exprs = [[[[sp.diff(fi, a, b, c) for c in xs] for b in xs] for a in xs] for fi in self._field]
        return sp.lambdify(self._args, exprs, "numpy")

    def tensors(self, x, p):
        n = self.n
        d2 = np.array(self._second(list(x), list(p)), dtype=float).reshape(n, n, n)
        d3 = np.array(self._third(list(x), list(p)), dtype=float).reshape(n, n, n, n)
        return d2, d3


def _pvec(model: SymbolicModel, overrides: Mapping[str, float] | None = None) -> np.ndarray:
    return model.parameter_vector(overrides)


def fold_value(arclength: Sequence[float], values: Sequence[float]) -> float:
    """Turning point of the parameter along a branch: the extremum of the parabola through the last
    three (arclength, parameter) points around the turn."""
    s3, a3 = np.asarray(arclength[-3:], float), np.asarray(values[-3:], float)
    if len(s3) < 3:
        return float(a3[-1])
    a, b, c = np.polyfit(s3 - s3[1], a3, 2)
    if a == 0:
        return float(a3[1])
    return float(c - b * b / (4 * a))


def solve_equilibrium(deriv: SymbolicDerivatives, p: np.ndarray, guess: np.ndarray, tol: float = 1e-12,
                      max_iter: int = 60) -> np.ndarray:
    """Newton's method with the exact Jacobian and a backtracking line search.

    Converged when the residual is ``tol`` relative to the residual at the guess (plus ``tol``), not
    relative to |x|: a system without an equilibrium sends x to infinity, where a tolerance scaled
    by |x| would call any residual converged.
    """
    x = np.array(guess, dtype=float)
    f0 = float(np.linalg.norm(deriv.f(x, p)))
    if not np.isfinite(f0):
        raise AnalysisError(f"{deriv.model.name}: the right-hand side is not finite at the guess "
                            f"{np.round(guess, 6).tolist()}")
    for _ in range(max_iter):
        fx = deriv.f(x, p)
        norm = np.linalg.norm(fx)
        if norm < tol * (1 + f0):
            return x
        try:
            dx = np.linalg.solve(deriv.jac(x, p), -fx)
        except np.linalg.LinAlgError:
            dx = np.linalg.lstsq(deriv.jac(x, p), -fx, rcond=None)[0]
        step = 1.0
        while step > 1e-6:
            trial = x + step * dx
            if np.all(np.isfinite(trial)) and np.linalg.norm(deriv.f(trial, p)) < norm:
                break
            step *= 0.5
        x = x + step * dx
    if np.all(np.isfinite(x)) and np.linalg.norm(deriv.f(x, p)) < 1e-8 * (1 + f0):
        return x
    raise AnalysisError(f"{deriv.model.name}: no equilibrium found near {np.round(guess, 6).tolist()} "
                        f"(Newton ended at {np.round(x, 6).tolist()}): give a [guess] near one, or check the equations")


@dataclass
class Branch:
    """An equilibrium branch: parameter values, states and eigenvalues at each point."""

    param: str
    values: np.ndarray
    states: np.ndarray
    eigenvalues: np.ndarray
    folds: list[float] = field(default_factory=list)

    @property
    def max_real(self) -> np.ndarray:
        return self.eigenvalues.real.max(axis=1)


def follow_equilibria(model: SymbolicModel, param: str, low: float, high: float, *,
                      guess: Mapping[str, float] | np.ndarray | None = None,
                      parameters: Mapping[str, float] | None = None, max_points: int = 2000,
                      step: float | None = None, deriv: SymbolicDerivatives | None = None) -> Branch:
    """Continue the equilibrium from ``param = low`` towards ``high`` by pseudo-arclength."""
    if not low < high:
        raise UserInputError(f"LOW must be below HIGH, got {low} {high}", field="--range")
    deriv = deriv or SymbolicDerivatives(model, param)
    p = _pvec(model, parameters)
    j = model.parameter_names.index(param)
    p[j] = low
    x0 = (model.initial_vector(guess) if isinstance(guess, Mapping) else
          np.zeros(deriv.n) if guess is None else np.asarray(guess, float))
    x = solve_equilibrium(deriv, p, x0)
    span = high - low
    # pseudo-arclength in scaled coordinates ẑ = z / scale: states by max(|x|, 1e-3·|x|max, 1e-6),
    # the parameter by the range, so that one step moves at most ~ds of either
    sx = np.maximum(np.abs(x), max(1e-3 * float(np.max(np.abs(x))), 1e-6))
    scale = np.concatenate([sx, [span]])
    ds = step or 1.0 / 200.0
    ds_min, ds_max = 1e-7, 0.02
    values, states, eigs, folds = [low], [x.copy()], [np.linalg.eigvals(deriv.jac(x, p))], []
    arc = [0.0]
    tangent = None
    alpha = low
    for _ in range(max_points):
        p[j] = alpha
        M = np.hstack([deriv.jac(x, p), deriv.dalpha(x, p)[:, None]]) * scale[None, :]
        t = np.linalg.svd(M)[2][-1]  # unit null vector in scaled coordinates
        if tangent is None:
            t = t if t[-1] > 0 else -t
        elif np.dot(t, tangent) < 0:
            t = -t
        z = np.concatenate([x, [alpha]])
        h = ds
        while True:
            ok, z_new, iterations = _correct(deriv, p, j, z + h * t * scale, t / scale, scale)
            if ok and np.linalg.norm((z_new - z) / scale) < 2.5 * h:
                break
            h *= 0.5
            if h < ds_min:
                return Branch(param, np.array(values), np.array(states), np.array(eigs), folds)
        ds = min(ds_max, h * (1.3 if iterations <= 3 else 1.0))
        turned = tangent is not None and np.sign(t[-1]) != np.sign(tangent[-1])
        tangent = t
        arc.append(arc[-1] + float(np.linalg.norm((z_new - z) / scale)))
        x, alpha = z_new[:-1], z_new[-1]
        if turned:
            folds.append(fold_value(arc[-3:], [*values[-2:], alpha]))
        scale[:-1] = np.maximum(scale[:-1], np.abs(x))  # the states' scale follows the branch
        if alpha > high or alpha < low - 1e-9 * abs(span):
            break
        p[j] = alpha
        values.append(alpha)
        states.append(x.copy())
        eigs.append(np.linalg.eigvals(deriv.jac(x, p)))
    return Branch(param, np.array(values), np.array(states), np.array(eigs), folds)


def _correct(deriv, p, j, z, t, scale, tol=1e-11, max_iter=12):
    """Newton on (f(x, α), t·(z − z_pred)) = 0; returns (converged, z, iterations)."""
    z = z.copy()
    z0 = z.copy()
    for it in range(max_iter):
        p[j] = z[-1]
        fx = deriv.f(z[:-1], p)
        g = np.concatenate([fx, [np.dot(t, z - z0)]])
        if np.linalg.norm(fx) < tol * (1 + np.linalg.norm(z[:-1])) and abs(g[-1]) < 1e-9:
            return True, z, it
        M = np.vstack([np.hstack([deriv.jac(z[:-1], p), deriv.dalpha(z[:-1], p)[:, None]]), t[None, :]])
        try:
            dz = np.linalg.solve(M, -g)
        except np.linalg.LinAlgError:
            return False, z, it
        z = z + dz
        if not np.all(np.isfinite(z)):
            return False, z, it
    return False, z, max_iter


@dataclass
class HopfPoint:
    param: str
    value: float
    omega: float
    l1: float
    state: dict[str, float]
    q: np.ndarray
    p: np.ndarray
    dmu: float  # d Re λ / dα at the Hopf point (transversality)
    l1_gh: float | None = None  # 2a of Guckenheimer–Holmes, planar systems only
    c1: complex = 0j  # complex normal-form coefficient (l1 = Re c1 / ω)

    @property
    def criticality(self) -> str:
        return "supercritical" if self.l1 < 0 else "subcritical"

    @property
    def excitation(self) -> str:
        return "soft" if self.l1 < 0 else "hard"

    def amplitudes(self, value: float) -> dict[str, float] | None:
        """Predicted oscillation amplitude of each state at parameter ``value`` (None where no cycle)."""
        r = self.radius(value)
        if r is None:
            return None
        return {name: 2 * r * abs(qj) for name, qj in zip(self.state, self.q)}

    def radius(self, value: float) -> float | None:
        """Normal-form radius r = √(−μ/(ω l1)) of the small cycle at ``value`` (None where none exists)."""
        mu = self.dmu * (value - self.value)
        if self.l1 == 0 or mu / self.l1 >= 0:
            return None
        return math.sqrt(-mu / (self.omega * self.l1))

    def frequency(self, value: float) -> float:
        """Angular frequency of the small cycle to first order: ω + Im(c1) r²."""
        r = self.radius(value) or 0.0
        return self.omega + self.c1.imag * r * r

    def to_dict(self) -> dict:
        return {"param": self.param, "value": self.value, "omega": self.omega, "l1": self.l1,
                "criticality": self.criticality, "state": self.state}


def first_lyapunov(deriv: SymbolicDerivatives, x: np.ndarray, p: np.ndarray):
    """``(l1, ω, q, p, c1)`` at an equilibrium x with a pair ±iω (Kuznetsov eq. 3.20, see module docstring);
    c1 is the complex cubic coefficient of the normal form, whose imaginary part shifts the frequency."""
    A = deriv.jac(x, p)
    lam, vecs = np.linalg.eig(A)
    k = int(np.argmin(np.abs(lam.real) + np.where(lam.imag > 0, 0.0, np.inf)))
    omega = float(lam[k].imag)
    if not omega > 0:
        raise AnalysisError("no eigenvalue pair ±iω at this point")
    q = vecs[:, k].astype(complex)
    q = q / np.sqrt(np.vdot(q, q).real)
    lt, wt = np.linalg.eig(A.T)
    kk = int(np.argmin(np.abs(lt - (-1j * omega))))
    pv = wt[:, kk].astype(complex)
    pv = pv / np.conj(np.vdot(pv, q))  # now ⟨p, q⟩ = p̄·q = 1
    d2, d3 = deriv.tensors(x, p)

    def B(u, v):
        return np.einsum("ijk,j,k->i", d2, u, v)

    def C(u, v, w):
        return np.einsum("ijkl,j,k,l->i", d3, u, v, w)

    qb = np.conj(q)
    n = len(x)
    term1 = np.vdot(pv, C(q, q, qb))
    term2 = np.vdot(pv, B(q, np.linalg.solve(A, B(q, qb))))
    term3 = np.vdot(pv, B(qb, np.linalg.solve(2j * omega * np.eye(n) - A, B(q, q))))
    c1 = complex(term1 - 2 * term2 + term3) / 2  # normal form ż = (iω + μ)z + c1 z|z|²: l1 = Re c1 / ω
    l1 = float(c1.real / omega)
    return l1, omega, q, pv, c1


def guckenheimer_holmes(deriv: SymbolicDerivatives, x: np.ndarray, p: np.ndarray) -> float:
    """Coefficient a of G&H (3.4.11) for a planar system at a Hopf point (l₁ = 2a)."""
    if deriv.n != 2:
        raise AnalysisError("the Guckenheimer–Holmes form is for planar systems")
    A = deriv.jac(x, p)
    lam, vecs = np.linalg.eig(A)
    k = int(np.argmax(lam.imag))
    omega = float(lam[k].imag)
    v = vecs[:, k] / np.sqrt(np.vdot(vecs[:, k], vecs[:, k]).real)
    # columns √2 (Re q, −Im q), ⟨q, q⟩ = 1, take A to [[0, −ω], [ω, 0]]; the √2 fixes the scale that
    # a depends on (for van der Pol it gives the textbook change x, −y), and then l₁ = 2a
    P = math.sqrt(2.0) * np.column_stack([v.real, -v.imag])
    Pinv = np.linalg.inv(P)
    d2, d3 = deriv.tensors(x, p)
    # derivatives of the transformed field F(u) = P^-1 f(x + P u)
    d2u = np.einsum("ai,ijk,jb,kc->abc", Pinv, d2, P, P)
    d3u = np.einsum("ai,ijkl,jb,kc,ld->abcd", Pinv, d3, P, P, P)
    f, g = 0, 1
    X, Y = 0, 1
    fxxx, fxyy = d3u[f, X, X, X], d3u[f, X, Y, Y]
    gxxy, gyyy = d3u[g, X, X, Y], d3u[g, Y, Y, Y]
    fxy, fxx, fyy = d2u[f, X, Y], d2u[f, X, X], d2u[f, Y, Y]
    gxy, gxx, gyy = d2u[g, X, Y], d2u[g, X, X], d2u[g, Y, Y]
    return float((fxxx + fxyy + gxxy + gyyy) / 16
                 + (fxy * (fxx + fyy) - gxy * (gxx + gyy) - fxx * gxx + fyy * gyy) / (16 * omega))


def _complex_crossings(branch: Branch, imag_tol: float) -> list[int]:
    out = []
    for i in range(len(branch.values) - 1):
        a, b = branch.eigenvalues[i], branch.eigenvalues[i + 1]
        ca = a[np.abs(a.imag) > imag_tol]
        cb = b[np.abs(b.imag) > imag_tol]
        if ca.size == 0 or cb.size == 0:
            continue
        na = int(np.sum(ca.real > 0))
        nb = int(np.sum(cb.real > 0))
        if na != nb:
            out.append(i)
    return out


#: The largest system the Hopf analysis takes: l1 needs the symbolic third derivatives, n⁴ of them
#: (20 states: 160,000 expressions), and every Jacobian along the branch.
MAX_STATES = 20
#: The largest magnitude of a continuation range: the branch is followed in steps scaled to the range.
MAX_RANGE = 1e12


def check_continuation(model: SymbolicModel, param: str, low: float, high: float) -> None:
    """Refuse, before any work, a parameter the system does not have, a range that is not ``LOW < HIGH``, and
    what :func:`check_analysis_size` refuses."""
    if param not in model.parameters:
        raise UserInputError(f"unknown parameter {param!r}", field="--param", allowed=", ".join(model.parameters))
    if not (isinstance(low, (int, float)) and isinstance(high, (int, float)) and math.isfinite(low)
            and math.isfinite(high) and low < high):
        raise UserInputError(f"need finite LOW < HIGH, got {low} {high}", field="--range")
    check_analysis_size(model, low, high)


def check_analysis_size(model: SymbolicModel, low: float, high: float) -> None:
    """Refuse, before any work, a system too large for the symbolic analysis or a range it cannot walk."""
    n = len(model.state_names)
    if n > MAX_STATES:
        raise UserInputError(f"{n} states", field="system.states",
                             allowed=f"at most {MAX_STATES} for hopf and cycles (simulate takes more)")
    if not (math.isfinite(low) and math.isfinite(high) and max(abs(low), abs(high)) <= MAX_RANGE):
        raise UserInputError(f"range {low:g} … {high:g}", field="--range",
                             allowed=f"finite values of magnitude at most {MAX_RANGE:g}")


def find_hopf(model: SymbolicModel, param: str, low: float, high: float, *,
              guess: Mapping[str, float] | np.ndarray | None = None, parameters: Mapping[str, float] | None = None,
              branch: Branch | None = None) -> tuple[list[HopfPoint], Branch]:
    """Hopf points on the equilibrium branch from ``low`` to ``high`` (see module docstring)."""
    check_continuation(model, param, low, high)
    deriv = SymbolicDerivatives(model, param)
    branch = branch or follow_equilibria(model, param, low, high, guess=guess, parameters=parameters, deriv=deriv)
    p = _pvec(model, parameters)
    j = model.parameter_names.index(param)
    scale = max(1e-9, float(np.max(np.abs(branch.eigenvalues.imag))) if branch.eigenvalues.size else 1.0)
    points: list[HopfPoint] = []
    for i in _complex_crossings(branch, 1e-7 * scale):
        x_lo, x_hi = branch.states[i], branch.states[i + 1]
        a_lo, a_hi = branch.values[i], branch.values[i + 1]

        def re_at(alpha, x_start):
            p[j] = alpha
            x = solve_equilibrium(deriv, p, x_start)
            lam = np.linalg.eigvals(deriv.jac(x, p))
            lam = lam[lam.imag > 1e-7 * scale]
            return float(lam.real[np.argmin(np.abs(lam.real))]), x

        g_lo, _ = re_at(a_lo, x_lo)
        x_mid = x_lo
        for _ in range(80):
            a_mid = 0.5 * (a_lo + a_hi)
            g_mid, x_mid = re_at(a_mid, x_mid)
            if (g_mid > 0) == (g_lo > 0):
                a_lo, g_lo = a_mid, g_mid
            else:
                a_hi = a_mid
            if abs(a_hi - a_lo) < 1e-13 * max(1.0, abs(a_mid)):
                break
        alpha0 = 0.5 * (a_lo + a_hi)
        p[j] = alpha0
        x0 = solve_equilibrium(deriv, p, x_mid)
        lam = np.linalg.eigvals(deriv.jac(x0, p))
        pair = lam[lam.imag > 1e-7 * scale]
        # a complex pair that merely became real in the bracket is no Hopf point
        if pair.size == 0 or np.min(np.abs(pair.real)) > 1e-6 * max(1.0, float(np.max(np.abs(lam)))):
            continue
        l1, omega, q, pv, c1 = first_lyapunov(deriv, x0, p)
        h = 1e-6 * max(1.0, abs(alpha0))
        mu_p, _ = re_at(alpha0 + h, x0)
        mu_m, _ = re_at(alpha0 - h, x0)
        p[j] = alpha0
        gh = 2 * guckenheimer_holmes(deriv, x0, p) if deriv.n == 2 else None
        points.append(HopfPoint(param, float(alpha0), omega, l1, dict(zip(model.state_names, map(float, x0))), q, pv,
                                (mu_p - mu_m) / (2 * h), gh, c1))
    return points, branch
