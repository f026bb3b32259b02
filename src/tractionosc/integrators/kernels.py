"""The integration loop's coefficients and the helpers that call no model code (:mod:`.loop` is the loop).

Dense output: ``y(t0 + k·sample_dt)`` from Hairer's 4th-order continuous extension for DP5, from the cubic
Hermite interpolant of the step's ends for RK4 and ROS2 (``kind`` 0 and 1); the loop locates events on it
(Illinois method, ``|Δt| <= 1e-13·max(1, |t|)``).

Sources: Hairer, Nørsett & Wanner, *Solving ODEs I* (2nd ed.), §II.4–II.6 (DOPRI5 tableau, error
estimate, PI step control with β = 0.04, dense output); Verwer, Spee, Blom & Hundsdorfer, SIAM J.
Sci. Comput. 20 (1999) 1456 (ROS2, γ = 1 + 1/√2, an L-stable W-method of order 2).
"""

from __future__ import annotations

import math

import numba as nb

# ---- Dormand–Prince 5(4) coefficients -------------------------------------------------------
C2, C3, C4, C5 = 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0
A21 = 1.0 / 5.0
A31, A32 = 3.0 / 40.0, 9.0 / 40.0
A41, A42, A43 = 44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0
A51, A52, A53, A54 = 19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0
A61, A62, A63, A64, A65 = 9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0
A71, A73, A74, A75, A76 = 35.0 / 384.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0
E1, E3, E4, E5, E6, E7 = 71.0 / 57600.0, -71.0 / 16695.0, 71.0 / 1920.0, -17253.0 / 339200.0, 22.0 / 525.0, -1.0 / 40.0
D1, D3, D4 = -12715105075.0 / 11282082432.0, 87487479700.0 / 32700410799.0, -10690763975.0 / 1880347072.0
D5, D6, D7 = 701980252875.0 / 199316789632.0, -1453857185.0 / 822651844.0, 69997945.0 / 29380423.0

GAMMA_ROS2 = 1.0 + 1.0 / math.sqrt(2.0)
SAFETY = 0.9
FAC_MIN, FAC_MAX = 0.2, 10.0


@nb.njit(cache=True, _nrt=False)
def rms_norm(e, y0, y1, rtol, atol):
    s = 0.0
    n = e.shape[0]
    for i in range(n):
        sc = atol + rtol * max(abs(y0[i]), abs(y1[i]))
        s += (e[i] / sc) ** 2
    return math.sqrt(s / n)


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
