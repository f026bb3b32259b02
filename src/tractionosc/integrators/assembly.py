"""The integration loop's text, for a generated model module to compile against its own functions.

numba resolves a compiled function's globals in its own module, and a function that takes compiled functions
as arguments is not cached on disk; so the loop (:mod:`.loop`), which calls the model's ``rhs_work``, ``rhs``,
``jac``, ``events`` and ``ecu``, is compiled inside each generated model module: :func:`loop_source` is its text
headed by the columns of the table of methods it reads (:data:`.methods.METHODS`). The helpers that call no
model code (:mod:`.kernels`) are imported by that text, compiled once and cached.

The loop is written once, ``integrate(method, ...)``, with three placeholders (:data:`MARKERS`) where a method's
setup, trial step and dense-output coefficients go; the text holds one compiled copy per row of the table,
``integrate_<name>``, ``method`` a constant and the row's step text (:mod:`.tableau`: generated from its
tableau, or written by hand) in place of the placeholders, so a model compiles only the methods it runs, each
on its first call (a DP5 run does not compile the Jacobian nor the Rosenbrock step: 3 s less per generated
module, docs/decisions.md "One compiled chain"); ``integrate(method, ...)`` in the text is a plain function
that calls the copy of row ``method``.
"""
from __future__ import annotations

import ast
from functools import lru_cache
from pathlib import Path

from ..codegen import source_stamp
from . import loop, methods


#: The loop's placeholders, each replaced by a piece of the method's text in that method's copy (:mod:`.tableau`).
MARKERS = {"method_setup()": "setup", "method_trial()": "trial", "method_accept()": "accept"}


def _columns() -> str:
    """The table's columns the loop reads, row i for its copy ``integrate_<name>``, and the imports the methods'
    texts need."""
    rows = methods.METHODS
    orders = ", ".join(f"{float(m.order)!r}" for m in rows)
    betas = ", ".join(f"{float(m.pi_beta)!r}" for m in rows)
    kinds = ", ".join(str(int(m.step.dense_kind)) for m in rows)
    imports = sorted({line for m in rows for line in m.step.imports.splitlines() if line.strip()})
    return ("".join(f"{line}\n" for line in imports) + f"ORDER = np.array([{orders}])\nPI_BETA = np.array([{betas}])\n"
            f"DENSE_KIND = np.array([{kinds}])\n\n\n")


def _with_step(body: str, row: methods.Method) -> str:
    """The loop's ``body`` with each placeholder line replaced by the method's text at that line's indentation."""
    out = []
    for line in body.splitlines(keepends=True):
        code = line.split("#", 1)[0].strip()
        if code in MARKERS:
            indent = line[:len(line) - len(line.lstrip())]
            piece = getattr(row.step, MARKERS[code])
            out += [f"{indent}{text}\n" if text.strip() else "\n" for text in piece.splitlines()]
        else:
            out.append(line)
    return "".join(out)


@lru_cache(maxsize=1)
def loop_source() -> str:
    """The text appended to a generated model module. A stamp of the loop and of every module it imports heads
    it: numba's cache of a generated module does not notice changes in the modules it calls, so a changed
    helper must give the generated module a new name."""
    # the modules the methods' texts import are stamped too: a method's helper outside the loop's own imports
    helpers = sorted({line.split()[1] for m in methods.METHODS for line in m.step.imports.splitlines()
                      if line.startswith("from ")} - {loop.__name__})
    stamp = " ".join(source_stamp(name) for name in (loop.__name__, *helpers))
    header = f"# the integration loop, {stamp}\nimport numpy as np\n"
    return header + _columns() + _per_method(Path(loop.__file__).read_text(encoding="utf-8"))


def _per_method(text: str) -> str:
    """``text`` with its compiled ``integrate(method, ...)`` replaced by one compiled copy per method, the
    method fixed in each, and a plain ``integrate`` that calls the copy of its ``method``."""
    tree = ast.parse(text)
    fn = next(node for node in tree.body if isinstance(node, ast.FunctionDef) and node.name == "integrate")
    lines = text.splitlines(keepends=True)
    first = fn.decorator_list[0].lineno - 1 if fn.decorator_list else fn.lineno - 1
    body_start = fn.body[1].lineno - 1 if isinstance(fn.body[0], ast.Expr) else fn.body[0].lineno - 1
    header = "".join(lines[first:fn.lineno - 1])
    body = "".join(lines[body_start:fn.end_lineno])
    params = [a.arg for a in fn.args.args]
    if params[0] != "method":
        raise RuntimeError("the loop's integrate must take the method first")
    rest = ", ".join(params[1:])
    copies = []
    for i, row in enumerate(methods.METHODS):
        copies.append(f"{header}def integrate_{row.name}({rest}):\n"
                      f'    """The loop of the method {row.name} (row {i} of the table)."""\n'
                      f"    method = {i}\n{_with_step(body, row)}")
    names = ", ".join(f"integrate_{row.name}" for row in methods.METHODS)
    dispatch = (f"\n\nINTEGRATORS = ({names},)\n\n\n"
                f"def integrate({', '.join(params)}):\n"
                f'    """The loop of the method ``method`` (a row of the table), compiled on its first call."""\n'
                f"    return INTEGRATORS[method]({rest})\n")
    return "".join(lines[:first]) + "\n\n".join(copies) + dispatch + "".join(lines[fn.end_lineno:])
