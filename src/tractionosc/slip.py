"""Slip definitions of SPEC §1 and conversions between them, safe at zero speed.

Notation: ``v`` is the longitudinal speed of the wheel centre (the paper's V₂, ISO v_x), ``u = ω r``
the circumferential speed of the wheel (ω wheel speed, r effective rolling radius).

* ISO/SAE longitudinal slip, positive when driving (used by the Magic Formula and the results schema)::

      κ = (u - v) / max(|v|, v_low)

* the paper's braking slip, eq. (5): ``s_b = (v - u) / v``   (positive when braking, = -κ for v > 0)
* the paper's traction slip, eq. (6): ``s_t = (v - u) / u``  (negative when driving)
* sliding velocity of the contact point, the paper's ``V₂sk = v - u`` (SPEC §1)

Exact conversions where the speeds are away from zero (v > 0, u > 0)::

      s_b = -κ,     s_t = -κ / (1 + κ),     κ = -s_t / (1 + s_t)

Eqs. (5) and (6) divide by a speed that reaches zero at standstill and at wheel lock; here the
denominators are floored at ``v_low`` in magnitude (keeping their sign) so that the functions stay
finite. For simulation at low speed use :func:`transient_slip_rate`, the relaxation-length
formulation (Pacejka 2006, §7.2): ``σκ dκ/dt + |v| κ = u - v``, which never divides by the speed.
"""

from __future__ import annotations

from typing import Any

import numpy as np

V_LOW = 0.1  # m/s, floor of the slip denominators (of the order of the .tir files' VXLOW)


def _floor(denominator: Any, v_low: float) -> Any:
    d = np.asarray(denominator, dtype=float)
    sign = np.where(d < 0, -1.0, 1.0)
    return sign * np.maximum(np.abs(d), v_low)


def sliding_velocity(v: Any, omega: Any, r: float) -> Any:
    """``V₂sk = v - ω r`` (m/s): velocity of the contact point relative to the road."""
    return np.asarray(v, float) - np.asarray(omega, float) * r


def kappa(omega: Any, r: float, v: Any, v_low: float = V_LOW) -> Any:
    """ISO longitudinal slip ``κ = (ω r - v)/max(|v|, v_low)``; positive when driving."""
    v = np.asarray(v, float)
    return (np.asarray(omega, float) * r - v) / np.maximum(np.abs(v), v_low)


def braking_slip(omega: Any, r: float, v: Any, v_low: float = V_LOW) -> Any:
    """The paper's eq. (5): ``s = (v - ω r)/v`` (denominator floored at ``v_low``)."""
    v = np.asarray(v, float)
    return (v - np.asarray(omega, float) * r) / _floor(v, v_low)


def traction_slip(omega: Any, r: float, v: Any, v_low: float = V_LOW) -> Any:
    """The paper's eq. (6): ``s = (v - ω r)/(ω r)`` (denominator floored at ``v_low``)."""
    u = np.asarray(omega, float) * r
    return (np.asarray(v, float) - u) / _floor(u, v_low)


def kappa_to_braking(k: Any) -> Any:
    """``s_b = -κ`` (exact for v > 0)."""
    return -np.asarray(k, float)


def braking_to_kappa(s: Any) -> Any:
    """``κ = -s_b`` (exact for v > 0)."""
    return -np.asarray(s, float)


def kappa_to_traction(k: Any) -> Any:
    """``s_t = -κ/(1 + κ)`` (exact for v > 0, u > 0; κ = -1 means a locked wheel, s_t → ∞)."""
    k = np.asarray(k, float)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(k > -1.0, -k / (1.0 + k), np.inf)


def traction_to_kappa(s: Any) -> Any:
    """``κ = -s_t/(1 + s_t)`` (exact for v > 0, u > 0)."""
    s = np.asarray(s, float)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(s > -1.0, -s / (1.0 + s), np.inf)


def transient_slip_rate(k: Any, omega: Any, r: float, v: Any, sigma: float) -> Any:
    """``dκ/dt = (ω r - v - |v| κ)/σκ`` — relaxation-length slip, finite at v = 0 (σκ > 0 in m)."""
    v = np.asarray(v, float)
    return (np.asarray(omega, float) * r - v - np.abs(v) * np.asarray(k, float)) / sigma
