"""The integration loop: one method's steps (:mod:`.methods`), their step-size control (:mod:`.step_control`),
event location (:mod:`.event_location`) and the control unit's clock (:mod:`.clock`), sampled on the dense output.

``integrate(method, t0, t_end, y0, p, control, samples, event_tables, unit)``, ``method`` the index of a row of
:data:`.methods.METHODS`, and four tuples:

* ``control = (rtol, atol, h_init, h_max, fixed_h, max_steps)``: ``h_init`` 0 for Hairer's starting step;
  ``fixed_h > 0`` switches step-size control off (a method without an error estimate needs it; the
  convergence-order tests use it);
* ``samples = (out_t, out_y, sample_t0, sample_dt, k0)``: ``y(sample_t0 + k·sample_dt)`` is written into
  ``out_t[k], out_y[k]`` for every sample in ``[t0, t_end]`` from index ``k0`` on, from the method's dense output;
* ``event_tables = (ev_dir, ev_term, ev_t, ev_i, ev_y)``: each event's direction and whether it is terminal, and
  the arrays the events found are recorded in (:mod:`.event_location`);
* ``unit = (w, ecu_dt)``: with ``ecu_dt > 0`` the model's sampled-data controller ``ecu`` runs on that clock with
  its memory ``w`` (changed in place);
* returns ``(status, t, y, k, n_events, stats)``: status 0 reached ``t_end``, 1 terminal event, −1 step-size
  underflow (or a singular iteration matrix), −2 too many steps, −3 non-finite state; stats = (n_f, n_accepted,
  n_rejected, n_jac).

``rhs``, ``rhs_work``, ``work_size``, ``jac``, ``events``, ``ecu`` and ``outputs`` are the model's; ``begin``,
``stage``, ``absorb``, ``solution``, ``error``, ``dense`` and the columns ``ORDER``, ``PI_BETA``, ``STAGES``,
``STIFF``, ``STAGE_ROWS`` the dispatch :mod:`.assembly` writes from the table of methods: this text is compiled inside each generated model module, so the whole loop is compiled against that
model and cached on disk by numba (functions taking other compiled functions as arguments cannot be cached).
The steps call ``rhs_work(t, y, p, dy, ws)`` on one work array of ``work_size(p)`` floats allocated per run, so
an evaluation allocates nothing (a symbolic model's ``rhs_work`` is its ``rhs``; the bus twin's holds its outputs,
signals and scratch there).
"""
# ruff: noqa: F821
import math

import numba as nb
import numpy as np

from tractionosc.integrators.kernels import DENSE_ROWS, rms_norm, write_samples
from tractionosc.integrators.step_control import next_step, rejected_step, starting_step, trial_step


