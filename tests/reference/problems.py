"""Reference problems with known answers, shared by the engine tests and the benchmark."""

from __future__ import annotations

import math

from tractionosc.laws import make_law
from tractionosc.models import belt_oscillator, drive_model

FRICTIONLESS = {"kinetic": "0"}  # expression law with zero force: the free harmonic oscillator


def harmonic(mass=1.0, stiffness=4.0):
    """m x'' + c x = 0: x = x0 cos(ω t), ω = sqrt(c/m)."""
    return belt_oscillator(make_law("expression", FRICTIONLESS), mass=mass, stiffness=stiffness, damping=0.0,
                           belt_speed=0.0)


def coulomb_belt(static=1.0, kinetic=0.6, mass=1.0, stiffness=1.0, belt_speed=0.2):
    return belt_oscillator(make_law("coulomb", {"static": static, "kinetic": kinetic}), mass=mass,
                           stiffness=stiffness, damping=0.0, belt_speed=belt_speed)


def exact_stick_slip_period(static, kinetic, mass, stiffness, belt_speed):
    """Erratum 7: τ = [π + 2 atan(v/(ω a))]/ω + 2a/v, a = (R1 − R2)/c, ω = sqrt(c/m)."""
    a = (static - kinetic) / stiffness
    w = math.sqrt(stiffness / mass)
    return (math.pi + 2 * math.atan(belt_speed / (w * a))) / w + 2 * a / belt_speed


def paper_stick_slip_period(static, kinetic, mass, stiffness, belt_speed):
    """The paper's §3.2 τ = π/ω + 2(R1 − R2)/(c v) (its small-speed limit)."""
    w = math.sqrt(stiffness / mass)
    return math.pi / w + 2 * (static - kinetic) / (stiffness * belt_speed)


def stribeck_belt(belt_speed=1.5):
    """The Stribeck-polynomial belt oscillator; negative slope between V21 = 1 and V22 = 2 m/s."""
    return belt_oscillator(make_law("stribeck-poly", {"k": 3.0, "V21": 1.0, "V22": 2.0}), mass=1.0,
                           stiffness=1.0, damping=0.0, belt_speed=belt_speed)


DRIVE = dict(sprung_mass=4000.0, wheel_mass=400.0, stiffness=1.0e6, damping=2000.0, wheel_inertia=30.0,
             rotor_inertia=70.0, shaft_stiffness=1.2e5, shaft_damping=50.0, radius=0.47, motor_torque=3000.0)


def traction_stribeck():
    """The paper's 8-state traction model, eq. (11) corrected, in full sliding (Stribeck polynomial)."""
    law = make_law("stribeck-poly", {"k": 40000.0, "V21": 0.5, "V22": 0.9})
    return drive_model(law, mode="traction", **DRIVE)


TRACTION_START = {"V1": 5.0, "V2": 5.0, "omega_k": 5.6 / 0.47, "omega_m": 5.6 / 0.47}
