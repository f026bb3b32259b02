"""Step-size control of the adaptive methods: the error norm, the step after a rejection and the PI controller's
next step (Hairer, Nørsett & Wanner, *Solving ODEs I* (2nd ed.), §II.4: the norm (4.11), the factor bounds, and
the PI controller of Gustafsson with Hairer's β = 0.04 for DOPRI5, eq. (4.13)). Scalar functions inlined into the
loop (``inline='always'``): a call that passes no array costs nothing there; the order and β are the method's row."""

from __future__ import annotations

import math

import numba as nb

SAFETY = 0.9
FAC_MIN, FAC_MAX = 0.2, 10.0


@nb.njit(cache=True, _nrt=False)
def rms_norm(e, y0, y1, rtol, atol):
    """‖e‖ scaled by ``atol + rtol·max(|y0|, |y1|)`` per component, root mean square."""
    s = 0.0
    n = e.shape[0]
    for i in range(n):
        sc = atol + rtol * max(abs(y0[i]), abs(y1[i]))
        s += (e[i] / sc) ** 2
    return math.sqrt(s / n)


@nb.njit(cache=True, inline="always")
def rejected_step(h, enorm, order):
    """The step to retry after a rejected one of error norm ``enorm`` > 1."""
    return h * max(FAC_MIN, SAFETY * enorm ** (-1.0 / order))


@nb.njit(cache=True, inline="always")
def next_step(h, enorm, err_old, order, beta, last_rejected, h_max):
    """The step after an accepted one: PI control on this step's and the last accepted step's error norms (plain
    I control where ``beta`` is 0), never growing right after a rejection, at most ``h_max``."""
    e = max(enorm, 1e-10)
    if beta > 0.0:
        fac = SAFETY * e ** (-(1.0 / order - 0.75 * beta)) * err_old ** beta
    else:
        fac = SAFETY * e ** (-1.0 / order)
    fac = min(FAC_MAX, max(FAC_MIN, fac))
    if last_rejected:
        fac = min(fac, 1.0)
    return min(h * fac, h_max)
