"""Does the bus's own drive line self-excite? One driven corner of the preset with its tyre file (issue 24, item 2).

The model is the paper's Fig. 1 drive (eq. 11 corrected, :func:`~tractionosc.models.oscillators.drive_model`)
with the bus's values — a rear wheel's share of the sprung mass, the axle's share as the wheel mass on the
longitudinal carcass compliance and its damping, the rotor inertia reflected through the reducer, the drive
line's stiffness and damping, the rolling radius — and, instead of the paper's laws, the longitudinal Magic
Formula F_x(κ) of the preset's ``.tir`` file at the wheel's static load and the road's μ
(:class:`~tractionosc.laws.pacejka.magic_formula.Pacejka`). A dual wheel is two identical halves: one tyre
at half the wheel's load with half of every mass, inertia, stiffness and damping (same frequencies, same
damping ratios). In relative coordinates at a frozen vehicle speed (:func:`.reduced.reduce_drive`) steady
slip is an equilibrium; it is continued in the motor torque by pseudo-arclength through the adhesion peak
(a fold) onto the falling branch of μ(κ), and :func:`.hopf.find_hopf` gives the Hopf points with their first
Lyapunov coefficient (l1 < 0 supercritical: soft excitation; l1 > 0 subcritical: hard) — the paper's §2
question asked of the bus.

On the traction branch κ ≥ 0, so the Magic Formula's ``sign(κ)`` terms (the curvature factor's PEX4) are
replaced by 1: the derivatives the Lyapunov coefficient needs then exist (a ``sign`` has none at 0).

What it leaves out (the twin has them): the vertical dynamics and the load's fluctuation, the tyre's
relaxation length, the other wheel, the control unit. It answers whether the drive line *can* lose its
damping at some steady slip; the twin's closed-loop modes along a run say whether the bus gets there.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any, Sequence

import numpy as np
import sympy as sp

from ..errors import UserInputError
from ..params import load_parameters
from ..params.schema import G


def corner_model(preset: str = "ebus-18t", mu: float | None = None, overrides=None):
    """``(reduced model, info)``: one rear corner of ``preset`` (module docstring); ``info`` holds the law's peak
    force and its slip per tyre, the number of tyres and the torque the peak holds."""
    from ..data import tire_path
    from ..laws.pacejka.magic_formula import Pacejka
    from ..models.oscillators import drive_model
    from .reduced import reduce_drive

    b = load_parameters(preset, overrides or {}).values
    mu = b.road.mu if mu is None else float(mu)
    if not (math.isfinite(mu) and 0 < mu <= 1.5):
        raise UserInputError(f"mu {mu!r}", field="--mu", allowed="0 < mu <= 1.5")
    tyres = 2 if b.tire.rear_dual else 1
    axle = b.suspension.rear_axle_mass
    wheel_load = b.vehicle.rear_axle_load * G / 2
    law = Pacejka(tir=str(tire_path(b.tire.tir_file)), fz=wheel_load / tyres, mu_road=mu)
    whole = {"sprung_mass": (b.vehicle.rear_axle_load - axle) / 2, "wheel_mass": axle / 2,
             "stiffness": tyres * b.tire.longitudinal_stiffness, "damping": tyres * b.suspension.longitudinal_damping,
             "wheel_inertia": b.tire.rear_wheel_inertia, "rotor_inertia": b.drive.rotor_inertia * b.drive.gear_ratio**2,
             "shaft_stiffness": b.drive.shaft_stiffness, "shaft_damping": b.drive.shaft_damping}
    half = {k: v / tyres for k, v in whole.items()}
    model = drive_model(law, mode="traction", radius=b.tire.rolling_radius, motor_torque=0.0, **half)
    red = reduce_drive(model)
    red = dataclasses.replace(red, rhs={k: v.replace(sp.sign, lambda *a: sp.Integer(1)) for k, v in red.rhs.items()})
    kappa = np.linspace(1e-4, 1.0, 4001)
    force = np.asarray(law(kappa), float)
    k = int(np.argmax(force))
    info = {"mu": mu, "tyres": tyres, "wheel_load_N": wheel_load, "peak_force_N": float(force[k]) * tyres,
            "peak_slip": float(kappa[k]), "adhesion_torque_Nm": float(force[k]) * tyres * b.tire.rolling_radius,
            "radius": b.tire.rolling_radius,
            "free_drive_line_hz": math.sqrt(whole["shaft_stiffness"] * (1 / whole["wheel_inertia"]
                                                                        + 1 / whole["rotor_inertia"])) / (2 * math.pi)}
    return red, info


def _branch(red, info, speed: float, deriv) -> tuple[Any, np.ndarray, np.ndarray]:
    """``(branch, slip, least ζ)`` of the corner's steady-slip branch at ``speed``: the equilibria continued in the
    motor torque from 2 % to 130 % of the adhesion torque (through the fold at the peak onto the falling branch),
    each point's slip and the least damping ratio of its oscillatory modes (NaN where it has none). ``deriv`` is
    the model's :class:`.hopf.SymbolicDerivatives`, lambdified once for every speed (the speed is a parameter)."""
    from .hopf import follow_equilibria

    if not (math.isfinite(speed) and 0.5 <= speed <= 40.0):
        raise UserInputError(f"speed {speed!r}", field="--speed", allowed="0.5 <= speed <= 40 m/s")
    red.parameters["speed"] = float(speed)
    per_tyre = info["adhesion_torque_Nm"] / info["tyres"]
    branch = follow_equilibria(red, "motor_torque", 0.02 * per_tyre, 1.3 * per_tyre, guess={"w": 0.01}, deriv=deriv)
    slip = branch.states[:, red.state_names.index("w")] / speed
    least = np.array([min((float(-lam.real / abs(lam)) for lam in ev if abs(lam.imag) > 1e-6), default=np.nan)
                      for ev in branch.eigenvalues])
    return branch, slip, least


