"""The engine's demonstrations of SPEC §3 (the report's engine section): the Coulomb belt oscillator's exact
stick-slip periods against the paper's formula (erratum 7), the Stribeck belt oscillator growing onto its limit
cycles with a sweep of their amplitude over belt speed, and two runs of the corrected traction model (eq. 11)."""

from __future__ import annotations

import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import xarray as xr

from ..analysis.stickslip import PeriodComparison, simulated_period
from ..laws import make_law
from ..models import belt_oscillator, drive_model
from ..simulate import RunSettings, simulate

#: Stick-slip cases (R1, R2, m, c, v_b) of the period table.
PERIOD_CASES = [(1.0, 0.6, 1.0, 1.0, 0.05), (1.0, 0.6, 1.0, 1.0, 0.2), (1.0, 0.6, 1.0, 1.0, 1.0),
                (2.0, 1.0, 0.5, 3.0, 0.5), (1.5, 1.4, 2.0, 1.0, 1.0)]
#: The Stribeck polynomial of the belt oscillator (eq. 8): falling between V21 and V22.
STRIBECK = {"k": 3.0, "V21": 1.0, "V22": 2.0}
#: The Coulomb belt oscillator drawn: R1, R2 and the belt speed.
COULOMB = {"static": 1.0, "kinetic": 0.6, "belt_speed": 0.2}
PORTRAIT_SPEEDS = (1.2, 1.5, 1.8)
SWEEP_SPEEDS = tuple(round(float(v), 3) for v in np.linspace(0.7, 2.4, 18))
#: The traction model's motor torques [N·m]: one settles on the rising branch, one runs past the hump.
TRACTION_TORQUES = (3000.0, 5500.0)
TRACTION_LAW = {"k": 40000.0, "V21": 0.5, "V22": 0.9}


@dataclass(frozen=True)
class EngineDemos:
    periods: list[PeriodComparison]
    coulomb: xr.Dataset  #: the Coulomb belt oscillator from rest (x, v, stuck)
    portraits: list[tuple[float, xr.Dataset]]  #: (belt speed, run) growing onto the limit cycle
    sweep_speeds: tuple[float, ...]
    sweep_amplitudes: list[float]  #: settled amplitude of v at each sweep speed [m/s]
    traction: list[tuple[float, xr.Dataset]]  #: (motor torque, run) of the traction model


def traction_run(torque: float, t_end: float = 5.0) -> xr.Dataset:
    """The corrected traction model (eq. 11) with the Stribeck polynomial of :data:`TRACTION_LAW` at a motor
    torque, from 5 m/s with the wheel a little ahead of the vehicle."""
    model = drive_model(make_law("stribeck-poly", TRACTION_LAW), mode="traction", sprung_mass=4000.0, wheel_mass=400.0,
                        stiffness=1.0e6, damping=2000.0, wheel_inertia=30.0, rotor_inertia=70.0, shaft_stiffness=1.2e5,
                        shaft_damping=50.0, radius=0.47, motor_torque=torque)
    return simulate(model, {"V1": 5.0, "V2": 5.0, "omega_k": 5.6 / 0.47, "omega_m": 5.6 / 0.47},
                    RunSettings(t_end=t_end, sample_rate=1000.0))


def stribeck_sweep(speeds=SWEEP_SPEEDS, workers: int = 2) -> list[float]:
    """The settled amplitude of v of the Stribeck belt oscillator at each belt speed: a run-file sweep on the
    study engine (:func:`tractionosc.sweeps.run_sweep`), from the steady sliding point plus 0.05 m/s."""
    from ..sweeps import read_summary, run_sweep
    from ..sweeps.sweep_file import SweepPlan

    law = make_law("stribeck-poly", STRIBECK)
    base = {"model": {"type": "belt-oscillator", "mass": 1.0, "stiffness": 1.0, "damping": 0.0, "belt_speed": 1.0},
            "friction": {"law": "stribeck-poly", **STRIBECK}, "initial": {"v": 0.05},
            "run": {"t_end": 300.0, "sample_rate": 20.0}}
    cases = [{"model.belt_speed": v, "initial.x": float(law(v))} for v in speeds]
    plan = SweepPlan("report", base, "report", cases, workers=workers, save_runs=False, settle=0.6)
    with tempfile.TemporaryDirectory() as tmp:
        rows = read_summary(run_sweep(plan, Path(tmp) / "sweep.nc"))
    return [r["v_ptp"] / 2 for r in rows]


def engine_demos() -> EngineDemos:
    """Every run of the engine section."""
    coulomb = belt_oscillator(make_law("coulomb", {"static": COULOMB["static"], "kinetic": COULOMB["kinetic"]}),
                              mass=1.0, stiffness=1.0, damping=0.0, belt_speed=COULOMB["belt_speed"])
    law = make_law("stribeck-poly", STRIBECK)
    portraits = []
    for vb in PORTRAIT_SPEEDS:
        model = belt_oscillator(law, mass=1.0, stiffness=1.0, damping=0.0, belt_speed=vb)
        portraits.append((vb, simulate(model, {"x": float(law(vb)) + 0.05, "v": 0.0},
                                       RunSettings(t_end=150.0, sample_rate=50.0))))
    return EngineDemos(periods=[simulated_period(*case) for case in PERIOD_CASES],
                       coulomb=simulate(coulomb, {"x": 0.0, "v": 0.0}, RunSettings(t_end=40.0, sample_rate=200.0)),
                       portraits=portraits, sweep_speeds=SWEEP_SPEEDS, sweep_amplitudes=stribeck_sweep(),
                       traction=[(torque, traction_run(torque)) for torque in TRACTION_TORQUES])
