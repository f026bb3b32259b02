"""A drivability filter: the accelerator pedal's torque request shaped before the powertrain (issue 25).

A step of the pedal (a tip-in, a tip-out) asks the motors for a torque step, whose spectrum reaches the drive
line's 5–12 Hz modes; the shaft rings. Production drive controllers shape the driver's request with a
drivability ("anti-jerk") filter before it reaches the torque command. Here a critically damped second-order
filter, two first-order stages of time constant ``τ`` (``drivability_filter.time_constant``)::

    τ ṗ₁ = p − p₁,    τ ṗ₂ = p₁ − p₂,     the powertrain reads p₂

whose step response ``1 − (1 + t/τ) e^(−t/τ)`` is within 10 % of its end 3.89 τ after the step, and whose gain at
the drive line's 7 Hz is ``1 / (1 + (2π 7 τ)²)`` (0.07 at the preset's τ = 0.08 s, whose step settles in 0.31 s). Only the accelerator pedal: braking is
not delayed. Continuous (the filter of a 1 kHz unit at these time constants is its continuous form to 1 %),
no sensors; ``τ = 0`` passes the pedal through.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from ...params.schema import DrivabilityFilter
from ..layout import U, named_indices

NAME = "drivability_filter"
ROLE = "optional"
SECTION = "drivability_filter"
Settings = DrivabilityFilter
STATES = (("pedal_stage_1", "", "1", "the drivability filter's first stage"),
          ("pedal_shaped", "", "1", "the accelerator pedal after the drivability filter"))
OUTPUTS = ()

Q = named_indices("DrivabilityFilterParameters", (("TAU", 1),))


def parameter_block(settings: DrivabilityFilter, ctx) -> np.ndarray:
    """The stages' time constant (s)."""
    q = np.zeros(Q.SIZE)
    q[Q.TAU] = settings.time_constant
    return q


@nb.njit(cache=False, inline='always')
def control(t, y, p, c, x, o, u, dy, out):
    """The shaped pedal into the signals (or the pedal itself without a filter)."""
    tau = p[c + Q.TAU]
    if tau > 0.0:
        dy[x] = (u[U.PEDAL] - y[x]) / tau
        dy[x + 1] = (y[x] - y[x + 1]) / tau
        u[U.PEDAL] = y[x + 1]
    else:
        dy[x] = 0.0
        dy[x + 1] = 0.0
