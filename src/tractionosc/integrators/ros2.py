"""ROS2: a two-stage linearly implicit Rosenbrock-W method of order 2, L-stable, for stiff models.

Source: Verwer, Spee, Blom & Hundsdorfer, SIAM J. Sci. Comput. 20 (1999) 1456, with
γ = 1 + 1/√2: W = I − γhJ, W K₁ = f(y), W K₂ = f(y + hK₁) − 2K₁, y₁ = y + (3/2)hK₁ + (1/2)hK₂; the embedded
first-order solution y + hK₁ gives the error estimate (h/2)(K₁ + K₂). K₁, K₂ are the rows K[0], K[1]; the loop
evaluates the model's ``jac`` (exact, or the twin's finite differences) into J before the step, as for every
method whose row says ``stiff``. Dense output: the cubic Hermite interpolant
(:func:`.kernels.hermite_coefficients`). The interface is that of every method (:mod:`.methods`).
"""
import math

import numba as nb

from .kernels import hermite_coefficients, lu_solve_inplace

GAMMA_ROS2 = 1.0 + 1.0 / math.sqrt(2.0)


@nb.njit(cache=True)
def ros2_begin(h, y, f0, K, J, W):
    """W = I − γhJ, and K₁ = W⁻¹ f(y); False if W is singular."""
    n = y.shape[0]
    for a in range(n):
        for b in range(n):
            W[a, b] = -GAMMA_ROS2 * h * J[a, b]
        W[a, a] += 1.0
    for i in range(n):
        K[0, i] = f0[i]
    return lu_solve_inplace(W.copy(), K[0])


@nb.njit(cache=True, _nrt=False)
def ros2_stage(s, h, y, f0, K, ytmp):
    for i in range(y.shape[0]):
        ytmp[i] = y[i] + h * K[0, i]
    return 1.0, 1


@nb.njit(cache=True)
def ros2_absorb(s, h, K, W):
    """K₂ = W⁻¹ (f(y + hK₁) − 2K₁); False if W is singular."""
    for i in range(K.shape[1]):
        K[1, i] = K[1, i] - 2.0 * K[0, i]
    return lu_solve_inplace(W.copy(), K[1])


@nb.njit(cache=True, _nrt=False)
def ros2_solution(h, y, f0, K, y1):
    for i in range(y.shape[0]):
        y1[i] = y[i] + 1.5 * h * K[0, i] + 0.5 * h * K[1, i]


@nb.njit(cache=True, _nrt=False)
def ros2_error(h, f0, K, f1, err):
    for i in range(f0.shape[0]):
        err[i] = 0.5 * h * (K[0, i] + K[1, i])


@nb.njit(cache=True, _nrt=False)
def ros2_dense(h, y, y1, f0, f1, K, R):
    hermite_coefficients(h, y, y1, f0, f1, R)
