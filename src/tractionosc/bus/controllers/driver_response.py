"""The driver's response in speed mode: the speed-following PI's pedal commands reach the pedals through a lag.

The driver's PI (:mod:`.driver`) reads the body's speed exactly and at once. A person does not: the foot on the
pedals has a neuromuscular lag of 0.1–0.2 s (McRuer & Krendel 1974; the steering's lag of the preset is 0.2 s),
so the driver cannot follow the body's 5 Hz fore-aft motion. Without it, the twin's urban route was
self-excited: while the PI braked the bus from 20 km/h, the regenerative torque it asked for followed the
body's speed at the drive line's frequency and took the in-phase mode of the two rear drive lines from ζ 0.060
(open loop) to 0.001 (issue 25; ``tractionosc modes urban-route --at 18 --closed-loop``). With the lag::

    τ ṗ = p_PI − p,    τ ḃ = b_PI − b

the pedal ``p`` and brake pedal ``b`` the powertrain reads lag the PI's commands by ``τ`` =
``driver.response_time``. It is chosen by itself in ``speed`` mode (:func:`auto`), never in ``profile`` mode,
whose tables are the pedals as a test driver pressed them; a scenario can switch it off
(``[controllers] driver_response = false``) or set its own ``response_time``. The driver's outputs ``pedal`` and
``brake_pedal`` stay the PI's commands.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from ...params.schema import Driver
from ..layout import U, named_indices

NAME = "driver_response"
ROLE = "optional"
SECTION = "driver"
Settings = Driver
STATES = (("pedal_applied", "", "1", "accelerator pedal after the driver's response lag"),
          ("brake_applied", "", "1", "brake pedal after the driver's response lag"))
OUTPUTS = ()

Q = named_indices("DriverResponseParameters", (("TAU", 1),))


def auto(bp, scenario) -> bool:
    """Chosen without a ``[controllers]`` line: in speed mode, when the preset gives the driver a response time."""
    return scenario.driver_mode == "speed" and bp.driver.response_time > 0


def parameter_block(settings: Driver, ctx) -> np.ndarray:
    """The response time (s); 0 passes the commands through."""
    q = np.zeros(Q.SIZE)
    q[Q.TAU] = settings.response_time
    return q


@nb.njit(cache=False, inline='always')
def control(t, y, p, c, x, o, u, dy, out):
    """The pedals the powertrain reads: the lagged commands (or the commands themselves without a lag)."""
    tau = p[c + Q.TAU]
    if tau > 0.0:
        dy[x] = (u[U.PEDAL] - y[x]) / tau
        dy[x + 1] = (u[U.BRAKE_PEDAL] - y[x + 1]) / tau
        u[U.PEDAL] = y[x]
        u[U.BRAKE_PEDAL] = y[x + 1]
    else:
        dy[x] = 0.0
        dy[x + 1] = 0.0
