"""A method's step as text for the loop, generated from its Butcher tableau (explicit Runge–Kutta) or written by
hand (the Rosenbrock method): what :mod:`.assembly` pastes into the loop's copy of that method.

A method is three pieces of text in the loop's own variables (:mod:`.loop` documents them): ``setup``, run once
per run (the method's work arrays), ``trial`` (one trial step from ``t, y, k1 = f(t, y)`` with step ``h``: the
solution ``y1``, ``f_end = f(t + h, y1)``, the error estimate ``err``, ``nfev``/``njac`` counted; ``status = -1``
and ``break`` on a failure), and ``accept`` (after an accepted step: the dense output's coefficients ``r1``…``r5``
where its kind needs them). Text, not compiled functions: a call per stage costs more than the stage on a small
model (``docs/decisions.md``, "Solvers as parts"), while text generated into the loop is the loop as if written
by hand — the coefficients become literals, and the arithmetic is the hand-written loop's, operation for
operation (the runs are bit for bit those of the branches this replaced).

Dense outputs (``kind`` of :func:`.kernels.interpolate`): :data:`HERMITE` (1), the cubic Hermite interpolant of
the step's ends, for any method; :class:`ContinuousExtension` (0), a 4th-order continuous extension in Hairer's
form ``y(t + θh) = r1 + θ(r2 + (1−θ)(r3 + θ(r4 + (1−θ) r5)))`` with ``r5 = h Σ d_j k_j`` (Hairer, Nørsett &
Wanner, *Solving ODEs I*, §II.6, DOPRI5's dense output).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction
from typing import Sequence, Union

Number = Union[float, Fraction, int]

HERMITE = 1


@dataclass(frozen=True)
class StepText:
    """What a method adds to the loop: see the module docstring."""

    setup: str
    trial: str
    accept: str = ""
    dense_kind: int = HERMITE
    imports: str = ""  #: import lines the text needs beyond the loop's own (compiled helpers it calls)


@dataclass(frozen=True)
class ContinuousExtension:
    """Hairer's continuous extension of order 4: the weights ``d`` of ``r5 = h Σ d_j k_j`` over the stages."""

    d: tuple[Number, ...]
    kind: int = 0


@dataclass(frozen=True)
class ExplicitTableau:
    """An explicit Runge–Kutta method: nodes ``c``, the strictly lower triangular ``a``, weights ``b`` and, for an
    embedded pair, ``e = b − b̂`` (the error estimate's weights; None: no estimate, a fixed step). When the last
    stage is taken at ``c = 1`` with ``a``'s last row equal to ``b`` (first same as last, as DOPRI5), that stage
    is the solution and its derivative the next step's first. Rows of :class:`fractions.Fraction` are written
    with their common denominator factored out (``h / 6.0 * (k1 + 2.0 * k2 + …)``), rows of floats term by term
    (``h * (0.075 * k1 + 0.225 * k2)``): each as its method's hand-written code had it."""

    c: tuple[Number, ...]
    a: tuple[tuple[Number, ...], ...]
    b: tuple[Number, ...]
    e: tuple[Number, ...] | None = None

    def __post_init__(self):
        s = len(self.c)
        if len(self.a) != s or len(self.b) != s or (self.e is not None and len(self.e) != s):
            raise ValueError("a tableau's c, a, b and e have one entry per stage")
        for i, row in enumerate(self.a):
            if len(row) != s or any(x != 0 for x in row[i:]):
                raise ValueError(f"row {i} of a is not strictly lower triangular")
            if not math.isclose(float(sum(row)), float(self.c[i]), rel_tol=1e-12, abs_tol=1e-14):
                raise ValueError(f"row {i} of a does not sum to c[{i}]")
        if self.c[0] != 0 or not math.isclose(float(sum(self.b)), 1.0, rel_tol=1e-12):
            raise ValueError("a tableau needs c[0] = 0 and weights b that sum to 1")

    @property
    def fsal(self) -> bool:
        """Whether the last stage is the solution (first same as last)."""
        s = len(self.c)
        return s > 1 and self.c[-1] == 1 and tuple(self.a[-1]) == tuple(self.b) and self.b[-1] == 0

    @property
    def stages(self) -> int:
        """Right-hand-side evaluations inside a step, the one at the new point not counted."""
        return len(self.c) - (2 if self.fsal else 1)

    def order(self, weights: Sequence[Number] | None = None, *, highest: int = 6, tol: float = 1e-12) -> int:
        """The order of the solution with ``weights`` (``b`` unless given; ``b − e`` is the embedded one): the
        highest p ≤ ``highest`` for which every order condition up to p holds within ``tol``."""
        b = self.b if weights is None else tuple(weights)
        order = 0
        for p in range(1, highest + 1):
            if any(abs(float(residual)) > tol for residual in _order_residuals(self.a, b, p)):
                break
            order = p
        return order

    def embedded_weights(self) -> tuple[Number, ...]:
        """``b̂ = b − e``: the weights of the embedded solution the error estimate compares with."""
        if self.e is None:
            raise ValueError("a tableau without an error estimate has no embedded solution")
        return tuple(bi - ei for bi, ei in zip(self.b, self.e))


