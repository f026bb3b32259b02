"""Speed limiter (governor): the motoring torque fades out as the bus nears a set speed.

City buses are governed (typically 50–70 km/h). The traction factor of every motor is multiplied by
``clip((v_max − v_x) / band, 0, 1)``: full torque below ``v_max − band``, none at ``v_max``; regeneration and
the brakes are untouched. Static (no states) and continuous, so it adds no switching of its own. It is the
worked example of docs/extending.md: a module with ``NAME``, ``ROLE``, its ``Settings`` schema, ``STATES``,
``OUTPUTS``, ``parameter_block`` and a compiled ``control``, and one line in tests/test_bus_controllers.py.
"""

from __future__ import annotations

import numba as nb
import numpy as np
from pydantic import BaseModel

from ...params.fields import FROZEN, quantity
from ..layout import TRACTION_FACTOR, S, named_indices, n_motors, signal


class SpeedLimiter(BaseModel):
    """Settings of ``[controllers.speed_limiter]``."""
    model_config = FROZEN
    max_speed: float = quantity("speed", "speed at which the motoring torque is zero", default=50 / 3.6, gt=0, le=60)
    band: float = quantity("speed", "width of the fade below max_speed", default=1.0, gt=0, le=20)


NAME = "speed_limiter"
ROLE = "optional"
SECTION = None
Settings = SpeedLimiter
STATES = ()
OUTPUTS = (("governor_factor", "", "1", "fraction of the motoring torque the speed limiter lets through"),)

Q = named_indices("SpeedLimiterParameters", (("MAX_SPEED", 1), ("BAND", 1)))


def parameter_block(settings: SpeedLimiter, ctx) -> np.ndarray:
    """Set speed and band."""
    q = np.zeros(Q.SIZE)
    q[Q.MAX_SPEED], q[Q.BAND] = settings.max_speed, settings.band
    return q


@nb.njit(cache=False, inline='always')
def control(t, y, p, c, x, o, u, dy, out):
    """Every motor's traction factor times the governor's fade."""
    f = (p[c + Q.MAX_SPEED] - y[S.VX]) / p[c + Q.BAND]
    f = min(1.0, max(0.0, f))
    for j in range(n_motors(p)):
        k = signal(p, TRACTION_FACTOR, j)
        u[k] = u[k] * f
    out[o] = f
