"""Math namespaces, so that each law's formula is written once and evaluated symbolically or numerically.

A formula is a Python function ``formula(x, params, xp)`` that only uses the attributes of ``xp``
listed here. Called with :data:`SYMPY` and SymPy symbols it returns a SymPy expression (for
analysis and for code generation); called with :data:`NUMPY` and arrays it returns arrays. The
test suite checks both give the same numbers.

``unless_zero(x, if_zero, otherwise)`` is ``if_zero`` where ``x == 0`` and ``otherwise`` elsewhere: for a term
that is *exactly* ``if_zero`` when a coefficient vanishes, so that compiled code skips its transcendental calls
(a SymPy ``Piecewise``, printed as a conditional expression; collapsed when ``x`` is a number).
"""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import sympy as sp


def _sympy_unless_zero(x, if_zero, otherwise):
    return sp.Piecewise((if_zero, sp.Eq(x, 0)), (otherwise, True))


def _numpy_unless_zero(x, if_zero, otherwise):
    if np.ndim(x) == 0:
        return if_zero if x == 0 else otherwise
    return np.where(np.asarray(x) == 0, if_zero, otherwise)


SYMPY = SimpleNamespace(
    name="sympy",
    sin=sp.sin, cos=sp.cos, tan=sp.tan, exp=sp.exp, log=sp.log, sqrt=sp.sqrt,
    abs=sp.Abs, sign=sp.sign, tanh=sp.tanh, atan=sp.atan, atan2=sp.atan2,
    minimum=lambda a, b: sp.Min(a, b), maximum=lambda a, b: sp.Max(a, b),
    unless_zero=_sympy_unless_zero,
    pi=sp.pi,
)

NUMPY = SimpleNamespace(
    name="numpy",
    sin=np.sin, cos=np.cos, tan=np.tan, exp=np.exp, log=np.log, sqrt=np.sqrt,
    abs=np.abs, sign=np.sign, tanh=np.tanh, atan=np.arctan, atan2=np.arctan2,
    minimum=np.minimum, maximum=np.maximum,
    unless_zero=_numpy_unless_zero,
    pi=math.pi,
)
