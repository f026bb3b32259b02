"""Magic Formula 5.2 / PAC2002 steady-state force equations, written once over a math namespace.

Source: H. B. Pacejka, *Tire and Vehicle Dynamics*, 2nd ed., Elsevier 2006, §4.3.2, equations
(4.E1)–(4.E67) in the PAC2002 form of the MSC Adams/Tire documentation (turn slip off, no inflation
pressure terms, ``λ*μ = λμ``). Conventions: ISO/TYDEX W-axis, the file's own sign convention (a
negative PKY1 gives Fy < 0 for α > 0), κ the ISO longitudinal slip, α and γ in rad, Fz in N.
``γ_x = γ·LGAX``, ``γ_y = γ·LGAY``. The curvature factors obey ``E <= 1`` as the book requires.
Every function takes the coefficient mapping ``c`` (from :func:`coefficient_set`) and a namespace
``xp`` (:data:`~tractionosc.symbolic.namespaces.NUMPY` or ``SYMPY``).
"""

from __future__ import annotations

from typing import Any, Mapping

EPS = 1e-6  # guard of B = K/(C D + EPS) for Fz -> 0; below 1e-10 relative at any real load

SCALING = ("LFZO LCX LMUX LEX LKX LHX LVX LGAX LCY LMUY LEY LKY LHY LVY LGAY LKG LTR LRES LGAZ LXAL "
           "LYKA LVYKA LS LSGKP LSGAL LGYR LMX LMY LVMX").split()
COEFFICIENTS = ("PCX1 PDX1 PDX2 PDX3 PEX1 PEX2 PEX3 PEX4 PKX1 PKX2 PKX3 PHX1 PHX2 PVX1 PVX2 "
                "RBX1 RBX2 RCX1 RHX1 REX1 REX2 PTX1 PTX2 PTX3 "
                "PCY1 PDY1 PDY2 PDY3 PEY1 PEY2 PEY3 PEY4 PKY1 PKY2 PKY3 PHY1 PHY2 PHY3 PVY1 PVY2 PVY3 PVY4 "
                "RBY1 RBY2 RBY3 RCY1 RHY1 RHY2 RVY1 RVY2 RVY3 RVY4 RVY5 RVY6 REY1 REY2 PTY1 PTY2 "
                "FNOMIN UNLOADED_RADIUS").split()


def coefficient_set(flat: Mapping[str, float], *, mu_road: float | None = None) -> dict[str, float]:
    """The coefficients the formulas read: missing scaling factors are 1, other coefficients 0.

    ``mu_road`` (optional) is the road's peak friction coefficient at the nominal load: LMUX and
    LMUY are rescaled so that the peak coefficients ``|PDX1·LMUX|`` and ``|PDY1·LMUY|`` (nominal
    load, zero camber) become ``mu_road``, i.e. ``LMUX ← LMUX·μ_road/|PDX1·LMUX|``. All other factors
    stay as in the file. (Some MF 5.0 W-axis files carry a negative PDY1; the sign is kept.)
    """
    c = {k: 1.0 for k in SCALING}
    c.update({k: 0.0 for k in COEFFICIENTS})
    c["RCX1"] = 1.0 if "RCX1" not in flat else flat["RCX1"]
    c["RCY1"] = 1.0 if "RCY1" not in flat else flat["RCY1"]
    c.update({k: float(v) for k, v in flat.items() if k in c})
    if mu_road is not None:
        mux0 = abs(c["PDX1"] * c["LMUX"])
        muy0 = abs(c["PDY1"] * c["LMUY"])
        if not (mux0 > 0 and muy0 > 0):
            raise ValueError("the file's peak friction PDX1*LMUX or PDY1*LMUY is zero")
        c["LMUX"] *= mu_road / mux0
        c["LMUY"] *= mu_road / muy0
    return c


def load_terms(fz: Any, c: Mapping[str, float]) -> tuple[Any, Any]:
    """``(F'z0, dfz)``: scaled nominal load and normalised load increment (4.E1, 4.E2a)."""
    fz0 = c["FNOMIN"] * c["LFZO"]
    return fz0, (fz - fz0) / fz0