def _least(values: np.ndarray) -> float | None:
    finite = values[np.isfinite(values)]
    return float(finite.min()) if finite.size else None


def corner_analysis(preset: str = "ebus-18t", mus: Sequence[float] = (0.8, 0.35, 0.2),
                    speeds: Sequence[float] = (3.0, 8.0, 15.0), overrides=None) -> list[dict[str, Any]]:
    """One row per (μ, speed): the Hopf points on the corner's steady-slip branch (motor torque at the wheel, slip,
    frequency, l1, criticality), the least damping ratio of its oscillatory modes on the rising and on the falling
    branch of μ(κ), and the largest real eigenvalue on the falling branch (> 0: the slip runs away there)."""
    from .hopf import SymbolicDerivatives, find_hopf

    rows = []
    for mu in mus:
        red, info = corner_model(preset, mu, overrides)
        tyres = info["tyres"]
        per_tyre = info["adhesion_torque_Nm"] / tyres
        deriv = SymbolicDerivatives(red, "motor_torque")
        for speed in speeds:
            branch, slip, least = _branch(red, info, speed, deriv)
            points, _ = find_hopf(red, "motor_torque", 0.02 * per_tyre, 1.3 * per_tyre, branch=branch)
            falling = slip > info["peak_slip"]
            rows.append({
                "mu": mu, "speed_m_s": float(speed), "adhesion_torque_Nm": info["adhesion_torque_Nm"],
                "peak_slip": info["peak_slip"], "free_drive_line_hz": info["free_drive_line_hz"],
                "hopf": [{"motor_torque_Nm": h.value * tyres, "torque_share_of_adhesion": h.value / per_tyre,
                          "slip": h.state["w"] / speed, "frequency_hz": h.omega / (2 * math.pi), "l1": h.l1,
                          "criticality": h.criticality,
                          "excitation": "soft" if h.l1 < 0 else "hard"} for h in points],
                "least_damping_rising": _least(least[~falling]), "least_damping_falling": _least(least[falling]),
                "largest_real_eigenvalue_falling": float(branch.max_real[falling].max()) if falling.any() else None,
            })
    return rows


def _falling_damping(red, info, speed: float, deriv) -> float:
    """Least damping ratio of the oscillatory modes on the falling branch at ``speed`` (inf without one)."""
    _, slip, least = _branch(red, info, speed, deriv)
    value = _least(least[slip > info["peak_slip"]])
    return math.inf if value is None else value


def critical_speed(preset: str = "ebus-18t", mu: float | None = None, *, low: float = 0.5, high: float = 40.0,
                   tol: float = 0.01, overrides=None) -> dict[str, Any]:
    """The ζ = 0 boundary of the corner in speed: below ``critical_speed_m_s`` the drive-line mode is undamped
    somewhere on the falling branch of μ(κ) (between the two Hopf points of :func:`corner_analysis`), above it
    damped everywhere — by bisection on the falling branch's least damping ratio (``tol`` in m/s). None when the
    mode is damped at ``low`` already, ``high`` when it is still undamped there."""
    from .hopf import SymbolicDerivatives

    red, info = corner_model(preset, mu, overrides)
    deriv = SymbolicDerivatives(red, "motor_torque")
    z_low, z_high = _falling_damping(red, info, low, deriv), _falling_damping(red, info, high, deriv)
    out = {"mu": info["mu"], "least_damping_at_low": z_low, "least_damping_at_high": z_high}
    if z_low >= 0:
        return {**out, "critical_speed_m_s": None}
    if z_high < 0:
        return {**out, "critical_speed_m_s": high}
    a, b = low, high
    while b - a > tol:
        m = 0.5 * (a + b)
        a, b = (m, b) if _falling_damping(red, info, m, deriv) < 0 else (a, m)
    return {**out, "critical_speed_m_s": 0.5 * (a + b)}


def corner_map(preset: str = "ebus-18t", mu: float | None = None,
               speeds: Sequence[float] = tuple(np.linspace(1.0, 20.0, 20)), overrides=None) -> dict[str, Any]:
    """The least damping ratio of the corner's oscillatory modes over (speed, slip) on its steady-slip branch:
    ``{"mu", "peak_slip", "speeds", "slips" (the common log grid), "damping" (speeds × slips, NaN where the branch
    has no point)}``; its ζ = 0 contour is the stability boundary (the Hopf points' locus)."""
    from .hopf import SymbolicDerivatives

    red, info = corner_model(preset, mu, overrides)
    deriv = SymbolicDerivatives(red, "motor_torque")
    slips = np.geomspace(1e-3, 2.0, 240)
    grid = np.full((len(speeds), slips.size), np.nan)
    for i, speed in enumerate(speeds):
        _, s, z = _branch(red, info, speed, deriv)
        order = np.argsort(s)
        s, z = s[order], z[order]
        inside = (slips >= s[0]) & (slips <= s[-1])
        grid[i, inside] = np.interp(slips[inside], s, z)
    return {"mu": info["mu"], "peak_slip": info["peak_slip"], "speeds": np.asarray(speeds, float), "slips": slips,
            "damping": grid}
