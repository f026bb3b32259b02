"""Driver and traction control (SPEC §6): pedal/brake profiles, speed following, path following, TCS.

Driver, longitudinal: ``profile`` mode reads pedal and brake from the scenario's time table
(linear interpolation, held after the end); ``speed`` mode follows the table's target speed with
a PI controller whose output ``u`` is pedal for ``u > 0`` and brake for ``u < 0`` (integration
stops while ``|u| ≥ 1`` pushes further: anti-windup). Lateral: pure pursuit (Coulter 1992) of the
path polyline from the rear axle, look-ahead ``max(l_min, T_la |vx|)``, steer ``atan(2 L y_t / l²)``
with ``y_t`` the target's lateral offset, then a first-order steering lag.

Traction control: slip of each driven wheel against a reference speed, ``κ = (ω r_e − v_ref)/
max(|v_ref|, v_low)``; above the threshold the torque command is cut by ``gain · (κ − κ_th)``
(fraction, down to zero). The reference is the mean of the undriven wheels' ``ω r_e`` (the paper's bus:
the front wheels); when every wheel is driven there is no such wheel and the reference is the body's
longitudinal speed, an ideal vehicle-speed estimate (a real controller fuses wheel speeds and
acceleration for it).
"""

from __future__ import annotations

import math

import numba as nb

from .layout import P, PROFILE_COLS, S


@nb.njit(cache=False)
def profile(p, t, col):
    """Column ``col`` of the driver table at time ``t`` (linear, clamped)."""
    off = int(p[P.PROFILE_OFF])
    n = int(p[P.PROFILE_N])
    if t <= p[off]:
        return p[off + col]
    last = off + (n - 1) * PROFILE_COLS
    if t >= p[last]:
        return p[last + col]
    lo, hi = 0, n - 1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if p[off + mid * PROFILE_COLS] <= t:
            lo = mid
        else:
            hi = mid
    a = off + lo * PROFILE_COLS
    b = off + hi * PROFILE_COLS
    u = (t - p[a]) / (p[b] - p[a])
    return p[a + col] + u * (p[b + col] - p[a + col])


@nb.njit(cache=False)
def pedals(p, t, y):
    """``(pedal, brake_pedal, d(speed integral)/dt)``."""
    if int(p[P.DRIVER_MODE]) == 0:
        return profile(p, t, 1), profile(p, t, 2), 0.0
    e = profile(p, t, 3) - y[S.VX]
    u = p[P.KP_SPEED] * e + p[P.KI_SPEED] * y[S.SPEED_INT]
    de = e
    if (u >= 1.0 and e > 0.0) or (u <= -1.0 and e < 0.0):
        de = 0.0
    pedal = min(1.0, max(0.0, u))
    brake = min(1.0, max(0.0, -u))
    return pedal, brake, de


@nb.njit(cache=False)
def steer_command(p, y):
    """Pure-pursuit road-wheel angle towards the path (rad), before the steering lag."""
    if p[P.STEER_ON] < 0.5:
        return 0.0
    off = int(p[P.PATH_OFF])
    n = int(p[P.PATH_N])
    ds = p[P.PATH_DS]
    psi = y[S.YAW]
    b = -p[P.WX + 2]  # CG to rear axle (the path is followed from the rear axle, wheels RL RR)
    xr = y[S.X] - b * math.cos(psi)
    yr = y[S.Y] - b * math.sin(psi)
    centre = int(y[S.DIST] / ds)
    window = int(20.0 / ds) + 1
    best = 0
    best_d = 1e300
    for k in range(max(0, centre - window), min(n, centre + window + 1)):
        d = (p[off + 2 * k] - xr) ** 2 + (p[off + 2 * k + 1] - yr) ** 2
        if d < best_d:
            best_d = d
            best = k
    look = max(p[P.LOOKAHEAD_MIN], p[P.LOOKAHEAD_TIME] * abs(y[S.VX]))
    target = min(n - 1, best + int(look / ds + 0.5))
    dx = p[off + 2 * target] - xr
    dy = p[off + 2 * target + 1] - yr
    lat = -math.sin(psi) * dx + math.cos(psi) * dy
    l2 = dx * dx + dy * dy
    if l2 < 1e-6:
        return 0.0
    cmd = math.atan(2.0 * p[P.WHEELBASE] * lat / l2)
    lim = p[P.STEER_MAX]
    return min(lim, max(-lim, cmd))


@nb.njit(cache=False)
def ackermann(p, delta):
    """Road-wheel angles ``(δ_left, δ_right)`` of the steered front axle for the bicycle-equivalent angle
    ``delta`` (left positive); wheel ``w`` turns by its side's angle where ``STEERED`` is set."""
    tan_d = math.tan(delta)
    L = p[P.WHEELBASE]
    half = 0.5 * (p[P.WY + 0] - p[P.WY + 1])
    return math.atan2(L * tan_d, L - half * tan_d), math.atan2(L * tan_d, L + half * tan_d)


@nb.njit(cache=False)
def traction_factor(p, y, w):
    """Fraction of the torque command the TCS lets through at driven wheel ``w``."""
    if p[P.TCS_ON] < 0.5:
        return 1.0
    r = p[P.R_ROLL]
    v_ref = 0.0
    n_free = 0
    for k in range(4):
        if p[P.DRIVEN + k] < 0.5:
            v_ref += y[S.OMEGA + k]
            n_free += 1
    v_ref = r * v_ref / n_free if n_free > 0 else y[S.VX]
    kappa = (y[S.OMEGA + w] * r - v_ref) / max(abs(v_ref), p[P.V_LOW])
    excess = kappa - p[P.TCS_THRESHOLD]
    if excess <= 0.0:
        return 1.0
    return max(0.0, 1.0 - p[P.TCS_GAIN] * excess)