def mu_x(fz: Any, gamma: Any, c: Mapping[str, float], xp: Any) -> Any:
    """Peak longitudinal coefficient (4.E13): ``(PDX1 + PDX2 dfz)(1 - PDX3 γx²) LMUX``."""
    _, dfz = load_terms(fz, c)
    gx = gamma * c["LGAX"]
    return (c["PDX1"] + c["PDX2"] * dfz) * (1 - c["PDX3"] * gx**2) * c["LMUX"]


def mu_y(fz: Any, gamma: Any, c: Mapping[str, float], xp: Any) -> Any:
    """Peak lateral coefficient (4.E23): ``(PDY1 + PDY2 dfz)(1 - PDY3 γy²) LMUY``."""
    _, dfz = load_terms(fz, c)
    gy = gamma * c["LGAY"]
    return (c["PDY1"] + c["PDY2"] * dfz) * (1 - c["PDY3"] * gy**2) * c["LMUY"]


def kx(fz: Any, c: Mapping[str, float], xp: Any) -> Any:
    """Longitudinal slip stiffness (4.E15): ``Fz (PKX1 + PKX2 dfz) exp(PKX3 dfz) LKX`` (N per unit κ)."""
    _, dfz = load_terms(fz, c)
    return fz * (c["PKX1"] + c["PKX2"] * dfz) * xp.exp(c["PKX3"] * dfz) * c["LKX"]


def _sin_2atan(x: Any) -> Any:
    """``sin(2 atan x)`` as ``2x / (1 + x²)`` (the double-angle formula in ``tan``; exact for every real ``x``):
    the same value without two transcendental calls in the compiled kernels, where the load terms of K_yα and σα
    are evaluated four times per right-hand side of the bus twin (the four tyres' kernels 0.95 → 0.77 µs, measured)."""
    return 2 * x / (1 + x * x)


def ky(fz: Any, gamma: Any, c: Mapping[str, float], xp: Any) -> Any:
    """Cornering stiffness (4.E25): ``PKY1 F'z0 sin(2 atan(Fz/(PKY2 F'z0)))(1 - PKY3|γy|) LKY`` (N/rad)."""
    fz0, _ = load_terms(fz, c)
    gy = gamma * c["LGAY"]
    return (c["PKY1"] * fz0 * _sin_2atan(fz / (c["PKY2"] * fz0))
            * (1 - c["PKY3"] * xp.abs(gy)) * c["LKY"])


def _magic(B: Any, C: Any, D: Any, E: Any, x: Any, xp: Any) -> Any:
    bx = B * x
    return D * xp.sin(C * xp.atan(bx - E * (bx - xp.atan(bx))))


def fx_pure(kappa: Any, fz: Any, gamma: Any, c: Mapping[str, float], xp: Any) -> Any:
    """Pure longitudinal force Fx0 (4.E9–4.E18)."""
    _, dfz = load_terms(fz, c)
    shx = (c["PHX1"] + c["PHX2"] * dfz) * c["LHX"]
    kappa_x = kappa + shx
    C = c["PCX1"] * c["LCX"]
    D = mu_x(fz, gamma, c, xp) * fz
    E = xp.minimum((c["PEX1"] + c["PEX2"] * dfz + c["PEX3"] * dfz**2)
                   * (1 - c["PEX4"] * xp.sign(kappa_x)) * c["LEX"], 1.0)
    B = kx(fz, c, xp) / (C * D + EPS)
    svx = fz * (c["PVX1"] + c["PVX2"] * dfz) * c["LVX"] * c["LMUX"]
    return _magic(B, C, D, E, kappa_x, xp) + svx


