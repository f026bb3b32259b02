"""The sampled-data controller's clock: a zero-order hold integrated exactly.

``ecu(t_k, y, p, w)`` (the model's control unit) runs at every tick ``t_k = k·ecu_dt`` of its clock (counted from
t = 0, so the clock runs on across calls that continue a run), exactly once, with the state at ``t_k``; it may
change the states the controller holds between ticks (their rates are zero) and its memory ``w``. No step
straddles a change of command:

* *eager* (after a tick that changed a held state): steps end on the next tick, which is applied before the step
  that starts there (:func:`tick`), and the first-same-as-last derivative is recomputed (the right-hand side
  jumps);
* *lazy* (after a tick that changed nothing: an idle traction control): steps are as long as the error allows;
  the ticks inside an accepted step run on its dense output (:func:`lazy_ticks`); the first that changes a held
  state discards the step (the memory restored) and the step is taken again up to that tick, which then acts as
  in the eager mode. A unit that acts at every tick costs one step per tick; one that waits costs next to
  nothing. (A terminal event inside a step ends the run there; the unit's memory is then that of the step's last
  tick.)

Calls the model's ``ecu``: compiled inside each generated model module.
"""
# ruff: noqa: F821
import math

import numba as nb

from tractionosc.integrators.kernels import interpolate


@nb.njit(cache=True, _nrt=False)
def first_tick(t0, ecu_dt):
    """The index and the time of the first tick at or after ``t0`` (none without a clock: ``ecu_dt`` = 0)."""
    if ecu_dt > 0.0:
        k = math.ceil(t0 / ecu_dt - 1e-9)
        return k, k * ecu_dt
    return 0.0, math.inf


@nb.njit(cache=True, _nrt=False)
def tick(t_k, y, p, w, held):
    """Run the unit at ``t_k`` on the state ``y`` (changed in place); whether it changed a held state."""
    for i in range(y.shape[0]):
        held[i] = y[i]
    ecu(t_k, y, p, w)
    for i in range(y.shape[0]):
        if y[i] != held[i]:
            return True
    return False


@nb.njit(cache=True, _nrt=False)
def lazy_ticks(t, h, R, p, w, w_saved, k, ecu_dt, ytmp, held):
    """Run the ticks from index ``k`` inside the accepted step ``[t, t + h]`` on its dense output. Returns
    (changed?, index): the first tick that changed a held state, its memory change undone (the step is to be cut
    there), or the first tick after the step."""
    t_new = t + h
    for i in range(w.shape[0]):
        w_saved[i] = w[i]
    t_k = k * ecu_dt
    while t_k < t_new - 1e-12 * max(1.0, abs(t_new)):
        interpolate(t, h, R, t_k, ytmp)
        if tick(t_k, ytmp, p, w, held):
            for i in range(w.shape[0]):
                w[i] = w_saved[i]
            return True, k
        k += 1.0
        t_k = k * ecu_dt
    return False, k
