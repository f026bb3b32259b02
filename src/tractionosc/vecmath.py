"""Four-lane ``atan``, ``sin``, ``cos`` and ``exp`` for compiled code: glibc's vector math library where it can.

The bus twin evaluates the Magic Formula of its four wheels together (:func:`tractionosc.codegen.lane_function`);
its 52 ``atan`` and 28 ``sin``/``cos`` an evaluation were half of the run time as scalar calls. glibc's
``libmvec`` (the vector variants GCC calls for ``#pragma omp simd``, x86-64 AVX2 ``_ZGVdN4v_*``, ``atan`` since
glibc 2.35) computes four at the throughput of about one: measured here 3.0 against 8.7 ns an ``atan``, 1.8 against
5.6 ns a ``sin`` (docs/decisions.md, "The Magic Formula four wheels at a time"). Its results are within 4 ulp
(glibc manual, "Known Maximum Errors in Math Functions"; measured ≤ 3 ulp from the scalar functions), not
bit-identical to the scalar ``libm``.

Each function takes two float64 arrays and writes ``f(src[0:4])`` into ``dst[0:4]`` (``dst`` may be ``src``); the
caller passes slices of a work array. Where ``libmvec`` or AVX2 is missing (macOS, Windows, aarch64, old glibc)
or ``TRACTIONOSC_NO_LIBMVEC`` is set (or numba's JIT is disabled, or it compiles for another CPU than this
one: ``NUMBA_CPU_NAME``/``NUMBA_CPU_FEATURES``), they are loops over numba's scalar ``math`` functions — same results as
the scalar kernels, slower. :data:`BACKEND` says which; it is part of the twin's compiled-code stamp, so a cache
built with one is never loaded with the other.
"""

from __future__ import annotations

import ctypes.util
import math
import os

import numba as nb

LANES = 4
_SYMBOLS = {"atan": "_ZGVdN4v_atan", "sin": "_ZGVdN4v_sin", "cos": "_ZGVdN4v_cos", "exp": "_ZGVdN4v_exp"}


def _libmvec_available() -> bool:
    """``libmvec`` loaded into LLVM's symbol table with every function needed, on a CPU with AVX2."""
    if os.environ.get("TRACTIONOSC_NO_LIBMVEC") or nb.config.DISABLE_JIT:  # an intrinsic cannot run as Python
        return False
    # The <4 x double> argument travels in ymm0 only if numba compiles for a CPU with AVX: for the host, not for
    # NUMBA_CPU_NAME=generic (portable caches), where LLVM would split it over two xmm registers.
    if nb.config.CPU_NAME is not None or nb.config.CPU_FEATURES is not None:
        return False
    try:
        import llvmlite.binding as llvm

        if "+avx2" not in llvm.get_host_cpu_features().flatten().split(","):
            return False
        path = "libmvec.so.1"  # glibc's soname; asking ldconfig (find_library) costs a subprocess
        try:
            library = ctypes.CDLL(path)
        except OSError:
            path = ctypes.util.find_library("mvec")
            if path is None:
                return False
            library = ctypes.CDLL(path)
        if not all(hasattr(library, name) for name in _SYMBOLS.values()):
            return False
        llvm.load_library_permanently(path)
    except (OSError, RuntimeError, AttributeError):
        return False
    return True


BACKEND = "libmvec-avx2" if _libmvec_available() else "scalar"


def _vector_call(symbol: str):
    """An intrinsic ``f(src, dst)``: one call of the AVX2 vector function ``symbol`` on ``src[0:4]``."""
    from llvmlite import ir
    from numba import types
    from numba.core import cgutils
    from numba.extending import intrinsic

    @intrinsic
    def call(typingctx, src, dst):
        # four consecutive doubles are loaded from the data pointer: only contiguous float64 vectors qualify
        if not all(isinstance(a, types.Array) and a.dtype == types.float64 and a.ndim == 1 and a.layout == "C"
                   for a in (src, dst)):
            return None

        def codegen(context, builder, signature, args):
            vec = ir.VectorType(ir.DoubleType(), LANES)
            a = context.make_array(signature.args[0])(context, builder, args[0])
            b = context.make_array(signature.args[1])(context, builder, args[1])
            # the slices are of contiguous 1-D arrays: four doubles at the data pointer, 8-byte aligned
            value = builder.load(builder.bitcast(a.data, vec.as_pointer()), align=8)
            fn = cgutils.get_or_insert_function(builder.module, ir.FunctionType(vec, [vec]), symbol)
            builder.store(builder.call(fn, [value]), builder.bitcast(b.data, vec.as_pointer()), align=8)
            return context.get_dummy_value()

        return types.void(src, dst), codegen

    return call


def _scalar_loop(fn, name: str):
    """``dst[k] = fn(src[k])`` for k < 4, inlined where it is called: the fallback of :func:`_vector_call`."""
    def loop(src, dst):
        for k in range(LANES):
            dst[k] = fn(src[k])

    loop.__name__ = loop.__qualname__ = f"{name}4"
    loop.__doc__ = f"``dst[k] = {name}(src[k])``, k < 4 (scalar libm)."
    return nb.njit(cache=False, inline='always')(loop)


_FUNCTIONS = {"atan": math.atan, "sin": math.sin, "cos": math.cos, "exp": math.exp}
if BACKEND == "libmvec-avx2":
    atan4, sin4, cos4, exp4 = (_vector_call(_SYMBOLS[name]) for name in _FUNCTIONS)
else:
    atan4, sin4, cos4, exp4 = (_scalar_loop(fn, name) for name, fn in _FUNCTIONS.items())
