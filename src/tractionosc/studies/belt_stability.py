"""The analysis of SPEC §4 as the report gives it: the paper's ten conclusions computed on the corrected model
(:func:`tractionosc.analysis.conclusions.conclusions_table`), and the stability chart of the Stribeck belt
oscillator — the steady sliding's largest real eigenvalue over belt speed, its Hopf points with their first
Lyapunov coefficients, the cycle branch by shooting and continuation, settled amplitudes simulated on the engine
and the normal form's prediction near the first Hopf point."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..analysis.conclusions import conclusions_table
from ..analysis.cycles import CycleBranch, continue_cycles
from ..analysis.hopf import Branch, HopfPoint, find_hopf
from ..laws import make_law
from ..models import belt_oscillator
from ..simulate import RunSettings, simulate
from .engine_demos import STRIBECK

#: The belt speeds of the chart [m/s] and those simulated to the settled cycle.
CHART_RANGE = (0.3, 2.7)
SIMULATED_SPEEDS = tuple(float(v) for v in np.linspace(1.05, 1.95, 10))
#: Where the normal form's amplitude is drawn: it is a local approximation near V21.
NORMAL_FORM_SPEEDS = tuple(float(v) for v in np.linspace(1.0, 1.06, 30))


@dataclass(frozen=True)
class StabilityChart:
    points: list[HopfPoint]
    branch: Branch  #: the steady sliding continued over belt speed
    cycles: CycleBranch  #: from the first Hopf point
    simulated_speeds: tuple[float, ...]
    simulated_amplitudes: list[float]  #: settled amplitude of v after 200 s [m/s]
    normal_form_speeds: tuple[float, ...]
    normal_form_amplitudes: list[float]  #: NaN where the normal form has no cycle


@dataclass(frozen=True)
class BeltStability:
    conclusions: list[dict[str, Any]]
    chart: StabilityChart


def stability_chart() -> StabilityChart:
    """The Stribeck belt oscillator (m = c = 1, no damping) over :data:`CHART_RANGE`."""
    law = make_law("stribeck-poly", STRIBECK)
    model = belt_oscillator(law, mass=1.0, stiffness=1.0, damping=0.0, belt_speed=CHART_RANGE[0])
    points, branch = find_hopf(model, "belt_speed", *CHART_RANGE, guess={"x": float(law(CHART_RANGE[0]))})
    cycles = continue_cycles(model, points[0], *CHART_RANGE)
    simulated = []
    for vb in SIMULATED_SPEEDS:
        ds = simulate(model, {"x": float(law(vb)) + 0.05}, RunSettings(t_end=300.0, sample_rate=20.0),
                      parameters={"belt_speed": vb})
        simulated.append(float(np.ptp(ds.v.values[ds.time.values > 200]) / 2))
    predicted = [(points[0].amplitudes(v) or {"v": np.nan})["v"] for v in NORMAL_FORM_SPEEDS]
    return StabilityChart(points, branch, cycles, SIMULATED_SPEEDS, simulated, NORMAL_FORM_SPEEDS, predicted)


def belt_stability(progress=None) -> BeltStability:
    """The conclusions table (``progress(i, n)`` after each row) and the stability chart."""
    return BeltStability(conclusions_table(progress=progress), stability_chart())
