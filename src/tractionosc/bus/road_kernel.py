"""Reading the road profile stored in the parameter vector (see :mod:`.road` for its generation), and the road
as the tyre feels it.

**Enveloping** (issue 24): a tyre does not follow the road point by point; its contact patch bridges short
waves and rides up an obstacle before its centre reaches it. The twin's model is the two-point follower of
Zegelaar (1998) and Schmeitz (2004, PhD thesis TU Delft, the basis of MF-Swift's tandem-cam enveloping): two
points ``l_s`` apart (about 0.8 × the contact length) follow the surface, the effective height is their
mean and the effective slope β of the effective road plane is the slope of the line through them. A step of
height h becomes a ramp of length l_s and slope h/l_s; a wave of length λ is attenuated by |cos(π l_s/λ)|.
``P.ENV_HALF = l_s/2``; 0 is the point follower (the twin before).
"""

from __future__ import annotations

import numba as nb

from .layout import P
from .road import hermite


@nb.njit(cache=False, inline='always')
def road_height(p, track, s):
    """``(z, dz/ds)`` of track 0 (left) or 1 (right) at road coordinate ``s``."""
    off = int(p[P.ROAD_OFF])
    n = int(p[P.ROAD_N])
    base = off + track * 2 * n
    return hermite(p[base:base + n], p[base + n:base + 2 * n], p[P.ROAD_S0], p[P.ROAD_DX], s)


@nb.njit(cache=False, inline='always')
def effective_road(p, track, s):
    """``(z_e, dz_e/ds, β)`` of track ``track`` at ``s``: effective height, its derivative along the road, and the
    effective slope (the tilt of the contact force, :mod:`.plant`) — the two-point follower (module docstring),
    or the point follower (all from the profile itself) when ``P.ENV_HALF`` is 0."""
    a = p[P.ENV_HALF]
    if a <= 0.0:
        z, dz = road_height(p, track, s)
        return z, dz, dz
    zf, dzf = road_height(p, track, s + a)
    zb, dzb = road_height(p, track, s - a)
    return 0.5 * (zf + zb), 0.5 * (dzf + dzb), (zf - zb) / (2.0 * a)


def pack_parameters(p, bp) -> None:
    """The contact with the road in ``p``: how far ahead of the rear axle each wheel meets the profile, the
    two-point follower's half spacing (0: the point follower) and whether the contact force is tilted."""
    v, mech = bp.vehicle, bp.mechanisms
    p[P.ROAD_AHEAD:P.ROAD_AHEAD + 4] = [v.wheelbase, v.wheelbase, 0.0, 0.0]
    p[P.ENV_HALF] = 0.5 * mech.enveloping_spacing if mech.enveloping else 0.0
    p[P.TILT] = 1.0 if mech.tilted_contact else 0.0
