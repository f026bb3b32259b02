"""The table of integration methods: what the engine, the twin, the step-size controller and the tests know of each.

Row ``i`` is the method the loop's copy ``integrate_<name>`` runs (:mod:`.assembly` generates one copy per row,
the row's step pasted in: :mod:`.tableau`). Each row is the file of its method in :mod:`.steps`; adding a method
is that file and its line here. The columns are the one place the engine (:mod:`tractionosc.simulate.solvers`),
the loop's step-size control (``ORDER``, ``PI_BETA``, written by :mod:`.assembly`) and the tests read a method's
order, cost and kind.
"""
from __future__ import annotations

from .method import Method
from .steps import dopri5, rk4, ros2

METHODS: tuple[Method, ...] = (dopri5.METHOD, rk4.METHOD, ros2.METHOD)

INDEX = {m.name: i for i, m in enumerate(METHODS)}


def method(name: str) -> Method:
    """The row called ``name`` (a KeyError otherwise: callers check names against :data:`INDEX` first)."""
    return METHODS[INDEX[name]]
