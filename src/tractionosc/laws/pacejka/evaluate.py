"""Evaluate a Magic Formula 5.2 / 6.1 / 6.2 tyre at arrays of operating points: every output MFeval gives.

Inputs broadcast against each other: load F_z (N), slip κ, slip angle α and inclination γ (rad), turn
slip φ_t (1/m), forward speed V_x (m/s), inflation pressure p (Pa; default the file's INFLPRES) and
optionally the wheel's spin Ω (rad/s; default from κ, V_x and the effective rolling radius). The
conditioning (limit checks, the low-speed model, the camber part of the spin φ) follows the TNO
MF-Tyre documentation as MFeval implements it; the forces and moments are :mod:`.steady_state`, the
radii and contact patch :mod:`.vertical`. Frame: ISO-W (TYDEX W-axis), SI units, radians.
"""

from __future__ import annotations

from typing import Any, Mapping

import numpy as np

from ...symbolic.namespaces import NUMPY
from . import steady_state as ss
from . import vertical as vt

#: outputs in the order ``tire eval`` prints them, with their units
OUTPUTS = {
    "fx": "N", "fy": "N", "mx": "N·m", "my": "N·m", "mz": "N·m",
    "trail": "m", "residual_moment": "N·m", "loaded_radius": "m", "effective_radius": "m",
    "deflection": "m", "vertical_stiffness": "N/m", "contact_length": "m", "contact_width": "m",
    "kxk": "N", "kya": "N/rad", "sigma_x": "m", "sigma_y": "m", "mu_x": "-", "mu_y": "-", "omega": "rad/s",
}


def _limit(c: Mapping[str, float], key: str, default: float) -> float:
    return float(c.get(key, default))


def condition(c: Mapping[str, float], modes: ss.Modes, *, fz, kappa, alpha, gamma, phit, vx, p, omega):
    """The inputs as the model sees them: ``(Inputs, free, omega)``, ``free`` the inputs before any limit."""
    fz = np.maximum(fz, 0.0)
    free = {"fz": fz, "kappa": kappa, "alpha": alpha, "gamma": gamma, "phit": phit, "vx": vx, "p": p}
    reduction = None
    fz_low = fz
    if modes.limit_checks:
        vxlow = c["VXLOW"]
        phit = phit * np.cos(alpha)  # TNO: the turn slip projected on the wheel plane
        low = np.abs(vx) <= vxlow
        reduction = np.where(low, 1 - 0.5 * (1 + np.cos(np.pi * vx / vxlow)), 1.0)  # smooth fade of the shifts
        linear = np.where(low, np.abs(vx / vxlow), 1.0)
        phit = phit * linear
        phit = np.where(vx < 0, -phit, phit)
        speed_sum = np.abs(vx) + np.abs(np.tan(alpha) * vx)
        kappa = kappa * linear
        alpha = np.where(speed_sum < vxlow, alpha * speed_sum / vxlow, alpha)
        alpha = np.clip(alpha, _limit(c, "ALPMIN", -np.inf), _limit(c, "ALPMAX", np.inf))
        gamma = np.clip(gamma, _limit(c, "CAMMIN", -np.inf), _limit(c, "CAMMAX", np.inf))
        fz = np.minimum(fz, _limit(c, "FZMAX", np.inf))
        fz_low = np.where(fz > 0, np.maximum(fz, _limit(c, "FZMIN", 0.0)), 0.0)
        p = np.clip(p, _limit(c, "PRESMIN", -np.inf), _limit(c, "PRESMAX", np.inf))
        kappa = np.clip(kappa, _limit(c, "KPUMIN", -np.inf), _limit(c, "KPUMAX", np.inf))
    if omega is None:  # the spin of a wheel at this slip: Ω = (1 + κ) V_x / R_e(Ω), with the inputs before limits
        omega, _ = vt.wheel_speed(c, free["fz"], free["kappa"], free["vx"], (p - c["NOMPRES"]) / c["NOMPRES"])
    phi = 0.0 * fz
    if modes.turn_slip:
        fz0p = c["LFZO"] * c["FNOMIN"]
        eps_g = c["PECP1"] * (1 + c["PECP2"] * (fz - fz0p) / fz0p)          # (4.90)
        vc = np.sqrt(vx ** 2 + (np.tan(alpha) * np.abs(vx)) ** 2)
        vc = np.where(np.abs(vx) < c["VXLOW"], c["VXLOW"] * np.where(vx >= 0, 1.0, -1.0), vc)
        # spin φ = (ψ̇ − (1 − ε_γ) Ω sin γ)/V'_c with ψ̇ = −φ_t V'_c (4.75, 4.76), z up as in ISO-W
        phi = -phit - (1 - eps_g) * omega * np.sin(gamma) / vc
    fzmin = c["FZMIN"]
    fz_mx, fz_my = fz, free["fz"]
    if fzmin > 0:  # TNO: the overturning and rolling moments' load fades below FZMIN (MFeval)
        fz_mx = np.where(fz < fzmin, fz * (fz / fzmin) ** 2, fz)
        fz_my = np.where(fz_my < fzmin, fz_my * (fz_my / fzmin), fz_my)
    inputs = ss.Inputs(c, modes, NUMPY, fz=fz, kappa=kappa, alpha=alpha, gamma=gamma, vx=vx, p=p, phi=phi,
                       phit=phit, fz_low=fz_low, reduction=reduction, fz_mx=fz_mx, fz_my=fz_my)
    return inputs, free, omega


