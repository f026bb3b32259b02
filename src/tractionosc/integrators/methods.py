"""The table of integration methods: what the engine, the twin, the step-size controller and the tests know of each.

Row ``i`` is the method the loop (:mod:`.loop`) runs for ``method == i``: its step, error estimate and dense
output are that branch of the loop, compiled inside each generated model module with the model's functions (a
call per stage would cost more than the stage on a small model: ``docs/decisions.md``, "Solvers as parts").
The columns here are the one place the engine (:mod:`tractionosc.simulate.solvers`), the loop's step-size
control (``ORDER``, ``PI_BETA``, written by :mod:`.assembly`) and the tests read a method's order, cost and kind.
"""
from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Method:
    """One row of the table."""

    name: str
    order: int  #: of the solution: the step-size controller's exponent 1/order
    stages: int  #: right-hand-side evaluations inside the step (the one at the new point, f1, not counted)
    stiff: bool  #: linearly implicit (uses the Jacobian): for stiff models
    adaptive: bool  #: has an error estimate; without one the method runs at a fixed step
    pi_beta: float  #: the PI controller's β (0: plain I control)
    summary: str

    @property
    def evaluations(self) -> int:
        """Right-hand-side evaluations per step, f1 included (first same as last: f1 is the next step's f0)."""
        return self.stages + 1


METHODS: tuple[Method, ...] = (
    Method("dopri5", order=5, stages=5, stiff=False, adaptive=True, pi_beta=0.04,
           summary="explicit 5(4), adaptive, first same as last, 4th-order dense output (Hairer)"),
    Method("rk4", order=4, stages=3, stiff=False, adaptive=False, pi_beta=0.0,
           summary="classical explicit, fixed step, cubic Hermite dense output"),
    Method("ros2", order=2, stages=1, stiff=True, adaptive=True, pi_beta=0.0,
           summary="linearly implicit Rosenbrock-W 2(1), L-stable, cubic Hermite dense output (Verwer et al.)"),
)

INDEX = {m.name: i for i, m in enumerate(METHODS)}


def method(name: str) -> Method:
    """The row called ``name`` (a KeyError otherwise: callers check names against :data:`INDEX` first)."""
    return METHODS[INDEX[name]]