@nb.njit(cache=True)
def integrate(method, t0, t_end, y0, p, control, samples, event_tables, unit):
    """The loop; see the module docstring."""
    rtol, atol, h_init, h_max, fixed_h, max_steps = control
    out_t, out_y, sample_t0, sample_dt, k0 = samples
    ev_dir, ev_term, ev_t, ev_i, ev_y = event_tables
    w, ecu_dt = unit
    n = y0.shape[0]
    n_ev = ev_dir.shape[0]
    y = y0.copy()
    ws = np.empty(work_size(p))
    t = t0
    f0 = np.empty(n)
    rhs_work(t, y, p, f0, ws)
    nfev = 1
    for i in range(n):
        if not (math.isfinite(y[i]) and math.isfinite(f0[i])):
            return -3, t, y, k0, 0, np.array([nfev, 0, 0, 0], dtype=np.int64)
    naccept = 0
    nreject = 0
    njac = 0
    order = ORDER[method]
    beta = PI_BETA[method]
    span = t_end - t0
    f1 = np.empty(n)
    ytmp = np.empty(n)
    if fixed_h > 0.0:
        h = fixed_h
    elif h_init > 0.0:
        h = min(h_init, h_max, span)
    else:
        h0, d1 = trial_step(y, f0, rtol, atol, h_max, span)
        for i in range(n):
            ytmp[i] = y[i] + h0 * f0[i]
        rhs(t + h0, ytmp, p, f1)
        nfev += 1
        h = starting_step(y, f0, f1, h0, d1, rtol, atol, order, h_max, span)
    K = np.empty((STAGE_ROWS, n))
    R = np.empty((DENSE_ROWS, n))
    y1 = np.empty(n)
    err = np.empty(n)
    J = np.empty((n, n))
    W = np.empty((n, n))
    g_old = np.empty(n_ev)
    g_new = np.empty(n_ev)
    g_ev = np.empty(n_ev)
    y_ev = np.empty(n)
    if n_ev > 0:
        events(t, y, p, g_old)
    k = k0
    # the first sample (t0 itself) when it is due
    while k < out_t.shape[0] and sample_t0 + k * sample_dt <= t + 1e-12 * max(1.0, abs(t)):
        out_t[k] = sample_t0 + k * sample_dt
        for i in range(n):
            out_y[k, i] = y[i]
        k += 1
    n_events = 0
    err_old = 1e-4
    last_rejected = False
    status = 0
    steps = 0
    tick_k, next_tick = first_tick(t0, ecu_dt)
    eager = True
    stop_at = math.inf
    w_saved = w.copy()
    held = np.empty(n)
    while t < t_end:
        if steps >= max_steps:
            status = -2
            break
        steps += 1
        if t >= next_tick - 1e-12 * max(1.0, abs(t)):
            eager = tick(next_tick, y, p, w, held)
            if eager:
                rhs_work(t, y, p, f0, ws)
                nfev += 1
                if n_ev > 0:
                    events(t, y, p, g_old)
            tick_k += 1.0
            next_tick = tick_k * ecu_dt
            stop_at = math.inf
        if fixed_h > 0.0:
            h = fixed_h  # a step cut short by a tick or a rerun leaves the fixed step where it was
        if t + h > t_end:
            h = t_end - t
        if eager and t + h > next_tick:
            h = next_tick - t
        if t + h > stop_at:
            h = stop_at - t
        if fixed_h <= 0.0 and h < 1e-14 * max(1.0, abs(t)):
            if t_end - t <= 1e-13 * max(1.0, abs(t)):
                break  # what is left of the span is rounding of t_end - t0, not a step the solver failed
            status = -1
            break
        # ---- one trial step -------------------------------------------------------------
        if STIFF[method]:
            jac(t, y, p, J)
            njac += 1
        solved = begin(method, h, y, f0, K, J, W)
        for s in range(STAGES[method]):
            if not solved:
                break
            c, row = stage(method, s, h, y, f0, K, ytmp)
            rhs_work(t + c * h, ytmp, p, K[row], ws)
            nfev += 1
            solved = absorb(method, s, h, K, W)
        if not solved:
            status = -1  # a singular iteration matrix
            break
        solution(method, h, y, f0, K, y1)
        rhs_work(t + h, y1, p, f1, ws)
        nfev += 1
        error(method, h, f0, K, f1, err)
        finite = True
        for i in range(n):
            if not math.isfinite(y1[i]):
                finite = False
        if fixed_h > 0.0:
            enorm = 0.0
            if not finite:
                status = -3
                break
        else:
            enorm = rms_norm(err, y, y1, rtol, atol) if finite else 1e10
        if enorm > 1.0:
            nreject += 1
            h = rejected_step(h, enorm, order)
            last_rejected = True
            continue
        # ---- accepted: dense output, the unit's ticks inside the step, events, samples --------
        naccept += 1
        dense(method, h, y, y1, f0, f1, K, R)
        t_new = t + h
        if not eager and next_tick < t_new - 1e-12 * max(1.0, abs(t_new)):
            changed, reached = lazy_ticks(t, h, R, p, w, w_saved, tick_k, ecu_dt, ytmp, held)
            if changed:  # the step is taken again up to that tick
                stop_at = reached * ecu_dt
                naccept -= 1
                h = stop_at - t
                continue
            tick_k = reached
            next_tick = tick_k * ecu_dt
        if n_ev > 0:
            events(t_new, y1, p, g_new)
            terminal, te, n_events = events_in_step(t, h, R, p, g_old, g_new, ev_dir, ev_term, y_ev, g_ev, ytmp,
                                                    ev_t, ev_i, ev_y, n_events)
            if terminal:
                k = write_samples(t, h, R, te, sample_t0, sample_dt, k, out_t, out_y)
                t = te
                for i in range(n):
                    y[i] = ytmp[i]
                status = 1
                break
        k = write_samples(t, h, R, t_new, sample_t0, sample_dt, k, out_t, out_y)
        t = t_new
        for i in range(n):
            y[i] = y1[i]
            f0[i] = f1[i]
        for i in range(n_ev):
            g_old[i] = g_new[i]
        if not finite:
            status = -3
            break
        if fixed_h <= 0.0:
            h = next_step(h, enorm, err_old, order, beta, last_rejected, h_max)
            err_old = max(enorm, 1e-4)
            last_rejected = False
    stats = np.array([nfev, naccept, nreject, njac], dtype=np.int64)
    return status, t, y, k, n_events, stats


@nb.njit(cache=True)
def outputs_range(t, y, p, out, k0, k1):
    """The model's outputs at samples ``k0 <= k < k1`` into ``out[k]`` (one compiled loop over the samples)."""
    n = out.shape[1]
    buf = np.empty(n)
    for k in range(k0, k1):
        outputs(t[k], y[k], p, buf)
        for j in range(n):
            out[k, j] = buf[j]
