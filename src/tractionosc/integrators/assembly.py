"""The integration loop's text, for a generated model module to compile against its own functions.

numba resolves a compiled function's globals in its own module, and a function that takes compiled functions
as arguments is not cached on disk; so the parts that call the model's ``rhs_work``, ``rhs``, ``jac``,
``events`` and ``ecu`` — the loop (:mod:`.loop`), event location (:mod:`.event_location`) and the control
unit's clock (:mod:`.clock`) — are compiled inside each generated model module: :func:`loop_source` joins their
sources with the imports of the methods' functions and the dispatch by method index, both written from
:data:`.methods.METHODS`. The methods (:mod:`.dopri5`, …), step-size control (:mod:`.step_control`) and the
helpers (:mod:`.kernels`) call no model code: they are imported by that text, compiled once and cached.

Each compiled function that calls the model carries a copy of the model's machine code (numba links callees
into their callers), so there are as few of them as the parts allow: a bus chain's cold start is mostly these.
"""
from __future__ import annotations

from functools import lru_cache
from pathlib import Path

from ..codegen import source_stamp
from . import clock, event_location, loop, methods

#: the model-calling parts, in the order their text is joined
PARTS = (event_location, clock, loop)

#: each method's functions, in the order of their dispatch arguments (see :mod:`.methods`)
FUNCTIONS = {"begin": "h, y, f0, K, J, W", "stage": "s, h, y, f0, K, ytmp", "absorb": "s, h, K, W",
             "solution": "h, y, f0, K, y1", "error": "h, f0, K, f1, err", "dense": "h, y, y1, f0, f1, K, R"}


def _dispatch() -> str:
    """Imports of the methods' functions, their dispatch by method index and the per-method constants."""
    rows = methods.METHODS
    lines = [f"from {m.module.__name__} import " + ", ".join(f"{m.name}_{f}" for f in FUNCTIONS) for m in rows]
    column = {"ORDER": [float(m.order) for m in rows], "PI_BETA": [float(m.pi_beta) for m in rows],
              "STAGES": [m.stages for m in rows], "STIFF": [m.stiff for m in rows]}
    lines += [""] + [f"{name} = np.array({values!r})" for name, values in column.items()]
    lines.append(f"STAGE_ROWS = {max(m.stage_rows for m in rows)}")
    for fn, args in FUNCTIONS.items():
        lines += ["", "", "@nb.njit(cache=True)", f"def {fn}(method, {args}):"]
        for i, m in enumerate(rows[:-1]):
            lines += [f"    if method == {i}:", f"        return {m.name}_{fn}({args})"]
        lines.append(f"    return {rows[-1].name}_{fn}({args})")
    return "\n".join(lines) + "\n\n\n"


@lru_cache(maxsize=1)
def loop_source() -> str:
    """The text appended to a generated model module. A stamp of the modules it copies or imports, and of every
    module they import, heads it: numba's cache of a generated module does not notice changes in the modules it
    calls, so a changed part or method must give the generated module a new name."""
    modules = [m.module for m in methods.METHODS] + list(PARTS)
    stamp = "".join(source_stamp(mod.__name__) for mod in modules)
    header = f"# the integration loop, {stamp}\nimport numba as nb\nimport numpy as np\n"
    texts = "".join(Path(mod.__file__).read_text(encoding="utf-8") + "\n\n" for mod in PARTS)
    return header + _dispatch() + texts
