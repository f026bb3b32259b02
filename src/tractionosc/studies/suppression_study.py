"""The suppression strategies as the report compares them (issues 11 and 25): each strategy off and on in the
scenarios its targets name (the rows of :func:`.suppression.comparison` with the figures by nature, the driven
wheels' torque and its spectrum off and on), each strategy's robustness to model error
(:func:`.suppression.robustness`), and the trade-off front over the damper's gain (:func:`.suppression.front`)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable

import numpy as np

from ..bus.layout import WHEELS
from .suppression import STRATEGY_SCENARIOS, comparison, front, robustness

#: What the report compares: each strategy in the scenarios its targets name (``tractionosc suppress`` runs every
#: strategy in every scenario).
CASES = (("active_damping", "turn-accel-dry"), ("active_damping", "turn-accel-ice"), ("active_damping", "turn-regen-ice"),
         ("active_damping", "max-accel-slip"), ("active_damping", "tcs-slip"), ("traction_control", "tcs-slip"),
         ("regen_limiter", "turn-regen-ice"), ("regen_limiter", "accel-complex-brake"),
         ("inertia_decoupling", "straight-part-pedal"), ("inertia_decoupling", "turn-part-pedal-dry"),
         ("combined", "tip-in-out-dry"))
#: The cases whose figures by nature the report gives (each costs about 1.7 s more: the flat-road runs, the zones'
#: and the run's linearisations; ``tractionosc suppress`` gives them for every case): the slip controller against
#: the limit cycle it removes, the damper on a forced and on a transient oscillation, and issue 25's strategies.
NATURE_CASES = (("traction_control", "tcs-slip"), ("active_damping", "turn-accel-dry"),
                ("active_damping", "turn-regen-ice"), ("inertia_decoupling", "straight-part-pedal"),
                ("inertia_decoupling", "turn-part-pedal-dry"), ("combined", "tip-in-out-dry"))
#: The spectra leave out the first second of a run (the start transient) and average segments of 1,024 samples.
SPECTRUM_AFTER = 1.0
SEGMENT = 1024


@dataclass(frozen=True)
class Trace:
    """The driven wheels' torque of one run and its Welch PSD (mean removed, after :data:`SPECTRUM_AFTER`)."""

    time: np.ndarray
    torque: np.ndarray  #: [sample, driven wheel] [N·m]
    f: np.ndarray
    psd: np.ndarray  #: [driven wheel, frequency] [(N·m)²/Hz]


@dataclass(frozen=True)
class BeforeAfter:
    strategy: str
    scenario: str
    wheels: tuple[str, ...]  #: the driven wheels' names
    off: Trace
    on: Trace


@dataclass(frozen=True)
class SuppressionStudy:
    rows: list[dict[str, Any]]  #: the comparison rows of every case of :data:`CASES` (:data:`NATURE_CASES` by nature)
    before_after: list[BeforeAfter]
    robustness: list[dict[str, Any]]  #: every strategy's :func:`.suppression.robustness` rows
    front: list[dict[str, Any]]  #: :func:`.suppression.front`: reduction, speed loss and reserve over the gain


def trace(ds, wheels: list[int]) -> Trace:
    """The torque of ``wheels`` (columns) of a run and its spectra."""
    from scipy.signal import welch

    t = ds["time"].values
    fs = 1.0 / float(np.median(np.diff(t)))
    torque = ds["wheel_torque"].values[:, wheels]
    keep = t >= t[0] + SPECTRUM_AFTER
    spectra = [welch(x[keep] - x[keep].mean(), fs=fs, nperseg=min(SEGMENT, int(keep.sum()))) for x in torque.T]
    return Trace(t, torque, spectra[0][0], np.array([p for _, p in spectra]))


def suppression_study(progress: Callable[[str], None] | None = None) -> SuppressionStudy:
    """Every case of :data:`CASES` and every strategy's robustness; ``progress(label)`` after each."""
    rows, pictures = [], []
    for strategy, sid in CASES:
        found, off, on = comparison(sid, strategy, natures=(strategy, sid) in NATURE_CASES)
        rows += found
        driven = sorted(set(off.twin.layout.motor_wheels))
        pictures.append(BeforeAfter(strategy, sid, tuple(WHEELS[w] for w in driven), trace(off.ds, driven),
                                    trace(on.ds, driven)))
        if progress:
            progress(f"{strategy} {sid}")
    robust = []
    for strategy in STRATEGY_SCENARIOS:
        robust += robustness(strategy, progress=(lambda v, s: progress(f"robustness {v} {s}")) if progress else None)
    points = front(progress=(lambda s, name: progress(f"front {name} {s}")) if progress else None)
    return SuppressionStudy(rows, pictures, robust, points)
