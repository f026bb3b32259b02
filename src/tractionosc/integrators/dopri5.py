"""Dormand–Prince 5(4): explicit, adaptive, first-same-as-last, with its fourth-order dense output.

Source: Hairer, Nørsett & Wanner, *Solving ODEs I* (2nd ed.), §II.5 (tableau, Table 5.2; the error estimate
y₁ − ŷ₁ from the embedded fourth-order solution) and §II.6 (the continuous extension, the coefficients D of
DOPRI5's CONTD5). The stages k₂…k₆ are the rows K[0]…K[4]; k₁ is f0 and k₇ = f(t + h, y₁) is f1. The interface
is that of every method (:mod:`.methods`).
"""
import numba as nb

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


@nb.njit(cache=True, _nrt=False)
def dopri5_begin(h, y, f0, K, J, W):
    return True


@nb.njit(cache=True, _nrt=False)
def dopri5_stage(s, h, y, f0, K, ytmp):
    """The argument of stage s + 2 into ``ytmp``; (c, the row of K its derivative goes to)."""
    n = y.shape[0]
    if s == 0:
        for i in range(n):
            ytmp[i] = y[i] + h * A21 * f0[i]
        return C2, 0
    k2 = K[0]
    if s == 1:
        for i in range(n):
            ytmp[i] = y[i] + h * (A31 * f0[i] + A32 * k2[i])
        return C3, 1
    k3 = K[1]
    if s == 2:
        for i in range(n):
            ytmp[i] = y[i] + h * (A41 * f0[i] + A42 * k2[i] + A43 * k3[i])
        return C4, 2
    k4 = K[2]
    if s == 3:
        for i in range(n):
            ytmp[i] = y[i] + h * (A51 * f0[i] + A52 * k2[i] + A53 * k3[i] + A54 * k4[i])
        return C5, 3
    k5 = K[3]
    for i in range(n):
        ytmp[i] = y[i] + h * (A61 * f0[i] + A62 * k2[i] + A63 * k3[i] + A64 * k4[i] + A65 * k5[i])
    return 1.0, 4


@nb.njit(cache=True, _nrt=False)
def dopri5_absorb(s, h, K, W):
    return True


@nb.njit(cache=True, _nrt=False)
def dopri5_solution(h, y, f0, K, y1):
    """The fifth-order solution (the row b of the tableau is its last row a₇: first same as last)."""
    for i in range(y.shape[0]):
        y1[i] = y[i] + h * (A71 * f0[i] + A73 * K[1, i] + A74 * K[2, i] + A75 * K[3, i] + A76 * K[4, i])


@nb.njit(cache=True, _nrt=False)
def dopri5_error(h, f0, K, f1, err):
    """y₁ − ŷ₁, with k₇ = f(t + h, y₁)."""
    for i in range(f0.shape[0]):
        err[i] = h * (E1 * f0[i] + E3 * K[1, i] + E4 * K[2, i] + E5 * K[3, i] + E6 * K[4, i] + E7 * f1[i])


@nb.njit(cache=True, _nrt=False)
def dopri5_dense(h, y, y1, f0, f1, K, R):
    """CONTD5's rows (:mod:`.kernels`): the Hermite part and the fourth-order correction R4."""
    for i in range(y.shape[0]):
        R[0, i] = y[i]
        R[1, i] = y1[i] - y[i]
        R[2, i] = h * f0[i] - R[1, i]
        R[3, i] = R[1, i] - h * f1[i] - R[2, i]
        R[4, i] = h * (D1 * f0[i] + D3 * K[1, i] + D4 * K[2, i] + D5 * K[3, i] + D6 * K[4, i] + D7 * f1[i])
