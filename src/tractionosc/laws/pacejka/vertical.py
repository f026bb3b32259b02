"""The Magic Formula's vertical side: rolling radii, loaded radius and deflection, contact patch, carcass stiffness.

Sources: Pacejka & Besselink 3rd ed., Appendix 3 (A3.2, A3.3); Besselink, Schmeitz & Pacejka, "An
improved Magic Formula/Swift tyre model that can handle inflation pressure changes", VSD 48 (2010),
equations (1)–(19) ("the paper"); the MF-Tyre/MF-Swift 6.2 equation manual for the loaded radius
with camber and lateral-force terms. NumPy only: the MF 6.2 loaded radius is the root of
``F_z(R_l) = F_z``, found here by a bracketed regula falsi with a bisection safeguard, which always
converges (the function is monotone in the deflection); MFeval's 20-step secant can stop short.
"""

from __future__ import annotations

from typing import Any, Mapping

import numpy as np

from ...symbolic.namespaces import NUMPY
from . import steady_state as ss


def free_radius(c: Mapping[str, float], omega: Any) -> Any:
    """R_Ω = R0 (Q_RE0 + Q_V1 (Ω R0 / V0)²): the free radius grown by the centrifugal force (paper (1))."""
    R0 = c["UNLOADED_RADIUS"]
    return R0 * (c["Q_RE0"] + c["Q_V1"] * (omega * R0 / c["LONGVL"]) ** 2)


def vertical_stiffness(c: Mapping[str, float], dpi: Any) -> Any:
    """C_z = C_z0 (1 + PFZ1 dp_i) (paper (5))."""
    return c["VERTICAL_STIFFNESS"] * (1 + c["PFZ1"] * dpi)


def effective_radius(c: Mapping[str, float], fz: Any, dpi: Any, omega: Any) -> Any:
    """R_e = R_Ω − (F_z0/C_z)(D_reff atan(B_reff F_z/F_z0) + F_reff F_z/F_z0) (paper (7))."""
    fz0 = c["FNOMIN"]
    return free_radius(c, omega) - (fz0 / vertical_stiffness(c, dpi)) * (
        c["DREFF"] * np.arctan(c["BREFF"] * fz / fz0) + c["FREFF"] * fz / fz0)


def wheel_speed(c: Mapping[str, float], fz: Any, kappa: Any, vx: Any, dpi: Any, *, tol: float = 1e-12) -> tuple[Any, Any]:
    """``(Ω, R_e)`` of a wheel with slip κ at speed V_x: the fixed point of Ω = (1 + κ) V_x / R_e(Ω) (book (2.5))."""
    re = np.full(np.broadcast(fz, kappa, vx).shape, 0.965 * c["UNLOADED_RADIUS"])
    omega = np.zeros_like(re)
    for _ in range(100):
        omega = (kappa + 1) * vx / re
        new = effective_radius(c, fz, dpi, omega)
        done = np.all(np.abs(new - re) <= tol)
        re = new
        if done:
            break
    return omega, re


def _q_fz1(c: Mapping[str, float]) -> float:
    """Q_FZ1 from C_z0 = F_z0/R0 · sqrt(Q_FZ1² + 4 Q_FZ2) (paper (4)), as the files do not carry it."""
    R0, fz0 = c["UNLOADED_RADIUS"], c["FNOMIN"]
    return float(np.sqrt((c["VERTICAL_STIFFNESS"] * R0 / fz0) ** 2 - 4 * c["Q_FZ2"]))


