"""The classical Runge–Kutta method of order 4: explicit, fixed step (no error estimate), cubic Hermite dense
output (Hairer, Nørsett & Wanner, *Solving ODEs I*, Table II.1.2, "the" Runge–Kutta method)."""

from fractions import Fraction as F

from ..method import Method
from ..tableau import ExplicitTableau, explicit_step

TABLEAU = ExplicitTableau(
    c=(F(0), F(1, 2), F(1, 2), F(1)),
    a=((F(0), F(0), F(0), F(0)),
       (F(1, 2), F(0), F(0), F(0)),
       (F(0), F(1, 2), F(0), F(0)),
       (F(0), F(0), F(1), F(0))),
    b=(F(1, 6), F(1, 3), F(1, 3), F(1, 6)))

METHOD = Method("rk4", order=4, stages=TABLEAU.stages, stiff=False, adaptive=False, pi_beta=0.0,
                summary="classical explicit, fixed step, cubic Hermite dense output", step=explicit_step(TABLEAU))
