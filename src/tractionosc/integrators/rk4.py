"""The classical Runge–Kutta method of order 4: explicit, no error estimate, so run with a fixed step.

Source: Hairer, Nørsett & Wanner, *Solving ODEs I* (2nd ed.), §II.1, Table 1.2 (left). The stages k₂…k₄ are the
rows K[0]…K[2] (k₁ is f0). Dense output: the cubic Hermite interpolant of the step's ends
(:func:`.kernels.hermite_coefficients`). The interface is that of every method (:mod:`.methods`).
"""
import numba as nb

from .kernels import hermite_coefficients


@nb.njit(cache=True, _nrt=False)
def rk4_begin(h, y, f0, K, J, W):
    return True


@nb.njit(cache=True, _nrt=False)
def rk4_stage(s, h, y, f0, K, ytmp):
    n = y.shape[0]
    if s == 0:
        for i in range(n):
            ytmp[i] = y[i] + 0.5 * h * f0[i]
        return 0.5, 0
    if s == 1:
        for i in range(n):
            ytmp[i] = y[i] + 0.5 * h * K[0, i]
        return 0.5, 1
    for i in range(n):
        ytmp[i] = y[i] + h * K[1, i]
    return 1.0, 2


@nb.njit(cache=True, _nrt=False)
def rk4_absorb(s, h, K, W):
    return True


@nb.njit(cache=True, _nrt=False)
def rk4_solution(h, y, f0, K, y1):
    for i in range(y.shape[0]):
        y1[i] = y[i] + h / 6.0 * (f0[i] + 2.0 * K[0, i] + 2.0 * K[1, i] + K[2, i])


@nb.njit(cache=True, _nrt=False)
def rk4_error(h, f0, K, f1, err):
    for i in range(f0.shape[0]):
        err[i] = 0.0


@nb.njit(cache=True, _nrt=False)
def rk4_dense(h, y, y1, f0, f1, K, R):
    hermite_coefficients(h, y, y1, f0, f1, R)
