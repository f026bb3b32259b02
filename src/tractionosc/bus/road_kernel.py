"""Reading the road profile stored in the parameter vector (see :mod:`.road` for its generation)."""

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
