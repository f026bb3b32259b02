"""The integration loop's text, for a generated model module to compile against its own functions.

numba resolves a compiled function's globals in its own module, and a function that takes compiled functions
as arguments is not cached on disk; so the loop (:mod:`.loop`), which calls the model's ``rhs_work``, ``rhs``,
``jac``, ``events`` and ``ecu``, is compiled inside each generated model module: :func:`loop_source` is its text
headed by the columns of the table of methods it reads (:data:`.methods.METHODS`). The helpers that call no
model code (:mod:`.kernels`) are imported by that text, compiled once and cached.
"""
from __future__ import annotations

from functools import lru_cache
from pathlib import Path

from ..codegen import source_stamp
from . import loop, methods


def _columns() -> str:
    """The table's columns the loop reads, row i for its branch ``method == i``."""
    rows = methods.METHODS
    orders = ", ".join(f"{float(m.order)!r}" for m in rows)
    betas = ", ".join(f"{float(m.pi_beta)!r}" for m in rows)
    return f"ORDER = np.array([{orders}])\nPI_BETA = np.array([{betas}])\n\n\n"


@lru_cache(maxsize=1)
def loop_source() -> str:
    """The text appended to a generated model module. A stamp of the loop and of every module it imports heads
    it: numba's cache of a generated module does not notice changes in the modules it calls, so a changed
    helper must give the generated module a new name."""
    header = f"# the integration loop, {source_stamp(loop.__name__)}\nimport numpy as np\n"
    return header + _columns() + Path(loop.__file__).read_text(encoding="utf-8")
