"""Rainflow cycle counting that streams: a log of any length counted in chunks, memory bounded.

The algorithm is the four-point rainflow method (Amzallag et al. 1994; the one ``fatpack`` implements),
which closes the same full cycles as ASTM E1049-85 §5.4.4's three-point method. What neither closes —
the **residue**, a sequence of reversals that first diverges and then converges — is counted as
**half cycles**, each pair of consecutive residue reversals one half cycle (count 0.5), as ASTM
E1049 §5.4.4 does with the ranges left at the end. With that treatment the result equals ASTM's on
every sequence without equal ranges (tested against the ``rainflow`` package, an ASTM implementation,
and against ``fatpack``'s full cycles and residue).

Streaming: :class:`RainflowCounter` keeps between chunks only the pending turning-point candidate and
the residue stack (its length grows with the number of distinct load levels of a diverging history,
tens of reversals for a stationary log), so counting a log in chunks gives exactly the cycles of
counting it whole, in the same order. The loop is compiled (numba): both libraries count in
interpreted Python, about 0.8–0.9 M samples/s on a noisy torque log (docs/decisions.md "Rainflow
counting"), twenty times below what a day of 1 kHz logs needs.

Turning points: the first sample, every sample where the direction changes (a plateau of equal
samples is one point), and the last sample. NaN is refused by the caller.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit


@njit(cache=True, nogil=True, inline="always")
def _close_cycles(stack, n_stack, cyc_from, cyc_to, n_cyc):  # pragma: no cover - compiled
    """The four-point rule on the top of the reversal stack: while the inner range of the last four
    reversals is no larger than its neighbours, it is a cycle, and its two reversals leave the stack."""
    while n_stack >= 4:
        s0 = stack[n_stack - 4]
        s1 = stack[n_stack - 3]
        s2 = stack[n_stack - 2]
        s3 = stack[n_stack - 1]
        inner = abs(s2 - s1)
        if inner <= abs(s1 - s0) and inner <= abs(s3 - s2):
            cyc_from[n_cyc] = s1
            cyc_to[n_cyc] = s2
            n_cyc += 1
            stack[n_stack - 3] = s3
            n_stack -= 2
        else:
            break
    return n_stack, n_cyc


@njit(cache=True, nogil=True)
def _count_chunk(x, stack, n_stack, state, cyc_from, cyc_to):  # pragma: no cover - compiled
    """Feed ``x``; state = [pending value, direction (-1, 0, 1), started (0/1)]. Returns (n_stack, n_cycles)."""
    last = state[0]
    direction = state[1]
    started = state[2]
    n_cyc = 0
    for v in x:
        if started == 0.0:
            stack[n_stack] = v
            n_stack += 1
            last = v
            started = 1.0
            continue
        if v == last:
            continue
        d = 1.0 if v > last else -1.0
        if direction == 0.0 or d == direction:
            direction = d
            last = v
            continue
        # ``last`` was a reversal: push it and close what it closes
        stack[n_stack] = last
        n_stack += 1
        n_stack, n_cyc = _close_cycles(stack, n_stack, cyc_from, cyc_to, n_cyc)
        direction = d
        last = v
    state[0] = last
    state[1] = direction
    state[2] = started
    return n_stack, n_cyc


@njit(cache=True, nogil=True)
def _close(stack, n_stack, cyc_from, cyc_to):  # pragma: no cover - compiled
    """The four-point rule once more after the final reversal was pushed."""
    return _close_cycles(stack, n_stack, cyc_from, cyc_to, 0)


@dataclass
class Cycles:
    """Counted cycles: each from one load to another (``start`` → ``end``), ``count`` 1 or 0.5."""

    start: np.ndarray
    end: np.ndarray
    count: np.ndarray

    @property
    def range(self) -> np.ndarray:
        return np.abs(self.end - self.start)

    @property
    def mean(self) -> np.ndarray:
        return 0.5 * (self.start + self.end)

    def __len__(self) -> int:
        return int(self.count.size)

    @staticmethod
    def concatenate(parts: list["Cycles"]) -> "Cycles":
        if not parts:
            return Cycles(np.empty(0), np.empty(0), np.empty(0))
        return Cycles(*(np.concatenate([getattr(p, f) for p in parts]) for f in ("start", "end", "count")))


class RainflowCounter:
    """Count a load history fed in chunks: :meth:`feed` returns the full cycles each chunk closes,
    :meth:`finish` the cycles the last reversal closes and the residue's half cycles.

    >>> c = RainflowCounter()
    >>> full = c.feed(np.array([-2., 1., -3., 5., -1., 3., -4., 4., -2.]))
    >>> rest = c.finish()
    >>> sorted(zip(Cycles.concatenate([full, rest]).range, Cycles.concatenate([full, rest]).count))[:3]
    [(3.0, 0.5), (4.0, 0.5), (4.0, 1.0)]
    """

    def __init__(self) -> None:
        self._stack = np.empty(16)
        self._n = 0
        self._state = np.zeros(3)
        self._finished = False
        self.samples = 0

    @property
    def residue(self) -> np.ndarray:
        """The reversals not closed so far (after :meth:`finish`: the residue whose half cycles it counted)."""
        return self._stack[:self._n].copy()

    def feed(self, x: np.ndarray) -> Cycles:
        if self._finished:
            raise RuntimeError("the counter has finished")
        x = np.ascontiguousarray(x, dtype=np.float64)
        need = self._n + x.size + 2
        if self._stack.size < need:  # never more reversals than samples: grown only as far as a chunk needs
            grown = np.empty(max(need, 2 * self._stack.size))
            grown[:self._n] = self._stack[:self._n]
            self._stack = grown
        cap = (self._n + x.size) // 2 + 1
        cyc_from, cyc_to = np.empty(cap), np.empty(cap)
        self._n, n_cyc = _count_chunk(x, self._stack, self._n, self._state, cyc_from, cyc_to)
        self.samples += x.size
        if self._stack.size > 4 * max(self._n, 16):  # a long chunk's room given back
            self._stack = self._stack[:max(2 * self._n, 16)].copy()
        return Cycles(cyc_from[:n_cyc], cyc_to[:n_cyc], np.ones(n_cyc))

    def finish(self) -> Cycles:
        """Push the pending last point, close what it closes, and count the residue as half cycles."""
        if self._finished:
            raise RuntimeError("the counter has finished")
        self._finished = True
        if self._state[2] and self._state[1] != 0.0:
            if self._stack.size < self._n + 1:
                self._stack = np.concatenate([self._stack, np.empty(self._n + 1 - self._stack.size)])
            self._stack[self._n] = self._state[0]
            self._n += 1
        cap = self._n // 2 + 1
        cyc_from, cyc_to = np.empty(cap), np.empty(cap)
        self._n, n_cyc = _close(self._stack, self._n, cyc_from, cyc_to)
        res = self._stack[:self._n]
        full = Cycles(cyc_from[:n_cyc], cyc_to[:n_cyc], np.ones(n_cyc))
        half = Cycles(res[:-1].copy(), res[1:].copy(), np.full(max(res.size - 1, 0), 0.5))
        return Cycles.concatenate([full, half])


def count_cycles(x: np.ndarray, chunk: int | None = None) -> Cycles:
    """Every cycle of ``x`` (full and half), counted whole or in chunks of ``chunk`` samples."""
    counter = RainflowCounter()
    step = x.size if not chunk else int(chunk)
    parts = [counter.feed(x[i:i + step]) for i in range(0, x.size, max(step, 1))]
    parts.append(counter.finish())
    return Cycles.concatenate(parts)
