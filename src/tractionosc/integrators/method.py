"""What the engine, the twin, the step-size controller and the tests know of an integration method: one row of
the table (:data:`tractionosc.integrators.methods.METHODS`), with its step's text for the loop."""
from __future__ import annotations

from dataclasses import dataclass

from .tableau import StepText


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
    step: StepText  #: its setup, trial step and dense-output text in the loop (:mod:`.tableau`)

    @property
    def evaluations(self) -> int:
        """Right-hand-side evaluations per step, f1 included (first same as last: f1 is the next step's f0)."""
        return self.stages + 1
