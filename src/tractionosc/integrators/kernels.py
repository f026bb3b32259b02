"""The integration loop's helpers that call no model code (:mod:`.loop` is the loop; the methods' coefficients are
their files in :mod:`.steps`, the step-size control :mod:`.step_control`).

Dense output: ``y(t0 + k·sample_dt)`` from Hairer's 4th-order continuous extension (``kind`` 0: DOPRI5's) or the
cubic Hermite interpolant of the step's ends (``kind`` 1: RK4's, ROS2's; :mod:`.tableau`); the loop locates
events on it (Illinois method, ``|Δt| <= 1e-13·max(1, |t|)``). A linear solve for the Rosenbrock method.
Sources: Hairer, Nørsett & Wanner, *Solving ODEs I* (2nd ed.), §II.6 (dense output).
"""

from __future__ import annotations

import numba as nb


@nb.njit(cache=True, _nrt=False)
def hermite(y0, f0, y1, f1, h, theta, out):
    """Cubic Hermite interpolation on [t, t + h] at t + θh."""
    h00 = (1.0 + 2.0 * theta) * (1.0 - theta) ** 2
    h10 = theta * (1.0 - theta) ** 2
    h01 = theta * theta * (3.0 - 2.0 * theta)
    h11 = theta * theta * (theta - 1.0)
    for i in range(y0.shape[0]):
        out[i] = h00 * y0[i] + h10 * h * f0[i] + h01 * y1[i] + h11 * h * f1[i]


@nb.njit(cache=True, _nrt=False)
def dp5_dense(r1, r2, r3, r4, r5, theta, out):
    t1 = 1.0 - theta
    for i in range(r1.shape[0]):
        out[i] = r1[i] + theta * (r2[i] + t1 * (r3[i] + theta * (r4[i] + t1 * r5[i])))


@nb.njit(cache=True, _nrt=False)
def interpolate(kind, t, h, y0, f0, y1, f1, r1, r2, r3, r4, r5, tq, out):
    theta = (tq - t) / h
    if kind == 0:
        dp5_dense(r1, r2, r3, r4, r5, theta, out)
    else:
        hermite(y0, f0, y1, f1, h, theta, out)


@nb.njit(cache=True, _nrt=False)
def write_samples(kind, t, h, y0, f0, y1, f1, r1, r2, r3, r4, r5, t_stop, t0s, dt, k, out_t, out_y):
    """Write every due sample in [t, t_stop] straight into out_y (the interpolants inlined: this loop
    runs once per output sample and dominates the cost of long, densely sampled runs)."""
    n_out = out_t.shape[0]
    n = y0.shape[0]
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
        if kind == 0:
            for i in range(n):
                out_y[k, i] = r1[i] + th * (r2[i] + t1 * (r3[i] + th * (r4[i] + t1 * r5[i])))
        else:
            h00 = (1.0 + 2.0 * th) * t1 * t1
            h10 = th * t1 * t1
            h01 = th * th * (3.0 - 2.0 * th)
            h11 = th * th * (th - 1.0)
            for i in range(n):
                out_y[k, i] = h00 * y0[i] + h10 * h * f0[i] + h01 * y1[i] + h11 * h * f1[i]
        k += 1
    return k


@nb.njit(cache=True, _nrt=False)
def lu_solve_inplace(A, b):
    """Solve A x = b by Gaussian elimination with partial pivoting (A, b overwritten; x in b)."""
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
