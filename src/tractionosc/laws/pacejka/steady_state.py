"""Magic Formula 5.2, 6.1 and 6.2 steady state: forces, moments, pressure, camber and turn slip.

Equations: H. B. Pacejka, *Tire and Vehicle Dynamics*, 3rd ed. (Pacejka & Besselink), §4.3 and
Appendix 3, equations (4.E1)–(4.E78) and (4.75)–(4.106); where the book disagrees with the TNO
MF-Tyre/MF-Swift 6.1/6.2 equation manual, the manual's form is used, as MFeval (M. Furlan, BSD-3)
found against TNO's own solver. Each such place says so below ("TNO:"). Frame and signs: ISO-W
(TYDEX W-axis, z up), SI units, radians; κ = -V_sx/|V_x|, α = atan(V_sy/|V_x|), γ the inclination,
φ_t the turn slip (1/m) as MFeval's input (the path curvature with the ISO sign).

Written once over a math namespace ``xp`` (:data:`~tractionosc.symbolic.namespaces.NUMPY` or
``SYMPY``) for the forces and moments, so the symbolic model and the arrays are one definition. The
input conditioning that depends on the data (limit checks that clamp inputs, the low-speed model)
and the vertical model (loaded radius, contact patch), which needs a root solve, are NumPy only.

Where this model is right and a well-known implementation is not:
- turn slip on and φ_t → 0: the residual-torque shape factor ζ7 = (2/π) arccos(M_zφ90/|D_rφ|) is
  0/0 at φ_t = 0 in MFeval (NaN M_z); here the ratio is taken by its limit, which is finite;
- the MF 6.2 loaded radius is a bracketed root (regula falsi with bisection safeguard) to 1e-9 m,
  not a 20-step secant that may stop unconverged;
- turn slip: the residual torque's camber stiffness K_zγr0 (4.99) as the TNO manual writes it, not
  MFeval's ``QDZ8·QDZ9·dfz`` (:func:`kz_gamma_r0`);
- files are read with LF, CRLF or CR line ends (the reader, :mod:`.tir`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Mapping

import numpy as np

#: the small numbers of (4.E6a): keep B = K/(C D + ε), V_c + ε finite at zero load or speed
EPS = 1e-6

#: scaling factors: 1 when a file omits them
SCALING = ("LFZO LCX LMUX LEX LKX LHX LVX LGAX LCY LMUY LEY LKY LHY LVY LGAY LKYC LKZC LTR LRES LGAZ "
           "LXAL LYKA LVYKA LS LSGKP LSGAL LGYR LMX LMY LVMX LMP").split()
#: coefficients that default to something other than 0 when a file omits them (the MF-Tyre defaults)
DEFAULTS = {"PKY4": 2.0, "RCX1": 1.0, "RCY1": 1.0, "LONGVL": 16.7, "VXLOW": 1.0,
            "QDRP1": 1.0, "PHYP1": 1.0, "Q_RE0": 1.0}


class Coefficients(dict):
    """The coefficients of one tyre: a key the file and :data:`DEFAULTS` leave out reads 0 (the format's rule)."""

    def __missing__(self, key: str) -> float:
        return 0.0


@dataclass(frozen=True)
class Modes:
    """How the model is evaluated (the MFeval ``useMode`` digits, stated as words).

    ``combined``: combined-slip weighting G_xα, G_yκ (4.E50–4.E67) or pure slip; ``turn_slip``: the
    ζ factors of (4.77)–(4.106) from φ_t and camber spin, or all ζ = 1; ``limit_checks``: inputs
    clamped to the file's ranges, the low-speed model below VXLOW, curvature factors E ≤ 1;
    ``alpha_star``: α* = tan α sign V_x and γ* = sin γ (4.E3, 4.E4) instead of α and γ (TNO: off).
    """

    combined: bool = True
    turn_slip: bool = False
    limit_checks: bool = True
    alpha_star: bool = False


def coefficient_set(flat: Mapping[str, float], fittyp: int) -> Coefficients:
    """Every coefficient the model reads: the file's, then the defaults (scaling 1, the rest 0 but :data:`DEFAULTS`)."""
    c = Coefficients({k: 1.0 for k in SCALING})
    c.update(DEFAULTS)
    c.update({k: float(v) for k, v in flat.items()})
    c["FITTYP"] = float(fittyp)
    if "NOMPRES" not in c or not c["NOMPRES"] > 0:
        c["NOMPRES"] = c.get("INFLPRES", 0.0) or 1.0
    c.setdefault("INFLPRES", c["NOMPRES"])
    return c


def _sign1(x: Any, xp: Any) -> Any:
    """sign(x) with sign(0) = +1: the guard sign of the ε terms (4.E6a)."""
    if xp.name == "numpy":
        return np.where(x >= 0, 1.0, -1.0)
    import sympy as sp

    return sp.Piecewise((1.0, x >= 0), (-1.0, True))


def select(cond: Any, a: Any, b: Any, xp: Any) -> Any:
    """``a`` where ``cond`` holds, else ``b`` (NumPy ``where``, SymPy ``Piecewise``)."""
    if xp.name == "numpy":
        return np.where(cond, a, b)
    import sympy as sp

    return sp.Piecewise((a, cond), (b, True))


def _clip1(e: Any, i: "Inputs", modes: Modes, xp: Any) -> Any:
    """E ≤ 1 where the limit checks are on. With ``i.clip`` (the compiled kernels' input, 1 or 0) as
    e − clip·max(e − 1, 0), so one kernel serves both settings."""
    if i.clip is not None:
        return e - i.clip * xp.maximum(e - 1.0, 0.0)
    return xp.minimum(e, 1.0) if modes.limit_checks else e


def _mf(B: Any, C: Any, E: Any, x: Any, xp: Any) -> Any:
    """The Magic Formula's argument C·atan(Bx − E(Bx − atan Bx))."""
    bx = B * x
    return C * xp.atan(bx - E * (bx - xp.atan(bx)))


def _zeta(x: Any, xp: Any) -> Any:
    """cos(atan x) = 1/sqrt(1 + x²) (exact for every real x): the form of every turn-slip reduction factor ζ
    and of the combined-slip slope factors, without two transcendental calls."""
    return 1 / xp.sqrt(1 + x * x)


class Inputs:
    """The conditioned inputs: ``fz, kappa, alpha, gamma, vx, p, phi, phit`` and the quantities every part shares."""

    def __init__(self, c: Mapping[str, float], modes: Modes, xp: Any, *, fz, kappa, alpha, gamma, vx, p, phi,
                 phit, fz_low=None, reduction=None, fz_mx=None, fz_my=None, clip=None) -> None:
        self.fz, self.kappa, self.alpha, self.gamma, self.vx, self.p = fz, kappa, alpha, gamma, vx, p
        self.phi, self.phit = phi, phit
        self.fz_low = fz if fz_low is None else fz_low  # F_z raised to FZMIN for some moments (TNO)
        # TNO: below FZMIN the overturning and rolling moments' load falls as F_z (F_z/FZMIN)^2 and
        # F_z (F_z/FZMIN) (MFeval, against TNO's solver); :func:`.evaluate.condition` gives them
        self.fz_mx = fz if fz_mx is None else fz_mx
        self.fz_my = fz if fz_my is None else fz_my
        self.clip = clip  # None: E ≤ 1 as ``modes.limit_checks`` says; else 1 or 0 (the compiled kernels' input)
        self.reduction = reduction  # the low-speed factor of the shifts (None: none)
        self.fz0p = c["LFZO"] * c["FNOMIN"]                      # (4.E1)
        self.dfz = (fz - self.fz0p) / self.fz0p                   # (4.E2a)
        self.dpi = (p - c["NOMPRES"]) / c["NOMPRES"]              # (4.E2b)
        if modes.alpha_star:
            self.astar = xp.tan(alpha) * xp.sign(vx)              # (4.E3)
            self.gstar = xp.sin(gamma)                            # (4.E4)
        else:
            self.astar, self.gstar = alpha, gamma
        vsy = xp.tan(alpha) * xp.abs(vx)
        vc = xp.sqrt(vx * vx + vsy * vsy)
        self.cos_ap = vx / (vc + EPS)                             # cos α' (4.E6, 4.E6a): V_cx / V'_c

    def reduced(self, value: Any) -> Any:
        return value if self.reduction is None else value * self.reduction


# ---- pure slip -------------------------------------------------------------------------------------
def fx_pure(i: Inputs, c: Mapping[str, float], modes: Modes, xp: Any) -> tuple[Any, Any, Any]:
    """``(Fx0, μx, K_xκ)`` (4.E9–4.E18) with the pressure terms and the turn-slip factor ζ1 (4.105)."""
    fz, dfz, dpi = i.fz, i.dfz, i.dpi
    zeta1 = 1.0
    if modes.turn_slip:
        bxp = c["PDXP1"] * (1 + c["PDXP2"] * dfz) * _zeta(c["PDXP3"] * i.kappa, xp)   # (4.106)
        zeta1 = _zeta(bxp * c["UNLOADED_RADIUS"] * i.phi, xp)                             # (4.105)
    gx = i.gstar * c["LGAX"]
    Cx = c["PCX1"] * c["LCX"]                                                             # (4.E11)
    mux = ((c["PDX1"] + c["PDX2"] * dfz) * (1 + c["PPX3"] * dpi + c["PPX4"] * dpi ** 2)
           * (1 - c["PDX3"] * gx ** 2) * c["LMUX"])                                      # (4.E13)
    Dx = mux * fz * zeta1                                                                 # (4.E12)
    Kxk = (fz * (c["PKX1"] + c["PKX2"] * dfz) * xp.exp(c["PKX3"] * dfz)
           * (1 + c["PPX1"] * dpi + c["PPX2"] * dpi ** 2) * c["LKX"])                   # (4.E15)
    Bx = Kxk / (Cx * Dx + EPS * _sign1(Dx, xp))                                           # (4.E16)
    SHx = i.reduced((c["PHX1"] + c["PHX2"] * dfz) * c["LHX"])                             # (4.E17)
    SVx = i.reduced(fz * (c["PVX1"] + c["PVX2"] * dfz) * c["LVX"] * c["LMUX"] * zeta1)    # (4.E18), λ'μx = λμx (A_μ = 1)
    kx = i.kappa + SHx                                                                    # (4.E10)
    Ex = (c["PEX1"] + c["PEX2"] * dfz + c["PEX3"] * dfz ** 2) * (1 - c["PEX4"] * xp.sign(kx)) * c["LEX"]  # (4.E14)
    fx0 = Dx * xp.sin(_mf(Bx, Cx, Ex, kx, xp)) + SVx                                      # (4.E9)
    return fx0, mux, Kxk


@dataclass
class Lateral:
    fy0: Any
    muy: Any
    kya: Any
    shy: Any
    svy: Any
    by: Any
    cy: Any
    zeta2: Any


def fy_pure(i: Inputs, c: Mapping[str, float], modes: Modes, xp: Any, *, gamma_zero: bool = False) -> Lateral:
    """Fy0 and its parts (4.E19–4.E30), pressure terms, turn-slip factors ζ0, ζ2, ζ3, ζ4 (4.77–4.90).

    ``gamma_zero``: evaluated at γ* = 0 (the aligning torque's Fy0 at zero camber, (4.E32), (4.E74)).
    """
    fz, dfz, dpi = i.fz, i.dfz, i.dpi
    R0 = c["UNLOADED_RADIUS"]
    g = 0 * i.gstar if gamma_zero else i.gstar
    gy = g * c["LGAY"]
    mf52 = c["FITTYP"] in (6.0, 21.0)
    zeta2 = zeta3 = 1.0
    if modes.turn_slip:
        phi = i.phi
        zeta3 = _zeta(c["PKYP1"] * R0 ** 2 * phi ** 2, xp)                                          # (4.79)
        byp = c["PDYP1"] * (1 + c["PDYP2"] * dfz) * _zeta(c["PDYP3"] * xp.tan(i.alpha), xp)   # (4.78)
        zeta2 = _zeta(byp * (R0 * xp.abs(phi) + c["PDYP4"] * xp.sqrt(R0 * xp.abs(phi))), xp)          # (4.77)

    def kya_at(gg):
        return (c["PKY1"] * i.fz0p * (1 + c["PPY1"] * dpi) * (1 - c["PKY3"] * xp.abs(gg))
                * xp.sin(c["PKY4"] * xp.atan((fz / i.fz0p) / ((c["PKY2"] + c["PKY5"] * gg ** 2) * (1 + c["PPY2"] * dpi))))
                * zeta3 * c["LKY"])                                                                   # (4.E25)

    kya = kya_at(gy)
    svyg = fz * (c["PVY3"] + c["PVY4"] * dfz) * gy * c["LKYC"] * c["LMUY"] * zeta2                  # (4.E28)
    if mf52:
        kya0_52 = c["PKY1"] * i.fz0p * xp.sin(c["PKY4"] * xp.atan(fz / (c["PKY2"] * i.fz0p))) * c["LKYC"]
        kyg0 = (c["PHY3"] * kya0_52 + fz * (c["PVY3"] + c["PVY4"] * dfz)) * c["LKYC"]                # MF 5.2 manual
    else:
        kyg0 = fz * (c["PKY6"] + c["PKY7"] * dfz) * (1 + c["PPY5"] * dpi) * c["LKYC"]               # (4.E30)
    zeta0, zeta4 = 1.0, 1.0
    if modes.turn_slip:
        eps_g = c["PECP1"] * (1 + c["PECP2"] * dfz)                                                  # (4.90)
        kya0 = kya_at(0 * gy)  # K_yα at zero camber (TNO, as CarMaker's manual defines it)
        kyap = kya + EPS * _sign1(kya, xp)                                                           # (4.E39)
        kya0p = kya0 + EPS * _sign1(kya0, xp)
        chyp = c["PHYP1"]                                                                            # (4.85)
        dhyp = (c["PHYP2"] + c["PHYP3"] * dfz) * xp.sign(i.vx)                                       # (4.86)
        ehyp = _clip1(c["PHYP4"], i, modes, xp)                                            # (4.87)
        bhyp = (kyg0 / (1 - eps_g)) / (chyp * dhyp * kya0p)                                          # (4.88), (4.89)
        shyp = dhyp * xp.sin(_mf(bhyp, chyp, ehyp, R0 * i.phi, xp)) * xp.sign(i.vx)                  # (4.80)
        zeta0 = 0.0                                                                                  # (4.83)
        zeta4 = 1 + shyp - svyg / kyap                                                               # (4.84)
    if mf52:
        shy = (c["PHY1"] + c["PHY2"] * dfz) * c["LHY"] + c["PHY3"] * gy * c["LKYC"]                  # MF 5.2 manual
    else:
        shy = ((c["PHY1"] + c["PHY2"] * dfz) * c["LHY"]
               + (kyg0 * gy - svyg) / (kya + EPS * _sign1(kya, xp)) * zeta0 + zeta4 - 1)             # (4.E27)
    svy = fz * (c["PVY1"] + c["PVY2"] * dfz) * c["LVY"] * c["LMUY"] * zeta2 + svyg                   # (4.E29)
    shy, svy = i.reduced(shy), i.reduced(svy)
    ay = i.astar + shy                                                                               # (4.E20)
    Cy = c["PCY1"] * c["LCY"]                                                                        # (4.E21)
    muy = ((c["PDY1"] + c["PDY2"] * dfz) * (1 + c["PPY3"] * dpi + c["PPY4"] * dpi ** 2)
           * (1 - c["PDY3"] * gy ** 2) * c["LMUY"])                                                 # (4.E23)
    Dy = muy * fz * zeta2                                                                            # (4.E22)
    Ey = ((c["PEY1"] + c["PEY2"] * dfz) * (1 + c["PEY5"] * gy ** 2 - (c["PEY3"] + c["PEY4"] * gy) * _sign1(ay, xp))
          * c["LEY"])                                                                                # (4.E24)
    Ey = _clip1(Ey, i, modes, xp)
    By = kya / (Cy * Dy + EPS * _sign1(Dy, xp))                                                      # (4.E26)
    fy0 = Dy * xp.sin(_mf(By, Cy, Ey, ay, xp)) + svy                                                 # (4.E19)
    if modes.alpha_star:
        fy0 = select(i.vx < 0, -fy0, fy0, xp)
    return Lateral(fy0, muy, kya, shy, svy, By, Cy, zeta2)


# ---- combined slip ---------------------------------------------------------------------------------
def gxa(i: Inputs, c: Mapping[str, float], xp: Any) -> Any:
    """G_xα (4.E51–4.E57); E_xα as the file gives it (TNO does not clip it)."""
    cxa = c["RCX1"]                                                                        # (4.E55)
    exa = c["REX1"] + c["REX2"] * i.dfz                                                    # (4.E56)
    shxa = c["RHX1"]                                                                       # (4.E57)
    bxa = (c["RBX1"] + c["RBX3"] * i.gstar ** 2) * _zeta(c["RBX2"] * i.kappa, xp) * c["LXAL"]  # (4.E54)
    return xp.cos(_mf(bxa, cxa, exa, i.astar + shxa, xp)) / xp.cos(_mf(bxa, cxa, exa, shxa, xp))      # (4.E51–53)


def gyk(i: Inputs, c: Mapping[str, float], modes: Modes, xp: Any, muy: Any, zeta2: Any) -> tuple[Any, Any]:
    """``(G_yκ, S_Vyκ)`` (4.E59–4.E67)."""
    dfz = i.dfz
    gy = i.gstar * c["LGAY"]
    dvyk = (muy * i.fz * (c["RVY1"] + c["RVY2"] * dfz + c["RVY3"] * gy)
            * _zeta(c["RVY4"] * i.astar, xp) * zeta2)                                  # (4.E67)
    svyk = i.reduced(dvyk * xp.sin(c["RVY5"] * xp.atan(c["RVY6"] * i.kappa)) * c["LVYKA"])   # (4.E66)
    shyk = c["RHY1"] + c["RHY2"] * dfz                                                       # (4.E65)
    eyk = _clip1(c["REY1"] + c["REY2"] * dfz, i, modes, xp)                        # (4.E64)
    cyk = c["RCY1"]                                                                          # (4.E63)
    byk = (c["RBY1"] + c["RBY4"] * i.gstar ** 2) * _zeta(c["RBY2"] * (i.astar - c["RBY3"]), xp) * c["LYKA"]  # (4.E62)
    g = xp.cos(_mf(byk, cyk, eyk, i.kappa + shyk, xp)) / xp.cos(_mf(byk, cyk, eyk, shyk, xp))  # (4.E59–61)
    return g, svyk


# ---- moments ---------------------------------------------------------------------------------------
def mx(i: Inputs, c: Mapping[str, float], fy: Any, xp: Any) -> Any:
    """Overturning couple M_x (4.E69) in the TNO manual's form with QSX12–QSX14 and the pressure factor PPMX1."""
    R0, fz0 = c["UNLOADED_RADIUS"], c["FNOMIN"]
    fz = i.fz_mx
    g = i.gamma
    return (R0 * fz * c["LMX"] * (c["QSX1"] * c["LVMX"] - c["QSX2"] * g * (1 + c["PPMX1"] * i.dpi) + c["QSX3"] * fy / fz0
                                  + c["QSX4"] * xp.cos(c["QSX5"] * xp.atan((c["QSX6"] * fz / fz0) ** 2))
                                  * xp.sin(c["QSX7"] * g + c["QSX8"] * xp.atan(c["QSX9"] * fy / fz0))
                                  + c["QSX10"] * xp.atan(c["QSX11"] * fz / fz0) * g)
            + R0 * c["LMX"] * (fy * (c["QSX13"] + c["QSX14"] * xp.abs(g)) - fz * c["QSX12"] * g * xp.abs(g)))


def my(i: Inputs, c: Mapping[str, float], fx: Any, xp: Any) -> Any:
    """Rolling-resistance moment M_y, negative when rolling forward (ISO), before the low-speed fade.

    MF 6.x: the paper's (A48) form, ``-R0 F_z0 λ_My (QSY1 + QSY2 Fx/Fz0 + QSY3|Vx/V0| + QSY4 (Vx/V0)⁴
    + (QSY5 + QSY6 Fz/Fz0) γ²) (Fz/Fz0)^QSY7 (p/p0)^QSY8`` (the book's (4.E70) has the opposite sign in
    ISO and F_z in front; TNO agrees with (A48)); MF 5.2: the MF-Tyre manual's form. With the input
    (unclamped) load; backward running changes the sign. :func:`my_fade` adds TNO's fade near zero
    wheel speed.
    """
    R0, fz0, v0, vx = c["UNLOADED_RADIUS"], c["FNOMIN"], c["LONGVL"], i.vx
    fz = i.fz_my
    base = (c["QSY1"] + c["QSY2"] * fx / fz0 + c["QSY3"] * xp.abs(vx / v0) + c["QSY4"] * (vx / v0) ** 4)
    if c["FITTYP"] in (6.0, 21.0):
        m = -R0 * fz * c["LMY"] * base
    else:
        m = (-R0 * fz0 * c["LMY"] * (base + (c["QSY5"] + c["QSY6"] * fz / fz0) * i.gamma ** 2)
             * ((fz / fz0) ** c["QSY7"] * (i.p / c["NOMPRES"]) ** c["QSY8"]))
    return select(vx < 0, -m, m, xp)


def my_fade(m: np.ndarray, c: Mapping[str, float], vx: np.ndarray, kappa: np.ndarray) -> np.ndarray:
    """TNO's low-speed M_y: near zero wheel speed (1 + κ)|V_x| < VXLOW the moment fades as
    sin(π/2 · (1 + κ)|V_x|/VXLOW) and changes sign with the wheel's spin; zero at V_x = 0 (MFeval)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        high = c["VXLOW"] / np.abs(vx) - 1
        low = -1 - c["VXLOW"] - high
        fade = (kappa >= low) & (kappa <= high)
        m = np.where(fade, m * np.sin((np.pi / 2) * (kappa + 1) / (high + 1)), m)
    m = np.where(kappa < low, -m, m)
    return np.where(vx == 0, 0.0, m)


def kz_gamma_r0(fz: Any, dfz: Any, gamma: Any, c: Mapping[str, float], xp: Any) -> Any:
    """K_zγr0, the camber stiffness of the residual torque that the spin's D_rφ is shaped by (4.98, 4.99).

    F_z R0 (QDZ8 + QDZ9 dfz + (QDZ10 + QDZ11 dfz)|γ|) λ_Kzγ: the camber factor of D_r (4.E47) divided by γ,
    the TNO manual's form. MFeval writes ``QDZ8.*QDZ9.*dfz + (QDZ10 + QDZ11.*dfz.*abs(gamma))`` — a product
    where the sum belongs and |γ| on the wrong factor, so that a tyre without QDZ9 has no camber
    stiffness there; its turn-slip M_z differs from this one by that term alone (tests/test_mf6_reference.py
    shows the rest of the chain equal to MFeval's when its form is put in).
    """
    return fz * c["UNLOADED_RADIUS"] * (c["QDZ8"] + c["QDZ9"] * dfz + (c["QDZ10"] + c["QDZ11"] * dfz) * xp.abs(gamma)) * c["LKZC"]


@dataclass
class Aligning:
    mz: Any
    trail: Any
    mzr: Any


def mz(i: Inputs, c: Mapping[str, float], modes: Modes, xp: Any, *, lat: Lateral, fx: Any, fy: Any, kxk: Any,
       svyk: Any) -> Aligning:
    """Aligning moment M_z = -t F'_y + M_zr + s F_x (4.E31–4.E49, 4.E71–4.E78), pneumatic trail t, residual M_zr.

    TNO forms (MFeval's findings against TNO's solver): D_t (A60) with QDZ3·γ (not |γ|), B_t (A58) with
    QBZ4·γ + QBZ5·|γ|, α_eq (A54, A55) in tan form, s (A56) with F_z0 unscaled, t multiplied by λ_Fz0;
    MF 5.2: M_z = -t (F_y - S_Vyκ) + M_zr + s F_x. Turn slip: ζ5–ζ8 (4.91–4.103); ζ7 by its limit at φ_t = 0.
    """
    R0 = c["UNLOADED_RADIUS"]
    dfz, dpi, g, gs = i.dfz, i.dpi, i.gamma, i.gstar
    fzm = i.fz_low
    kya = lat.kya
    kyap = kya + EPS * _sign1(kya, xp)                                                          # (4.E39)
    sht = c["QHZ1"] + c["QHZ2"] * dfz + (c["QHZ3"] + c["QHZ4"] * dfz) * gs                      # (4.E35)
    ar = i.astar + lat.shy + lat.svy / kyap                                                     # (4.E37, 4.E38)
    at = i.astar + sht                                                                          # (4.E34)
    zeta0 = zeta5 = zeta6 = zeta7 = zeta8 = 1.0
    zeta2 = lat.zeta2
    if modes.turn_slip:
        phi, phit = i.phi, i.phit
        zeta5 = _zeta(c["QDTP1"] * R0 * phi, xp)                                                # (4.91)
        zeta0 = 0.0
        zeta6 = _zeta(c["QBRP1"] * R0 * phi, xp)                                                # (4.102)
        eps_g = c["PECP1"] * (1 + c["PECP2"] * dfz)                                             # (4.90)
        mzp_inf = c["QCRP1"] * xp.abs(lat.muy) * R0 * fzm * xp.sqrt(fzm / i.fz0p) * c["LMP"]    # (4.95)
        mzp_inf = select(mzp_inf < 0, 1e-6, mzp_inf, xp)  # > 0 (TNO)
        cdrp = c["QDRP1"]                                                                       # (4.96)
        ddrp = mzp_inf / xp.sin(0.5 * xp.pi * cdrp)                                             # (4.94)
        kzgr0 = kz_gamma_r0(fzm, dfz, g, c, xp)                                                 # (4.99)
        bdrp = kzgr0 / (cdrp * ddrp * (1 - eps_g))                                              # (4.98)
        drp = ddrp * xp.sin(cdrp * xp.atan(bdrp * R0 * phit))                                   # (4.93)
        g_yk, _ = gyk(i, c, modes, xp, lat.muy, zeta2)
        q = c["QCRP2"] * R0
        mzp90 = mzp_inf * (2 / xp.pi) * xp.atan(q * xp.abs(phit)) * g_yk                        # (4.103)
        # ζ7 = (2/π) acos(M_zφ90/|D_rφ|) (4.102): both vanish as φ_t → 0, their ratio tends to
        # (2/π) q M_zφ∞ G_yκ / |D_Drφ C_Drφ B_Drφ R0|, the value used where |φ_t| R0 is below 1e-12;
        # acos of a ratio beyond ±1 is taken as its real part (as TNO and MFeval do): acos of the clipped ratio
        limit = mzp_inf * (2 / xp.pi) * q * g_yk / xp.abs(ddrp * cdrp * bdrp * R0)
        if xp.name == "numpy":
            with np.errstate(divide="ignore", invalid="ignore"):
                ratio = np.where(np.abs(phit) * R0 < 1e-12, limit, mzp90 / np.abs(drp))
        else:
            ratio = select(xp.abs(phit) * R0 < 1e-12, limit, mzp90 / xp.abs(drp), xp)
        zeta7 = (2 / xp.pi) * xp.acos(xp.minimum(xp.maximum(ratio, -1.0), 1.0))
        zeta8 = 1 + drp
    # peak trail (A60) and the trail's shape (A58), (4.E41), (4.E44)
    dt = ((c["QDZ1"] + c["QDZ2"] * dfz) * (1 - c["PPZ1"] * dpi) * (1 + c["QDZ3"] * g + c["QDZ4"] * g ** 2)
          * fzm * (R0 / i.fz0p) * c["LTR"] * zeta5)
    bt = (c["QBZ1"] + c["QBZ2"] * dfz + c["QBZ3"] * dfz ** 2) * (1 + c["QBZ4"] * g + c["QBZ5"] * xp.abs(g)) * c["LKY"] / c["LMUY"]
    ct = c["QCZ1"]
    et = ((c["QEZ1"] + c["QEZ2"] * dfz + c["QEZ3"] * dfz ** 2)
          * (1 + (c["QEZ4"] + c["QEZ5"] * gs) * (2 / xp.pi) * xp.atan(bt * ct * at)))
    et = _clip1(et, i, modes, xp)
    dr = (fzm * R0 * ((c["QDZ6"] + c["QDZ7"] * dfz) * c["LRES"] * zeta2
                      + ((c["QDZ8"] + c["QDZ9"] * dfz) * (1 + c["PPZ2"] * dpi) + (c["QDZ10"] + c["QDZ11"] * dfz) * xp.abs(gs))
                      * gs * c["LKZC"] * zeta0)
          * c["LMUY"] * xp.sign(i.vx) * xp.cos(i.astar) + zeta8 - 1)                           # (4.E47)
    br = (c["QBZ9"] * c["LKY"] / c["LMUY"] + c["QBZ10"] * lat.by * lat.cy) * zeta6              # (4.E45)
    cr = zeta7                                                                                  # (4.E46)
    if modes.combined:
        ratio2 = (kxk / kyap) ** 2 * i.kappa ** 2
        ar_eq = xp.atan(xp.sqrt(xp.tan(ar) ** 2 + ratio2)) * xp.sign(ar)                        # (A54)
        at_eq = xp.atan(xp.sqrt(xp.tan(at) ** 2 + ratio2)) * xp.sign(at)                        # (A55)
    else:
        ar_eq, at_eq = ar, at
    s = R0 * (c["SSZ1"] + c["SSZ2"] * (fy / c["FNOMIN"]) + (c["SSZ3"] + c["SSZ4"] * dfz) * g) * c["LS"]  # (A56)
    mzr = i.reduced(dr * xp.cos(cr * xp.atan(br * ar_eq)) * (1.0 if modes.combined else i.cos_ap))  # (4.E75) / (4.E36)
    t = dt * xp.cos(_mf(bt, ct, et, at_eq, xp)) * i.cos_ap                                     # (4.E73) / (4.E33)
    t = i.reduced(t * c["LFZO"])                                                                # TNO: t·λ_Fz0
    if not modes.combined:
        fy0_g0 = fy_pure(i, c, Modes(False, False, modes.limit_checks, modes.alpha_star), xp, gamma_zero=True).fy0
        return Aligning(-t * fy0_g0 + mzr, t, mzr)                                              # (4.E31, 4.E32)
    if c["FITTYP"] in (6.0, 21.0):
        return Aligning(-t * (fy - svyk) + mzr + s * fx, t, mzr)                                # MF 5.2 manual
    lat0 = fy_pure(i, c, modes, xp, gamma_zero=True)
    g_yk0, _ = gyk(i, c, modes, xp, lat0.muy, 1.0)
    fy_prime = g_yk0 * lat0.fy0                                                                 # (4.E74)
    return Aligning(-t * fy_prime + mzr + s * fx, t, mzr)                                       # (4.E71, 4.E72)


# ---- the whole steady state (forces and moments) ---------------------------------------------------
def forces_and_moments(i: Inputs, c: Mapping[str, float], modes: Modes, xp: Any) -> dict[str, Any]:
    """``fx, fy, mx, my, mz, trail, residual_moment, mu_x, mu_y, kxk, kya`` at conditioned inputs ``i``
    (M_y before the low-speed fade of :func:`my_fade`)."""
    fx0, mux, kxk = fx_pure(i, c, modes, xp)
    lat = fy_pure(i, c, modes, xp)
    if modes.combined:
        fx = gxa(i, c, xp) * fx0                                                   # (4.E50)
        g_yk, svyk = gyk(i, c, modes, xp, lat.muy, lat.zeta2)
        fy = g_yk * lat.fy0 + svyk                                                 # (4.E58)
    else:
        fx, fy, svyk = fx0, lat.fy0, 0.0
    fx = select(i.vx < 0, -fx, fx, xp)  # backward running: the pure Fx0 changes sign (TNO)
    al = mz(i, c, modes, xp, lat=lat, fx=fx, fy=fy, kxk=kxk, svyk=svyk)
    return {"fx": fx, "fy": fy, "mx": mx(i, c, fy, xp), "my": my(i, c, fx, xp), "mz": al.mz, "trail": al.trail, "residual_moment": al.mzr,
            "mu_x": mux, "mu_y": lat.muy, "kxk": kxk, "kya": lat.kya}
