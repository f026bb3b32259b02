"""Limit cycles: shooting, Floquet multipliers, continuation from a Hopf point, folds (SPEC §4.3).

A periodic orbit is ``(x₀, T)`` with φ_T(x₀) = x₀, where φ is the flow of the compiled model
(Dormand–Prince, rtol 1e-11), plus the phase condition ``f(x_ref)·(x₀ − x_ref) = 0``. Newton's
method uses the monodromy matrix M = ∂φ_T/∂x₀ from finite differences of the flow. The Floquet
multipliers are the eigenvalues of M; one is 1 (the flow direction), the cycle is stable when the
others lie inside the unit circle. Branches are continued in (x₀, T, α) by pseudo-arclength, so
that they pass folds of cycles, where a multiplier crosses +1 and the parameter turns back: the
bistable interval of a hard excitation lies between a subcritical Hopf point and such a fold.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Mapping

import numpy as np

from .. import checks
from ..models.base import SymbolicModel
from ..simulate.solvers import run_segment
from .hopf import AnalysisError, HopfPoint, SymbolicDerivatives, fold_value

RTOL, ATOL = 1e-11, 1e-13


class Flow:
    """φ_T(x₀; p) of a model by the compiled Dormand–Prince loop (final state only, or samples)."""

    def __init__(self, model: SymbolicModel, param: str) -> None:
        self.model = model
        self.compiled = model.compile("smooth")
        self.j = model.parameter_names.index(param)
        self.n = len(model.state_names)
        self._t = np.empty(1)
        self._y = np.empty((1, self.n))

    def __call__(self, x0: np.ndarray, T: float, p: np.ndarray) -> np.ndarray:
        seg = run_segment(self.compiled, "dopri5", 0.0, T, np.asarray(x0, float), p, rtol=RTOL, atol=ATOL,
                          max_step=T / 20.0, fixed_step=0.0, out_t=self._t, out_y=self._y, sample_dt=1e30, k0=0)
        if seg.status != 0:
            raise AnalysisError(f"integration failed while shooting (status {seg.status})")
        return seg.y

    def samples(self, x0: np.ndarray, T: float, p: np.ndarray, n: int = 400) -> np.ndarray:
        t = np.empty(n + 1)
        y = np.empty((n + 1, self.n))
        run_segment(self.compiled, "dopri5", 0.0, T, np.asarray(x0, float), p, rtol=RTOL, atol=ATOL,
                    max_step=T / 20.0, fixed_step=0.0, out_t=t, out_y=y, sample_dt=T / n, k0=0)
        return y


@dataclass
class Cycle:
    value: float
    x0: np.ndarray
    period: float
    multipliers: np.ndarray
    amplitude: dict[str, float]

    @property
    def stable(self) -> bool:
        others = np.delete(self.multipliers, np.argmin(np.abs(self.multipliers - 1.0)))
        return bool(np.all(np.abs(others) < 1.0 + 1e-6))

    def to_dict(self) -> dict:
        return {"value": self.value, "period": self.period, "stable": self.stable,
                "multipliers": [[float(m.real), float(m.imag)] for m in self.multipliers],
                "amplitude": self.amplitude, "x0": self.x0.tolist()}


@dataclass
class CycleBranch:
    param: str
    cycles: list[Cycle] = field(default_factory=list)
    folds: list[float] = field(default_factory=list)
    stop_reason: str = ""


def _residual(flow: Flow, x0, T, p, x_ref, f_ref):
    return np.concatenate([flow(x0, T, p) - x0, [np.dot(f_ref, x0 - x_ref)]])


def _jacobian(flow: Flow, deriv: SymbolicDerivatives, x0, T, p, f_ref, with_param: bool):
    n = flow.n
    base = flow(x0, T, p)
    M = np.empty((n, n))
    for k in range(n):
        h = 1e-7 * max(1.0, abs(x0[k]))
        e = np.zeros(n)
        e[k] = h
        M[:, k] = (flow(x0 + e, T, p) - base) / h
    cols = [M - np.eye(n), deriv.f(base, p)[:, None]]
    if with_param:
        j = flow.j
        h = 1e-7 * max(1.0, abs(p[j]))
        pp = p.copy()
        pp[j] += h
        cols.append(((flow(x0, T, pp) - base) / h)[:, None])
    top = np.hstack(cols)
    bottom = np.concatenate([f_ref, [0.0], [0.0] if with_param else []])[None, :]
    return np.vstack([top, bottom]), M


def _cycle(flow: Flow, p, x0, T, M) -> Cycle:
    orbit = flow.samples(x0, T, p)
    amp = {name: float(np.ptp(orbit[:, i]) / 2) for i, name in enumerate(flow.model.state_names)}
    return Cycle(float(p[flow.j]), x0.copy(), float(T), np.linalg.eigvals(M), amp)


def shoot(model: SymbolicModel, param: str, value: float, x0: np.ndarray, T: float, *,
          parameters: Mapping[str, float] | None = None, tol: float = 1e-9, max_iter: int = 40,
          flow: Flow | None = None, deriv: SymbolicDerivatives | None = None) -> Cycle:
    """Converge a periodic orbit at ``param = value`` from the guess (x0, T)."""
    flow = flow or Flow(model, param)
    deriv = deriv or SymbolicDerivatives(model, param)
    p = model.parameter_vector(parameters)
    p[flow.j] = value
    x = np.asarray(x0, float).copy()
    x_ref = x.copy()
    f_ref = deriv.f(x_ref, p)
    for _ in range(max_iter):
        r = _residual(flow, x, T, p, x_ref, f_ref)
        if np.linalg.norm(r) < tol * (1 + np.linalg.norm(x)):
            _, M = _jacobian(flow, deriv, x, T, p, f_ref, False)
            return _cycle(flow, p, x, T, M)
        J, _ = _jacobian(flow, deriv, x, T, p, f_ref, False)
        dz = np.linalg.lstsq(J, -r, rcond=None)[0]
        # damped Newton: near a Hopf point M − I is nearly singular and a full step can jump to a
        # multiple of the period; bound the period change and backtrack on the residual
        lam = min(1.0, 0.2 * T / max(abs(dz[-1]), 1e-300))
        norm = np.linalg.norm(r)
        for _ in range(12):
            xt, Tt = x + lam * dz[:-1], T + lam * dz[-1]
            if Tt > 0 and np.all(np.isfinite(xt)):
                try:
                    if np.linalg.norm(_residual(flow, xt, Tt, p, x_ref, f_ref)) < norm:
                        break
                except AnalysisError:
                    pass
            lam *= 0.5
        x, T = xt, Tt
        if not (np.all(np.isfinite(x)) and T > 0):
            break
    raise AnalysisError(f"shooting did not converge at {param} = {value:g}")


def continue_cycles(model: SymbolicModel, hopf: HopfPoint, low: float, high: float, *,
                    parameters: Mapping[str, float] | None = None, max_points: int = 200,
                    first_offset: float | None = None, step: float | None = None) -> CycleBranch:
    """Continue the cycles born at ``hopf`` within [low, high] (amplitude and period against the parameter)."""
    checks.count(max_points, "--max-points")
    param = hopf.param
    flow = Flow(model, param)
    deriv = SymbolicDerivatives(model, param)
    p = model.parameter_vector(parameters)
    span = high - low
    side = 1.0 if hopf.dmu * hopf.l1 < 0 else -1.0  # where μ/l1 < 0, i.e. where the small cycle exists
    delta = side * (first_offset or 1e-3 * max(abs(span), 1e-9))
    value = hopf.value + delta
    amps = hopf.amplitudes(value)
    x_eq = np.array(list(hopf.state.values()))
    if amps is None:
        raise AnalysisError("no small cycle predicted next to this Hopf point")
    r = hopf.radius(value)
    guess = x_eq + 2 * r * np.real(hopf.q)
    cyc = shoot(model, param, value, guess, 2 * math.pi / hopf.frequency(value), parameters=parameters, flow=flow,
                deriv=deriv)
    branch = CycleBranch(param, [cyc])
    z = np.concatenate([cyc.x0, [cyc.period, value]])
    # arclength in scaled coordinates: states by the cycle size, T by the period, α by the range
    scale = np.concatenate([np.full(len(cyc.x0), max(max(cyc.amplitude.values()), 1e-6)), [cyc.period], [abs(span)]])
    tangent = None
    ds = step or 0.02
    ds_max = 0.25
    arc = [0.0]
    for _ in range(max_points):
        p[flow.j] = z[-1]
        x, T = z[:-2], z[-2]
        f_ref = deriv.f(x, p)
        J, _ = _jacobian(flow, deriv, x, T, p, f_ref, True)
        _, _, vt = np.linalg.svd(J * scale[None, :])
        t = vt[-1] * scale
        t = t / np.linalg.norm(t / scale)
        if tangent is None:
            t = t if np.sign(t[-1]) == side else -t
        elif np.dot(t / scale, tangent / scale) < 0:
            t = -t
        h = ds
        previous = branch.cycles[-1]
        left = False
        for _attempt in range(12):
            ok, z_new, M, iterations = _arclength_newton(flow, deriv, p, z + h * t, t / scale**2, x, f_ref)
            if ok and not (low <= z_new[-1] <= high):
                left = True  # accepted only once a small step also leaves the range
                if h < 1e-3:
                    break
            elif ok:
                left = False
                p[flow.j] = z_new[-1]
                cand = _cycle(flow, p, z_new[:-2], z_new[-2], M)
                # a collapse within one step is the corrector falling onto the trivial solution x0 = x_eq
                if max(cand.amplitude.values()) > 0.3 * max(previous.amplitude.values()):
                    break
            h *= 0.5
        else:
            branch.stop_reason = "corrector failed"
            break
        if left:
            branch.stop_reason = "left the parameter range"
            break
        ds = min(ds_max, h * (1.5 if iterations <= 4 else 1.0))
        turned = tangent is not None and np.sign(t[-1]) != np.sign(tangent[-1])
        tangent = t
        arc.append(arc[-1] + float(np.linalg.norm((z_new - z) / scale)))
        z = z_new
        branch.cycles.append(cand)
        if turned and len(branch.cycles) >= 3:
            branch.folds.append(fold_value(arc[-3:], [c.value for c in branch.cycles[-3:]]))
        scale[:-2] = max(max(cand.amplitude.values()), 1e-6)
        scale[-2] = cand.period
        if max(cand.amplitude.values()) < 1e-3 * max(max(c.amplitude.values()) for c in branch.cycles):
            branch.stop_reason = "amplitude vanished (another Hopf point)"
            break
    else:
        branch.stop_reason = "max points"
    return branch


def _arclength_newton(flow, deriv, p, z, t, x_ref, f_ref, tol=1e-9, max_iter=25):
    """Newton on (φ_T(x) − x, phase, arclength); returns (converged, z, monodromy, iterations)."""
    z0 = z.copy()
    z = z.copy()
    M = None
    for it in range(max_iter):
        p[flow.j] = z[-1]
        x, T = z[:-2], z[-2]
        if not T > 0:
            return False, z, M, it
        r = np.concatenate([flow(x, T, p) - x, [np.dot(f_ref, x - x_ref)], [np.dot(t, z - z0)]])
        J, M = _jacobian(flow, deriv, x, T, p, f_ref, True)
        J = np.vstack([J, t[None, :]])
        if np.linalg.norm(r) < tol * (1 + np.linalg.norm(z)):
            return True, z, M, it
        try:
            dz = np.linalg.solve(J, -r)
        except (np.linalg.LinAlgError, AnalysisError):
            return False, z, M, it
        z = z + dz
        if not np.all(np.isfinite(z)):
            return False, z, M, it
    return False, z, M, max_iter