def evaluate(c: Mapping[str, float], modes: ss.Modes, *, fz: Any, kappa: Any = 0.0, alpha: Any = 0.0, gamma: Any = 0.0,
             phit: Any = 0.0, vx: Any = None, p: Any = None, omega: Any = None,
             compiled: bool | None = None) -> dict[str, np.ndarray]:
    """Every output of :data:`OUTPUTS` at the broadcast inputs (arrays of one shape).

    ``compiled``: the forces and moments by the generated numba kernel (:mod:`.kernel6`) or by the NumPy
    form of the same equations; default the kernel from 64 points on (below, its first compilation would
    cost more than it saves).
    """
    vx = c["LONGVL"] if vx is None else vx
    p = c["INFLPRES"] if p is None else p
    arrays = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in (fz, kappa, alpha, gamma, phit, vx, p)))
    fz, kappa, alpha, gamma, phit, vx, p = (np.array(a) for a in arrays)
    if omega is not None:
        omega = np.broadcast_to(np.asarray(omega, float), fz.shape) + np.finfo(float).eps
    i, free, omega = condition(c, modes, fz=fz, kappa=kappa, alpha=alpha, gamma=gamma, phit=phit, vx=vx, p=p,
                               omega=omega)
    if compiled is None:
        compiled = fz.size >= 64
    if compiled:
        from .kernel6 import points

        flat = {"kappa": i.kappa, "alpha": i.alpha, "gamma": i.gamma, "fz": i.fz, "p": i.p, "vx": i.vx,
                "phi": i.phi, "phit": i.phit, "fz_low": i.fz_low,
                "reduction": 1.0 if i.reduction is None else i.reduction, "fz_mx": i.fz_mx, "fz_my": i.fz_my}
        out = points(c["FITTYP"], modes, c, flat, fz.shape)
    else:
        with np.errstate(divide="ignore", invalid="ignore"):  # F_z = 0's 0/0 in the turn-slip chain, masked below
            out = ss.forces_and_moments(i, c, modes, NUMPY)
    out["my"] = ss.my_fade(out["my"], c, free["vx"], free["kappa"])
    loaded = i.fz > 0
    # no load, no contact: every force and moment is 0 (the turn-slip chain of M_z is 0/0 there, and the
    # free rolling wheel has no rolling resistance)
    for key in ("fx", "fy", "mx", "my", "mz", "trail", "residual_moment"):
        out[key] = np.where(loaded, out[key], 0.0)
    out["mu_x"] = np.where(loaded, out["mu_x"], 0.0)
    out["mu_y"] = np.where(loaded, np.abs(out["mu_y"]) if modes.limit_checks else out["mu_y"], 0.0)
    dpi = i.dpi
    out["effective_radius"] = vt.effective_radius(c, free["fz"], dpi, omega)
    out["omega"] = omega
    if c["FITTYP"] == 62.0:
        from .kernel6 import loaded_radius_62

        rl, rho, _ = loaded_radius_62(c, free["fz"], i.gamma, out["fx"], out["fy"], dpi, omega)
        fz_cz = i.fz
    else:
        rl, rho = vt.loaded_radius_61(c, i.fz_low, out["fx"], out["fy"], dpi, omega)
        fz_cz = i.fz_low
    rho = np.where(i.fz == 0, 1e-6, rho)
    out["loaded_radius"], out["deflection"], out["vertical_stiffness"] = rl, rho, fz_cz / rho
    a, b = vt.contact_patch(c, free["fz"], dpi)
    out["contact_length"], out["contact_width"] = 2 * a, 2 * b
    _, _, out["sigma_x"], out["sigma_y"] = vt.relaxation(c, i.fz, i.gamma, dpi, out["kxk"], out["kya"])
    return {k: np.broadcast_to(np.asarray(out[k], float), fz.shape) for k in OUTPUTS}