def loaded_radius_61(c: Mapping[str, float], fz: Any, fx: Any, fy: Any, dpi: Any, omega: Any) -> tuple[Any, Any]:
    """``(R_l, ρ_z)`` of MF 5.2 / 6.1: the deflection of (A3.3) solved in closed form (a quadratic in ρ/R0)."""
    R0, fz0 = c["UNLOADED_RADIUS"], c["FNOMIN"]
    outside = (1 + c["Q_V2"] * (R0 / c["LONGVL"]) * np.abs(omega) - (c["Q_FCX"] * fx / fz0) ** 2
               - (c["Q_FCY"] * fy / fz0) ** 2) * (1 + c["PFZ1"] * dpi) * fz0
    a, b = c["Q_FZ2"], _q_fz1(c)
    rhs = fz / outside
    x = (-b + np.sqrt(b * b + 4 * a * rhs)) / (2 * a) if a != 0 else rhs / b
    rho = np.maximum(x * R0, 0.0)
    return np.maximum(free_radius(c, omega) - rho, 0.0), rho


def fz_62(c: Mapping[str, float], rl: Any, gamma: Any, fx: Any, fy: Any, dpi: Any, omega: Any,
          xp: Any = NUMPY) -> tuple[Any, Any]:
    """``(F_z, ρ_z)`` of MF 6.2 at loaded radius R_l: deflection with the camber terms, stiffened by speed,
    softened by F_x and by F_y less its camber-induced asymmetric part (MF-Tyre/MF-Swift 6.2 manual).

    The camber deflection's ((Q_CAM1 R_l + Q_CAM2 R_l²) γ)² / ((Q_CAM1 R_Ω + Q_CAM2 R_Ω²) γ)² is written with γ
    cancelled (it is 0/0 at γ = 0 as the manual writes it; the term is then 0 through |tan γ|).
    """
    R0, fz0 = c["UNLOADED_RADIUS"], c["FNOMIN"]
    r_om = R0 * (c["Q_RE0"] + c["Q_V1"] * (omega * R0 / c["LONGVL"]) ** 2)
    sfyg = (c["Q_FYS1"] + c["Q_FYS2"] * (rl / r_om) + c["Q_FYS3"] * (rl / r_om) ** 2) * gamma
    rho_fr = xp.maximum(r_om - rl, 0.0)
    rtw = (1.075 - 0.5 * c["ASPECT_RATIO"]) * c["WIDTH"]  # reference tread width
    k0 = c["Q_CAM1"] * r_om + c["Q_CAM2"] * r_om ** 2
    ratio = ss.select(k0 == 0, 0.0, (c["Q_CAM1"] * rl + c["Q_CAM2"] * rl ** 2) / (k0 + ss.select(k0 == 0, 1.0, 0.0, xp)), xp)
    rho_g = ratio ** 2 * (rtw / 8) * xp.abs(xp.tan(gamma)) - c["Q_CAM3"] * rho_fr * xp.abs(gamma)
    rho = xp.maximum(rho_fr + rho_g, 1e-12)
    fcorr = (1 + c["Q_V2"] * (R0 / c["LONGVL"]) * xp.abs(omega) - (c["Q_FCX"] * fx / fz0) ** 2
             - ((rho / R0) ** c["Q_FCY2"] * (c["Q_FCY"] * (fy - sfyg) / fz0)) ** 2) * (1 + c["PFZ1"] * dpi)
    q_fz1 = xp.sqrt((c["VERTICAL_STIFFNESS"] * R0 / fz0) ** 2 - 4 * c["Q_FZ2"])  # paper (4)
    return fcorr * (q_fz1 * rho / R0 + c["Q_FZ2"] * (rho / R0) ** 2) * fz0, rho


