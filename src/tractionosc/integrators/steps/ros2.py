"""ROS2: the linearly implicit Rosenbrock-W method of order 2(1), L-stable, γ = 1 + 1/√2, cubic Hermite dense
output (Verwer, Spee, Blom & Hundsdorfer, SIAM J. Sci. Comput. 20 (1999) 1456, eq. (2.5)). With W = I − γhJ:

    K1 = W⁻¹ f(t, y),   K2 = W⁻¹ (f(t + h, y + h K1) − 2 K1),   y1 = y + 3/2 h K1 + 1/2 h K2,

and the embedded first-order solution y + h K1, so err = h (K1 + K2) / 2. Not a Butcher tableau: its step is
written in the loop's variables (:mod:`tractionosc.integrators.tableau` names them); ``J`` is the model's
Jacobian at the step's start, a singular W ends the run (status −1).
"""

import math

from ..method import Method
from ..tableau import StepText

GAMMA = 1.0 + 1.0 / math.sqrt(2.0)

STEP = StepText(
    imports="from tractionosc.integrators.kernels import lu_solve_inplace",
    setup="""\
K1 = np.empty(n)
K2 = np.empty(n)
J = np.empty((n, n))
W = np.empty((n, n))""",
    trial=f"""\
jac(t, y, p, J)
njac += 1
for a in range(n):
    for b in range(n):
        W[a, b] = -{GAMMA!r} * h * J[a, b]
    W[a, a] += 1.0
for i in range(n):
    K1[i] = k1[i]
ok = lu_solve_inplace(W.copy(), K1)  # K1 = W^-1 f(y)
for i in range(n):
    ytmp[i] = y[i] + h * K1[i]
rhs_work(t + h, ytmp, p, K2, ws)
for i in range(n):
    K2[i] = K2[i] - 2.0 * K1[i]
ok2 = lu_solve_inplace(W.copy(), K2)  # K2 = W^-1 (f(y + h K1) - 2 K1)
nfev += 1
if not (ok and ok2):
    status = -1
    break
for i in range(n):
    y1[i] = y[i] + 1.5 * h * K1[i] + 0.5 * h * K2[i]
    err[i] = 0.5 * h * (K1[i] + K2[i])
rhs_work(t + h, y1, p, f_end, ws)
nfev += 1""")

METHOD = Method("ros2", order=2, stages=1, stiff=True, adaptive=True, pi_beta=0.0,
                summary="linearly implicit Rosenbrock-W 2(1), L-stable, cubic Hermite dense output (Verwer et al.)",
                step=STEP)
