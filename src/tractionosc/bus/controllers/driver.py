"""The driver (SPEC §6): pedal and brake from the scenario's table or a speed-following PI, and pure pursuit.

Longitudinal: ``profile`` mode reads pedal and brake from the scenario's time table (linear interpolation,
held after the end); ``speed`` mode follows the table's target speed with a PI controller whose output
``u`` is pedal for ``u > 0`` and brake for ``u < 0`` (integration stops while ``|u| ≥ 1`` pushes further:
anti-windup). Its state is the integral of the speed error. Lateral: pure pursuit (Coulter 1992) of the
path polyline from the rear axle, look-ahead ``max(l_min, T_la |vx|)``, steer command ``atan(2 L y_t / l²)``
with ``y_t`` the target's lateral offset, limited to the largest steer angle; the steering actuator's lag is
the plant's. Writes ``U.PEDAL``, ``U.BRAKE_PEDAL``, ``U.STEER_CMD``.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

from ...params.schema import Driver
from ..layout import DRIVER_MODES, PROFILE_COLS, P, S, U, named_indices

NAME = "driver"
ROLE = "first"
SECTION = "driver"
Settings = Driver
STATES = (("speed_int", "", "m", "integral of the speed error of the driver's PI controller"),)
OUTPUTS = (("pedal", "", "1", "accelerator pedal 0-1"), ("brake_pedal", "", "1", "brake pedal 0-1"))

#: Columns of the driver's parameter block
Q = named_indices("DriverParameters", (("MODE", 1), ("KP", 1), ("KI", 1), ("STEER_MAX", 1), ("LOOKAHEAD_MIN", 1),
                                ("LOOKAHEAD_TIME", 1), ("STEER_ON", 1), ("PROFILE_OFF", 1), ("PROFILE_N", 1),
                                ("PATH_OFF", 1), ("PATH_N", 1), ("PATH_DS", 1)))


def parameter_block(settings: Driver, ctx) -> np.ndarray:
    """The driver's block: mode, PI gains, steering limits, and where its profile and path tables are."""
    q = np.zeros(Q.SIZE)
    q[Q.MODE] = DRIVER_MODES[ctx.scenario.driver_mode]
    q[Q.KP], q[Q.KI] = settings.speed_kp, settings.speed_ki
    q[Q.STEER_MAX], q[Q.LOOKAHEAD_MIN], q[Q.LOOKAHEAD_TIME] = (settings.max_steer, settings.lookahead_min,
                                                                settings.lookahead_time)
    q[Q.STEER_ON] = 1.0 if ctx.scenario.steer else 0.0
    q[Q.PROFILE_OFF], q[Q.PROFILE_N] = ctx.tables["profile"]
    (q[Q.PATH_OFF], q[Q.PATH_N]), q[Q.PATH_DS] = ctx.tables["path"], ctx.path_ds
    return q


@nb.njit(cache=False, inline='always')
def profile(p, c, t, col):
    """Column ``col`` of the driver table at time ``t`` (linear, clamped)."""
    off = int(p[c + Q.PROFILE_OFF])
    n = int(p[c + Q.PROFILE_N])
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


@nb.njit(cache=False, inline='always')
def pedals(p, c, t, y, speed_int):
    """``(pedal, brake_pedal, d(speed integral)/dt)``."""
    if int(p[c + Q.MODE]) == 0:
        return profile(p, c, t, 1), profile(p, c, t, 2), 0.0
    e = profile(p, c, t, 3) - y[S.VX]
    u = p[c + Q.KP] * e + p[c + Q.KI] * speed_int
    de = e
    if (u >= 1.0 and e > 0.0) or (u <= -1.0 and e < 0.0):
        de = 0.0
    pedal = min(1.0, max(0.0, u))
    brake = min(1.0, max(0.0, -u))
    return pedal, brake, de


@nb.njit(cache=False, inline='always')
def steer_command(p, c, y):
    """Pure-pursuit road-wheel angle towards the path (rad), before the steering lag."""
    if p[c + Q.STEER_ON] < 0.5:
        return 0.0
    off = int(p[c + Q.PATH_OFF])
    n = int(p[c + Q.PATH_N])
    ds = p[c + Q.PATH_DS]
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
    look = max(p[c + Q.LOOKAHEAD_MIN], p[c + Q.LOOKAHEAD_TIME] * abs(y[S.VX]))
    target = min(n - 1, best + int(look / ds + 0.5))
    dx = p[off + 2 * target] - xr
    dy = p[off + 2 * target + 1] - yr
    lat = -math.sin(psi) * dx + math.cos(psi) * dy
    l2 = dx * dx + dy * dy
    if l2 < 1e-6:
        return 0.0
    cmd = math.atan(2.0 * p[P.WHEELBASE] * lat / l2)
    lim = p[c + Q.STEER_MAX]
    return min(lim, max(-lim, cmd))


@nb.njit(cache=False, inline='always')
def control(t, y, p, c, x, o, u, dy, out):
    """Pedals and steering command into ``u``; the rate of the speed integral; the pedals as outputs."""
    pedal, brake_pedal, d_int = pedals(p, c, t, y, y[x])
    u[U.PEDAL] = pedal
    u[U.BRAKE_PEDAL] = brake_pedal
    u[U.STEER_CMD] = steer_command(p, c, y)
    dy[x] = d_int
    out[o] = pedal
    out[o + 1] = brake_pedal
