"""Dormand–Prince 5(4): explicit, adaptive, first same as last, Hairer's 4th-order continuous extension.

Coefficients: Dormand & Prince, J. Comput. Appl. Math. 6 (1980) 19; Hairer, Nørsett & Wanner, *Solving ODEs I*
(2nd ed.), Table II.5.2 (the tableau, ``e = b − b̂``), §II.6 (the dense output's ``d``), §II.4 (PI step control,
β = 0.04). Written as floats, term by term, as Hairer's DOPRI5 code writes them.
"""

from ..method import Method
from ..tableau import ContinuousExtension, ExplicitTableau, explicit_step

TABLEAU = ExplicitTableau(
    c=(0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0),
    a=((0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
       (1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
       (3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0, 0.0),
       (44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0, 0.0),
       (19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0, 0.0, 0.0, 0.0),
       (9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0, 0.0, 0.0),
       (35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0, 0.0)),
    b=(35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0, 0.0),
    e=(71.0 / 57600.0, 0.0, -71.0 / 16695.0, 71.0 / 1920.0, -17253.0 / 339200.0, 22.0 / 525.0, -1.0 / 40.0))

DENSE = ContinuousExtension(d=(-12715105075.0 / 11282082432.0, 0.0, 87487479700.0 / 32700410799.0,
                               -10690763975.0 / 1880347072.0, 701980252875.0 / 199316789632.0,
                               -1453857185.0 / 822651844.0, 69997945.0 / 29380423.0))

METHOD = Method("dopri5", order=5, stages=TABLEAU.stages, stiff=False, adaptive=True, pi_beta=0.04,
                summary="explicit 5(4), adaptive, first same as last, 4th-order dense output (Hairer)",
                step=explicit_step(TABLEAU, DENSE))
