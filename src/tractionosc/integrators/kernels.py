"""The integration loop's helpers that call no model code: error norm, dense output, samples, a linear solve.

Every method leaves its dense output on an accepted step ``[t, t + h]`` as five coefficient rows ``R`` of one
form, Hairer's continuous extension (*Solving ODEs I*, 2nd ed., §II.6, CONTD5)::

    y(t + θh) = R0 + θ (R1 + (1 − θ) (R2 + θ (R3 + (1 − θ) R4)))

with R0 = y, R1 = y₁ − y, R2 = h f₀ − R1, R3 = R1 − h f₁ − R2: with R4 = 0 this is the cubic Hermite
interpolant of the end points and their derivatives (:func:`hermite_coefficients`, the dense output of the
methods without one of their own); Dormand–Prince's fourth-order extension adds R4. So the samples, the event location and the
control unit's ticks inside a step interpolate one way whatever the method.
"""
import math

import numba as nb

DENSE_ROWS = 5


@nb.njit(cache=True, _nrt=False)
def rms_norm(e, y0, y1, rtol, atol):
    """Hairer's weighted RMS norm of the error estimate ``e``, scaled by the larger of |y₀|, |y₁|."""
    s = 0.0
    n = e.shape[0]
    for i in range(n):
        sc = atol + rtol * max(abs(y0[i]), abs(y1[i]))
        s += (e[i] / sc) ** 2
    return math.sqrt(s / n)


@nb.njit(cache=True, _nrt=False)
def hermite_coefficients(h, y0, y1, f0, f1, R):
    """The dense-output rows of the cubic Hermite interpolant (R4 = 0; see the module docstring)."""
    for i in range(y0.shape[0]):
        R[0, i] = y0[i]
        R[1, i] = y1[i] - y0[i]
        R[2, i] = h * f0[i] - R[1, i]
        R[3, i] = R[1, i] - h * f1[i] - R[2, i]
        R[4, i] = 0.0


@nb.njit(cache=True, _nrt=False)
def interpolate(t, h, R, tq, out):
    """The dense output of the step ``[t, t + h]`` at ``tq`` into ``out``."""
    theta = (tq - t) / h
    t1 = 1.0 - theta
    for i in range(R.shape[1]):
        out[i] = R[0, i] + theta * (R[1, i] + t1 * (R[2, i] + theta * (R[3, i] + t1 * R[4, i])))


@nb.njit(cache=True, _nrt=False)
def write_samples(t, h, R, t_stop, t0s, dt, k, out_t, out_y):
    """Write every due sample ``t0s + k·dt`` in [t, t_stop] straight into ``out_y`` (the interpolant inlined: this
    loop runs once per output sample and dominates the cost of long, densely sampled runs); the next index."""
    n_out = out_t.shape[0]
    n = R.shape[1]
    limit = t_stop + 1e-12 * max(1.0, abs(t_stop))
    inv_h = 1.0 / h
    while k < n_out:
        ts = t0s + k * dt
        if ts > limit:
            break
        if ts < t:
            ts = t
        th = (ts - t) * inv_h
        t1 = 1.0 - th
        out_t[k] = ts
        for i in range(n):
            out_y[k, i] = R[0, i] + th * (R[1, i] + t1 * (R[2, i] + th * (R[3, i] + t1 * R[4, i])))
        k += 1
    return k


@nb.njit(cache=True, _nrt=False)
def lu_solve_inplace(A, b):
    """Solve A x = b by Gaussian elimination with partial pivoting (A, b overwritten; x in b); False if singular."""
    n = b.shape[0]
    for col in range(n):
        piv = col
        big = abs(A[col, col])
        for r in range(col + 1, n):
            if abs(A[r, col]) > big:
                big = abs(A[r, col])
                piv = r
        if big == 0.0:
            return False
        if piv != col:
            for c in range(n):
                A[col, c], A[piv, c] = A[piv, c], A[col, c]
            b[col], b[piv] = b[piv], b[col]
        for r in range(col + 1, n):
            m = A[r, col] / A[col, col]
            if m != 0.0:
                for c in range(col, n):
                    A[r, c] -= m * A[col, c]
                b[r] -= m * b[col]
    for r in range(n - 1, -1, -1):
        s = b[r]
        for c in range(r + 1, n):
            s -= A[r, c] * b[c]
        b[r] = s / A[r, r]
    return True
