"""Stick-slip period of the Coulomb belt oscillator (SPEC §2 erratum 7, §4.4).

For ``m ẍ + c x = F`` with static limit R1, kinetic force R2 and belt speed v (no viscous damping)
the exact period of the stick-slip cycle is

    τ = [π + 2·atan(v/(ω a))]/ω + 2a/v,     a = (R1 − R2)/c,  ω = √(c/m):

the mass sticks while the spring force climbs from R2 − c a to R1 (time 2a/v), then slides on a
arc of the phase plane around x = R2/c (time [π + 2 atan(v/(ωa))]/ω). As v → 0, atan(v/(ωa)) → 0
and τ → π/ω + 2a/v: the paper's §3.2 formula ``τ = π/ω + 2(R1 − R2)/(c v)`` is this small-speed
limit, low by 1 % at v/(ωa) = 0.125 and by 48 % at v/(ωa) = 10 (docs/validation.md). ``T_ст = 2π/ω``
is the period of the conservative oscillation. In the paper's drive notation ω = √(c_m/J_m) and
v is the circumferential speed ω_k of the shaft.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass

import numpy as np

from ..errors import UserInputError


def exact_period(static: float, kinetic: float, mass: float, stiffness: float, belt_speed: float) -> float:
    """τ = [π + 2·atan(v/(ω a))]/ω + 2a/v (erratum 7)."""
    _check(static, kinetic, mass, stiffness, belt_speed)
    a = (static - kinetic) / stiffness
    w = math.sqrt(stiffness / mass)
    return (math.pi + 2.0 * math.atan(belt_speed / (w * a))) / w + 2.0 * a / belt_speed


def paper_period(static: float, kinetic: float, mass: float, stiffness: float, belt_speed: float) -> float:
    """The paper's τ = π/√(c/m) + 2(R1 − R2)/(c v) (§3.2)."""
    _check(static, kinetic, mass, stiffness, belt_speed)
    return math.pi / math.sqrt(stiffness / mass) + 2.0 * (static - kinetic) / (stiffness * belt_speed)


def conservative_period(mass: float, stiffness: float) -> float:
    """The paper's T_ст = 2π/√(c/m)."""
    return 2.0 * math.pi / math.sqrt(stiffness / mass)


def _check(static, kinetic, mass, stiffness, belt_speed):
    if not (static > kinetic > 0 and mass > 0 and stiffness > 0 and belt_speed > 0):
        raise UserInputError("the stick-slip period needs R1 > R2 > 0, m > 0, c > 0, v > 0")


@dataclass(frozen=True)
class PeriodComparison:
    static: float
    kinetic: float
    mass: float
    stiffness: float
    belt_speed: float
    simulated: float
    exact: float
    paper: float
    conservative: float
    cycles: int

    @property
    def relative_error(self) -> float:
        return abs(self.simulated - self.exact) / self.exact

    @property
    def paper_error(self) -> float:
        return abs(self.paper - self.exact) / self.exact


def simulated_period(static: float, kinetic: float, mass: float, stiffness: float, belt_speed: float,
                     cycles: int = 5, rtol: float = 1e-10, atol: float = 1e-12) -> PeriodComparison:
    """Run the exact stick-slip engine and measure the period between successive stick events."""
    from ..laws import make_law
    from ..models import belt_oscillator
    from ..simulate import RunSettings, simulate

    tau = exact_period(static, kinetic, mass, stiffness, belt_speed)
    model = belt_oscillator(make_law("coulomb", {"static": static, "kinetic": kinetic}), mass=mass,
                            stiffness=stiffness, damping=0.0, belt_speed=belt_speed)
    ds = simulate(model, {"x": static / stiffness, "v": belt_speed},
                  RunSettings(t_end=(cycles + 1.5) * tau, sample_rate=max(10.0, 50.0 / tau), rtol=rtol, atol=atol))
    kinds = json.loads(ds.attrs["switch_kinds"])
    sticks = np.array([t for t, k in zip(ds.attrs["switch_times"], kinds) if k == "stick"])
    periods = np.diff(sticks)
    return PeriodComparison(static, kinetic, mass, stiffness, belt_speed, float(np.median(periods)), tau,
                            paper_period(static, kinetic, mass, stiffness, belt_speed),
                            conservative_period(mass, stiffness), len(periods))