def fy_pure(alpha: Any, fz: Any, gamma: Any, c: Mapping[str, float], xp: Any) -> Any:
    """Pure lateral force Fy0 (4.E19–4.E30)."""
    _, dfz = load_terms(fz, c)
    gy = gamma * c["LGAY"]
    shy = (c["PHY1"] + c["PHY2"] * dfz) * c["LHY"] + c["PHY3"] * gy
    alpha_y = alpha + shy
    C = c["PCY1"] * c["LCY"]
    D = mu_y(fz, gamma, c, xp) * fz
    E = xp.minimum((c["PEY1"] + c["PEY2"] * dfz) * (1 - (c["PEY3"] + c["PEY4"] * gy) * xp.sign(alpha_y))
                   * c["LEY"], 1.0)
    B = ky(fz, gamma, c, xp) / (C * D + EPS)
    svy = fz * ((c["PVY1"] + c["PVY2"] * dfz) * c["LVY"] + (c["PVY3"] + c["PVY4"] * dfz) * gy) * c["LMUY"]
    return _magic(B, C, D, E, alpha_y, xp) + svy


def _weight(B: Any, C: Any, E: Any, x: Any, xp: Any) -> Any:
    bx = B * x
    return xp.cos(C * xp.atan(bx - E * (bx - xp.atan(bx))))


def fx_combined(kappa: Any, alpha: Any, fz: Any, gamma: Any, c: Mapping[str, float], xp: Any) -> Any:
    """Combined-slip Fx = G_xα · Fx0 (4.E50–4.E57)."""
    _, dfz = load_terms(fz, c)
    shxa = c["RHX1"]
    B = c["RBX1"] * xp.cos(xp.atan(c["RBX2"] * kappa)) * c["LXAL"]
    C = c["RCX1"]
    E = xp.minimum(c["REX1"] + c["REX2"] * dfz, 1.0)
    g = _weight(B, C, E, alpha + shxa, xp) / _weight(B, C, E, shxa, xp)
    return g * fx_pure(kappa, fz, gamma, c, xp)


def fy_combined(kappa: Any, alpha: Any, fz: Any, gamma: Any, c: Mapping[str, float], xp: Any) -> Any:
    """Combined-slip Fy = G_yκ · Fy0 + S_Vyκ (4.E58–4.E67)."""
    _, dfz = load_terms(fz, c)
    gy = gamma * c["LGAY"]
    dvyk = (mu_y(fz, gamma, c, xp) * fz * (c["RVY1"] + c["RVY2"] * dfz + c["RVY3"] * gy)
            * xp.cos(xp.atan(c["RVY4"] * alpha)))
    svyk = dvyk * xp.sin(c["RVY5"] * xp.atan(c["RVY6"] * kappa)) * c["LVYKA"]
    shyk = c["RHY1"] + c["RHY2"] * dfz
    B = c["RBY1"] * xp.cos(xp.atan(c["RBY2"] * (alpha - c["RBY3"]))) * c["LYKA"]
    C = c["RCY1"]
    E = xp.minimum(c["REY1"] + c["REY2"] * dfz, 1.0)
    g = _weight(B, C, E, kappa + shyk, xp) / _weight(B, C, E, shyk, xp)
    return g * fy_pure(alpha, fz, gamma, c, xp) + svyk


def relaxation_length_x(fz: Any, c: Mapping[str, float], xp: Any) -> Any:
    """Longitudinal relaxation length σκ = Fz (PTX1 + PTX2 dfz) exp(-PTX3 dfz) (R0/Fz0) LSGKP (m),
    with the unscaled nominal load Fz0 = FNOMIN as in the Adams PAC2002 documentation."""
    _, dfz = load_terms(fz, c)
    return (fz * (c["PTX1"] + c["PTX2"] * dfz) * xp.exp(-c["PTX3"] * dfz) * (c["UNLOADED_RADIUS"] / c["FNOMIN"])
            * c["LSGKP"])


def relaxation_length_y(fz: Any, gamma: Any, c: Mapping[str, float], xp: Any) -> Any:
    """Lateral relaxation length σα = PTY1 sin(2 atan(Fz/(PTY2 F'z0)))(1 - PKY3|γy|) R0 LFZO LSGAL (m)."""
    fz0, _ = load_terms(fz, c)
    if c["PTY2"] == 0:  # no lateral relaxation data in the file
        return 0 * fz
    gy = gamma * c["LGAY"]
    return (c["PTY1"] * _sin_2atan(fz / (c["PTY2"] * fz0)) * (1 - c["PKY3"] * xp.abs(gy))
            * c["UNLOADED_RADIUS"] * c["LFZO"] * c["LSGAL"])
