"""The Magic Formula as compiled scalar functions of a coefficient *vector* (for the bus twin).

:attr:`MagicFormulaTire.compiled` bakes a file's coefficients into the machine code; the bus twin
needs one compiled function for every file and road friction, so here the same equations of
:mod:`.formulas` are taken with every coefficient as a SymPy symbol, printed by
:mod:`tractionosc.codegen` as numba functions reading ``c[j]`` (the order of
:data:`COEFFICIENT_ORDER`). The printed text is shipped as :mod:`.mf_kernel` (so importing the twin
generates nothing and writes nothing; numba compiles it on first call and caches it); a test checks it is
what :func:`kernel_source` prints now, and ``python -m tractionosc.laws.pacejka.kernel`` rewrites it after a
change of the formulas.

Functions of the generated module (all ``njit``; ``y = (kappa, alpha, gamma, fz)``; ``out`` length 2):

``mf_combined(y, c, out)``  combined-slip ``(Fx, Fy)`` (4.E50–4.E67)
``mf_pure(y, c, out)``      pure-slip ``(Fx0, Fy0)`` (4.E9–4.E30)
``mf_relax(y, c, out)``     relaxation lengths ``(σκ, σα)`` in m
``mf_stiffness(y, c, out)`` slip stiffnesses ``(K_xκ, K_yα)`` in N and N/rad (4.E15, 4.E25)
``mf_combined4(y, c, out, t)``, ``mf_pure4(y, c, out, t)``  the same forces at four points at once (the twin's
                            four wheels): ``y[4*i + k]`` input ``i`` of point ``k``, ``out[4*j + k]``, work array
                            ``t`` of :data:`LANE_WORK` floats; their ``atan``/``sin``/``cos``/``exp`` are computed
                            four at a time (:func:`tractionosc.codegen.lane_function`, :mod:`tractionosc.vecmath`)

They assume ``fz > 0`` and the file's own side (TYRESIDE); callers handle ``fz <= 0`` and mirroring.

The four-point functions are compiled with ``cache=False``: which vector functions they call depends on the
machine (:data:`tractionosc.vecmath.BACKEND`), so they are compiled into the twin's generated module, whose
name carries the backend, and never cached on their own.
"""

from __future__ import annotations

from pathlib import Path
from types import ModuleType
from typing import Mapping

import numpy as np
import sympy as sp

from ...symbolic.namespaces import SYMPY
from . import formulas as mf

COEFFICIENT_ORDER: tuple[str, ...] = tuple(mf.SCALING) + tuple(mf.COEFFICIENTS)
_VARS = tuple(sp.Symbol(n, real=True) for n in ("kappa", "alpha", "gamma", "fz"))


def coefficient_vector(c: Mapping[str, float]) -> np.ndarray:
    """The coefficient mapping of :func:`.formulas.coefficient_set` as the vector the kernel reads."""
    return np.array([float(c[name]) for name in COEFFICIENT_ORDER])


def kernel_source() -> str:
    """Python source of the compiled Magic Formula kernel over a coefficient vector, generated from the SymPy
    formulas."""
    from ...codegen import HEADER, lane_function, numba_function

    c = {name: sp.Symbol(f"c_{name}", real=True) for name in COEFFICIENT_ORDER}
    c_syms = [c[name] for name in COEFFICIENT_ORDER]
    kappa, alpha, gamma, fz = _VARS
    dummy_t = sp.Symbol("t_unused")
    combined = [mf.fx_combined(kappa, alpha, fz, gamma, c, SYMPY), mf.fy_combined(kappa, alpha, fz, gamma, c, SYMPY)]
    pure = [mf.fx_pure(kappa, fz, gamma, c, SYMPY), mf.fy_pure(alpha, fz, gamma, c, SYMPY)]
    relax = [mf.relaxation_length_x(fz, c, SYMPY), mf.relaxation_length_y(fz, gamma, c, SYMPY)]
    stiffness = [mf.kx(fz, c, SYMPY), mf.ky(fz, gamma, c, SYMPY)]
    header = HEADER.replace("SymPy definitions; do not edit",
                            "the Magic Formula equations of laws/pacejka/formulas.py; do not edit:\n"
                            "# regenerate with `python -m tractionosc.laws.pacejka.kernel`")
    parts = [header.replace("import numba\n", "import numba\n\nfrom tractionosc.vecmath import atan4, cos4, exp4, sin4"
                                               "  # noqa: F401\n", 1)]
    for name, exprs in (("mf_combined", combined), ("mf_pure", pure), ("mf_relax", relax),
                        ("mf_stiffness", stiffness)):
        parts.append(numba_function(name, "y, p, out", exprs, "out", None, _VARS, c_syms, dummy_t))
    work = 0
    for name, exprs in (("mf_combined4", combined), ("mf_pure4", pure)):
        text, size = lane_function(name, "y, p, out, t", exprs, _VARS, c_syms, cache=False)
        parts.append(text)
        work = max(work, size)
    parts.insert(1, f"#: work-array length of the four-point functions\nLANE_WORK = {work}\n\n\n")
    return "".join(parts)


SHIPPED = Path(__file__).with_name("mf_kernel.py")


def kernel() -> ModuleType:
    """The kernel module (:mod:`.mf_kernel`, the shipped text of :func:`kernel_source`)."""
    from . import mf_kernel

    return mf_kernel


if __name__ == "__main__":
    SHIPPED.write_text(kernel_source())
    print(f"wrote {SHIPPED}")
