"""The table of integration methods: one row each, its tableau, step and dense output in a module of its own.

A method's module defines, compiled with numba and calling no model code (``K`` the stage rows, ``J``, ``W`` the
n × n Jacobian and iteration matrix of a linearly implicit method)::

    <name>_begin(h, y, f0, K, J, W) -> solved        before the stages (a Rosenbrock method: W, its first stage)
    <name>_stage(s, h, y, f0, K, ytmp) -> (c, row)  the argument of stage s into ytmp; the loop evaluates
                                                     f(t + c·h, ytmp) into K[row]
    <name>_absorb(s, h, K, W) -> solved              after stage s's evaluation (a Rosenbrock method's solve)
    <name>_solution(h, y, f0, K, y1)                 the solution at t + h
    <name>_error(h, f0, K, f1, err)                  its error estimate (zeros for a method without one), with
                                                     f1 = f(t + h, y1), which the loop evaluates (and which is
                                                     the next step's f0)
    <name>_dense(h, y, y1, f0, f1, K, R)             the five rows of :mod:`.kernels`' common interpolant

``solved`` False means a singular linear system. The loop (:mod:`.loop`) calls the model — its ``rhs_work`` for
the stages and f1, its ``jac`` before a stiff method's step — so the methods are compiled once, cached, and
shared by every model. Adding a method is its module and one row here (:mod:`.assembly` writes the dispatch).
"""
from __future__ import annotations

from dataclasses import dataclass
from types import ModuleType

from . import dopri5, rk4, ros2


@dataclass(frozen=True)
class Method:
    """One row of the table."""

    name: str
    module: ModuleType  #: defines ``<name>_step`` and ``<name>_dense``
    order: int  #: of the solution: the step-size controller's exponent 1/order
    stages: int  #: right-hand-side evaluations inside the step (the one at the new point, f1, not counted)
    stage_rows: int  #: rows of the stage array ``K`` the step uses
    stiff: bool  #: linearly implicit (uses the Jacobian): for stiff models
    adaptive: bool  #: has an error estimate; without one the method runs at a fixed step
    pi_beta: float  #: the PI controller's β (0: plain I control)
    summary: str

    @property
    def evaluations(self) -> int:
        """Right-hand-side evaluations per step, f1 included (first same as last: f1 is the next step's f0)."""
        return self.stages + 1


METHODS: tuple[Method, ...] = (
    Method("dopri5", dopri5, order=5, stages=5, stage_rows=5, stiff=False, adaptive=True, pi_beta=0.04,
           summary="explicit 5(4), adaptive, first same as last, 4th-order dense output (Hairer)"),
    Method("rk4", rk4, order=4, stages=3, stage_rows=3, stiff=False, adaptive=False, pi_beta=0.0,
           summary="classical explicit, fixed step, cubic Hermite dense output"),
    Method("ros2", ros2, order=2, stages=1, stage_rows=2, stiff=True, adaptive=True, pi_beta=0.0,
           summary="linearly implicit Rosenbrock-W 2(1), L-stable, cubic Hermite dense output (Verwer et al.)"),
)

INDEX = {m.name: i for i, m in enumerate(METHODS)}


def method(name: str) -> Method:
    """The row called ``name`` (a KeyError otherwise: callers check names against :data:`INDEX` first)."""
    return METHODS[INDEX[name]]
