"""Step-size control: the starting step and the PI controller (Hairer, Nørsett & Wanner, *Solving ODEs I*, 2nd
ed., §II.4: the starting step size; the stabilised, PI, control of Hairer's DOPRI5 code, β = 0.04).

A method of order q with PI coefficient β takes, after an accepted step with error norm e (the previous one
e_old), ``h ← h · min(FAC_MAX, max(FAC_MIN, SAFETY · e^−(1/q − 0.75β) · e_old^β))``, with no growth after a
rejection; β = 0 is plain I control, ``SAFETY · e^(−1/q)``. After a rejection
``h ← h · max(FAC_MIN, SAFETY · e^(−1/q))``. The starting step takes one explicit Euler trial step
(:func:`trial_step`), whose derivative the loop evaluates, then :func:`starting_step`. No model code here.
"""
import math

import numba as nb

SAFETY = 0.9
FAC_MIN, FAC_MAX = 0.2, 10.0


@nb.njit(cache=True, _nrt=False)
def trial_step(y0, f0, rtol, atol, h_max, span):
    """Hairer's first guess h₀ from the norms d₀ of y₀ and d₁ of f₀, bounded by ``h_max`` and the span; (h₀, d₁)."""
    n = y0.shape[0]
    d0 = 0.0
    d1 = 0.0
    for i in range(n):
        sc = atol + rtol * abs(y0[i])
        d0 += (y0[i] / sc) ** 2
        d1 += (f0[i] / sc) ** 2
    d0 = math.sqrt(d0 / n)
    d1 = math.sqrt(d1 / n)
    h0 = 1e-6 if (d0 < 1e-5 or d1 < 1e-5) else 0.01 * d0 / d1
    return min(h0, h_max, span), d1


@nb.njit(cache=True, _nrt=False)
def starting_step(y0, f0, f1, h0, d1, rtol, atol, order, h_max, span):
    """The starting step, from the trial step h₀ and f₁ = f(t₀ + h₀, y₀ + h₀f₀) (a difference quotient d₂ of f)."""
    n = y0.shape[0]
    d2 = 0.0
    for i in range(n):
        sc = atol + rtol * abs(y0[i])
        d2 += ((f1[i] - f0[i]) / sc) ** 2
    d2 = math.sqrt(d2 / n) / h0
    if not max(d1, d2) > 1e-15:  # also when a norm is NaN: the loop then stops on the non-finite state
        h1 = max(1e-6, h0 * 1e-3)
    else:
        h1 = (0.01 / max(d1, d2)) ** (1.0 / (order + 1.0))
    return min(100.0 * h0, h1, h_max, span)


@nb.njit(cache=True, _nrt=False)
def rejected_step(h, enorm, order):
    """The step to try again after a step with error norm ``enorm`` > 1."""
    return h * max(FAC_MIN, SAFETY * enorm ** (-1.0 / order))


@nb.njit(cache=True, _nrt=False)
def next_step(h, enorm, err_old, order, beta, last_rejected, h_max):
    """The step after an accepted one (PI control; see the module docstring)."""
    e = max(enorm, 1e-10)
    fac = SAFETY * e ** (-(1.0 / order - 0.75 * beta)) * err_old ** beta
    fac = min(FAC_MAX, max(FAC_MIN, fac))
    if last_rejected:
        fac = min(fac, 1.0)
    return min(h * fac, h_max)
