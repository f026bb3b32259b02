"""The torque steps of a twin run: where the drive line is rung by what the driver or the road does to it.

A step is the end of a pedal ramp that moves the pedal or the brake pedal by at least :data:`STEP_PEDAL`
(tip-in, tip-out, brake applied, brake released), or a re-grip: a driven wheel's slip falling below
:data:`GRIP_SLIP` after at least :data:`SPIN_TIME` s above :data:`SPIN_SLIP` (the wheel stops spinning and the
road takes the drive line's torque again). Used by the nature of a zone (:mod:`.zone_nature`: a ring is counted
from what rang it) and by the ringing after each step (:mod:`.suppression_nature`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: A pedal ramp that moves the pedal by at least this much is a torque step.
STEP_PEDAL = 0.2
#: A re-grip: slip above SPIN_SLIP for at least SPIN_TIME s, then below GRIP_SLIP.
SPIN_SLIP, SPIN_TIME, GRIP_SLIP = 0.15, 0.2, 0.05


@dataclass(frozen=True)
class Step:
    """A torque step: the ramp's start and end (s), what made it, and the wheel for a re-grip (None: every
    driven wheel)."""

    start: float
    end: float
    kind: str
    wheel: int | None = None


def ramps(signal: np.ndarray, t: np.ndarray) -> list[tuple[float, float, float]]:
    """``(start, end, change)`` of each maximal run of samples where ``signal`` changes."""
    moving = np.abs(np.diff(signal)) > 1e-9
    edges = np.flatnonzero(np.diff(np.r_[0, moving.astype(int), 0]))
    return [(float(t[a]), float(t[b]), float(signal[b] - signal[a])) for a, b in zip(edges[::2], edges[1::2])]


def torque_steps(ds, driven: list[int]) -> list[Step]:
    """The run's torque steps (module docstring), in time order."""
    t = ds["time"].values
    steps = []
    for name, up, down in (("pedal", "tip-in", "tip-out"), ("brake_pedal", "brake applied", "brake released")):
        for start, end, change in ramps(ds[name].values, t):
            if abs(change) >= STEP_PEDAL:
                steps.append(Step(start, end, up if change > 0 else down))
    slip = ds["slip"].values
    fs = 1.0 / float(np.median(np.diff(t)))
    for w in driven:
        spinning = np.abs(slip[:, w]) > SPIN_SLIP
        edges = np.flatnonzero(np.diff(np.r_[0, spinning.astype(int), 0]))
        for a, b in zip(edges[::2], edges[1::2]):
            if (b - a) / fs < SPIN_TIME:
                continue
            below = np.flatnonzero(np.abs(slip[b:, w]) < GRIP_SLIP)
            if below.size:
                at = float(t[b + below[0]])
                steps.append(Step(at, at, "re-grip", w))
    return sorted(steps, key=lambda s: s.end)