def contact_patch(c: Mapping[str, float], fz: Any, dpi: Any) -> tuple[Any, Any]:
    """Half length ``a`` and half width ``b`` of the contact patch (paper (9), (10); MF 5.2 manual for FITTYP 6/21).

    The load is capped where the rim would bottom (R0 − F_z/C_z below RIM_RADIUS + BOTTOM_OFFST), as TNO does.
    """
    R0, fz0, w = c["UNLOADED_RADIUS"], c["FNOMIN"], c.get("WIDTH", 0.0)
    ncz = vertical_stiffness(c, dpi)
    if c.get("RIM_RADIUS", 0.0) > 0:
        cap = (R0 - c["RIM_RADIUS"] - c.get("BOTTOM_OFFST", 0.0)) * ncz
        fz = np.where(R0 - fz / ncz < c["RIM_RADIUS"] + c.get("BOTTOM_OFFST", 0.0), cap, fz)
    if c["FITTYP"] in (6.0, 21.0):
        qa1, qa2 = c.get("Q_A1", 0.0), c.get("Q_A2", 0.0)
        if qa1 == 0 and qa2 == 0:  # TNO's defaults from the carcass's stiffness (MF 5.2 manual)
            y = np.log10(R0 * c["VERTICAL_STIFFNESS"] / fz0)
            qa1 = -0.0388 * y ** 3 + 0.2509 * y ** 2 - 0.6283 * y + 0.6279
            qa2 = 1.693 * qa1 ** 2
        a = R0 * (qa2 * fz / fz0 + qa1 * np.sqrt(fz / fz0))
        return a, np.full(np.shape(a), w / 2)
    x = fz / (ncz * R0)
    return R0 * (c["Q_RA2"] * x + c["Q_RA1"] * np.sqrt(x)), w * (c["Q_RB2"] * x + c["Q_RB1"] * np.cbrt(x))


#: the coefficients of :func:`carcass_stiffness` (MF 6.x files carry them; 0 where a file leaves them out)
CARCASS_KEYS = ("LONGITUDINAL_STIFFNESS", "LATERAL_STIFFNESS", "PCFX1", "PCFX2", "PCFX3", "PCFY1", "PCFY2", "PCFY3")


def carcass_stiffness(c: Mapping[str, float], fz: Any, dpi: Any) -> tuple[Any, Any]:
    """``(C_x, C_y)``: the carcass's longitudinal and lateral stiffness at load ``fz`` and pressure increment
    ``dpi`` (paper (17), (18)); arithmetic only, so it serves arrays and SymPy symbols alike."""
    fz0p = c["LFZO"] * c["FNOMIN"]
    dfz = (fz - fz0p) / fz0p
    cx = c.get("LONGITUDINAL_STIFFNESS", 0.0) * (1 + c["PCFX1"] * dfz + c["PCFX2"] * dfz ** 2) * (1 + c["PCFX3"] * dpi)
    cy = c.get("LATERAL_STIFFNESS", 0.0) * (1 + c["PCFY1"] * dfz + c["PCFY2"] * dfz ** 2) * (1 + c["PCFY3"] * dpi)
    return cx, cy


def relaxation(c: Mapping[str, float], fz: Any, gamma: Any, dpi: Any, kxk: Any, kya: Any) -> tuple[Any, Any, Any, Any]:
    """``(C_x, C_y, σ_x, σ_y)``: carcass stiffnesses (paper (17), (18)) and relaxation lengths σ = K/C (paper (19));
    MF 5.2: σ_κ and σ_α of the PTX/PTY coefficients (MF-Tyre 5.2 manual)."""
    fz0p = c["LFZO"] * c["FNOMIN"]
    dfz = (fz - fz0p) / fz0p
    cx, cy = carcass_stiffness(c, fz, dpi)
    R0 = c["UNLOADED_RADIUS"]
    if c["FITTYP"] in (6.0, 21.0):
        sx = (c["PTX1"] + c["PTX2"] * dfz) * np.exp(-c["PTX3"] * dfz) * c["LSGKP"] * R0 * fz / c["FNOMIN"]
        with np.errstate(divide="ignore", invalid="ignore"):
            sy = np.where(c["PTY2"] != 0, c["PTY1"] * np.sin(2 * np.arctan(fz / (c["PTY2"] * fz0p)))
                          * (1 - c["PKY3"] * np.abs(gamma)) * R0 * c["LFZO"] * c["LSGAL"], 0.0)
        return cx, cy, sx, sy
    with np.errstate(divide="ignore", invalid="ignore"):
        return cx, cy, np.abs(kxk / cx), np.abs(kya / cy)