def _trees(p: int) -> list[tuple]:
    """The rooted trees with ``p`` vertices, each the sorted tuple of its root's subtrees (Butcher's trees)."""
    if p == 1:
        return [()]
    found = set()

    def forests(n, smallest):  # multisets of trees with n vertices in all, in non-decreasing order
        if n == 0:
            yield ()
            return
        for size in range(1, n + 1):
            for tree in _trees(size):
                if (size, tree) >= smallest:
                    for rest in forests(n - size, (size, tree)):
                        yield (tree,) + rest
    for children in forests(p - 1, (0, ())):
        found.add(tuple(sorted(children)))
    return sorted(found)


def _order_residuals(a, b, p: int):
    """``b · Φ(t) − 1/γ(t)`` over the trees t of order p: Φ(t)_i = Π over t's subtrees u of (A Φ(u))_i, the
    density γ(t) = |t| Π γ(u) (Butcher; Hairer, Nørsett & Wanner, *Solving ODEs I*, §II.2, Theorem 2.13)."""
    s = len(b)

    def weight(tree):
        phi = [Fraction(1) if isinstance(b[0], (Fraction, int)) else 1.0] * s
        gamma = 1
        for sub in tree:
            w, g = weight(sub)
            aw = [sum(a[i][j] * w[j] for j in range(s)) for i in range(s)]
            phi = [phi[i] * aw[i] for i in range(s)]
            gamma *= g
        return phi, gamma * (1 + sum(_size(sub) for sub in tree))

    for tree in _trees(p):
        phi, gamma = weight(tree)
        yield sum(b[i] * phi[i] for i in range(s)) - Fraction(1, gamma)


def _size(tree) -> int:
    return 1 + sum(_size(sub) for sub in tree)


def _combination(weights: Sequence[Number], names: Sequence[str]) -> str:
    """``h`` times the weighted sum of the stages ``names`` (zero weights left out)."""
    terms = [(w, name) for w, name in zip(weights, names) if w != 0]
    if not terms:
        raise ValueError("a combination of no stage")
    if all(isinstance(w, (Fraction, int)) for w, _ in terms):
        d = math.lcm(*(Fraction(w).denominator for w, _ in terms))
        scaled = [(Fraction(w) * d, name) for w, name in terms]
        factor = "h" if d == 1 else f"h / {float(d)!r}"
        parts = [f"{name}[i]" if w == 1 else f"{float(w)!r} * {name}[i]" for w, name in scaled]
    else:
        factor = "h"
        parts = [f"{float(w)!r} * {name}[i]" for w, name in terms]
    if len(parts) == 1:
        return f"{factor} * {parts[0]}"
    text = parts[0]
    for part in parts[1:]:  # a − b·k is a + (−b)·k exactly: the same numbers as the signed literal
        text += f" - {part[1:]}" if part.startswith("-") else f" + {part}"
    return f"{factor} * ({text})"


def _time(c: Number) -> str:
    return "t" if c == 0 else ("t + h" if c == 1 else f"t + {float(c)!r} * h")


def explicit_step(tab: ExplicitTableau, dense: ContinuousExtension | None = None) -> StepText:
    """The loop's text of an explicit Runge–Kutta step of ``tab`` (module docstring), with Hermite dense output or
    the continuous extension ``dense``."""
    s = len(tab.c)
    names = ["k1"] + [f"k{j}" for j in range(2, s + 1)]
    if tab.fsal:
        names[-1] = "f_end"
    setup = [f"{name} = np.empty(n)" for name in names[1:] if name != "f_end"]
    trial = []
    for i in range(1, s):
        target = "y1" if tab.fsal and i == s - 1 else "ytmp"
        trial += ["for i in range(n):", f"    {target}[i] = y[i] + {_combination(tab.a[i][:i], names)}",
                  f"rhs_work({_time(tab.c[i])}, {target}, p, {names[i]}, ws)"]
    error = "0.0" if tab.e is None else _combination(tab.e, names)
    if tab.fsal:  # the estimate weighs the last stage, f_end
        trial += ["for i in range(n):", f"    err[i] = {error}"]
    else:  # one loop for the solution and the estimate, as the hand-written steps had it
        trial += ["for i in range(n):", f"    y1[i] = y[i] + {_combination(tab.b, names)}", f"    err[i] = {error}",
                  "rhs_work(t + h, y1, p, f_end, ws)"]
    trial.append(f"nfev += {tab.stages + 1}")
    accept = ""
    if dense is not None:
        if len(dense.d) != len(names):
            raise ValueError("a continuous extension has one weight per stage")
        accept = "\n".join(["for i in range(n):", "    r1[i] = y[i]", "    r2[i] = y1[i] - y[i]",
                            "    r3[i] = h * k1[i] - r2[i]", "    r4[i] = r2[i] - h * f_end[i] - r3[i]",
                            f"    r5[i] = {_combination(dense.d, names)}"])
    return StepText(setup="\n".join(setup), trial="\n".join(trial), accept=accept,
                    dense_kind=dense.kind if dense is not None else HERMITE)
