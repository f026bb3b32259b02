"""Math namespaces, so that each law's formula is written once and evaluated symbolically or numerically.

A formula is a Python function ``formula(x, params, xp)`` that only uses the attributes of ``xp``
listed here. Called with :data:`SYMPY` and SymPy symbols it returns a SymPy expression (for
analysis and for code generation); called with :data:`NUMPY` and arrays it returns arrays. The
test suite checks both give the same numbers.
"""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import sympy as sp

SYMPY = SimpleNamespace(
    name="sympy",
    sin=sp.sin, cos=sp.cos, tan=sp.tan, exp=sp.exp, log=sp.log, sqrt=sp.sqrt,
    abs=sp.Abs, sign=sp.sign, tanh=sp.tanh, atan=sp.atan, atan2=sp.atan2, acos=sp.acos,
    minimum=lambda a, b: sp.Min(a, b), maximum=lambda a, b: sp.Max(a, b),
    pi=sp.pi,
)

NUMPY = SimpleNamespace(
    name="numpy",
    sin=np.sin, cos=np.cos, tan=np.tan, exp=np.exp, log=np.log, sqrt=np.sqrt,
    abs=np.abs, sign=np.sign, tanh=np.tanh, atan=np.arctan, atan2=np.arctan2, acos=np.arccos,
    minimum=np.minimum, maximum=np.maximum,
    pi=math.pi,
)
