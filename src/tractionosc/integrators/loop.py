"""The integration loop, compiled inside each generated model module (:mod:`.assembly` writes its text).

``integrate(method, t0, t_end, y0, p, control, samples, event_tables, unit)``, ``method`` the index of a row of
:data:`.methods.METHODS` (its order, PI coefficient and dense-output kind are the columns ``ORDER``, ``PI_BETA``
and ``DENSE_KIND`` that :mod:`.assembly` writes from the table), and four tuples:

* ``control = (rtol, atol, h_init, h_max, fixed_h, max_steps)``: ``h_init`` 0 for Hairer's starting step;
  ``fixed_h > 0`` switches step-size control off (a method without an error estimate needs it; the
  convergence-order tests use it);
* ``samples = (out_t, out_y, sample_t0, sample_dt, k0)``: ``y(sample_t0 + k·sample_dt)`` is written into
  ``out_t[k], out_y[k]`` for every sample in ``[t0, t_end]`` from index ``k0`` on, from the dense output;
* ``event_tables = (ev_dir, ev_term, ev_t, ev_i, ev_y)``: each event's direction (+1 rising, −1 falling, 0
  both) and whether it is terminal, and the arrays the events found are recorded in;
* ``unit = (w, ecu_dt)``: with ``ecu_dt > 0`` the model's sampled-data controller runs on that clock with its
  memory ``w`` (changed in place);
* returns ``(status, t, y, k, n_events, stats)``: status 0 reached ``t_end``, 1 terminal event, −1 step-size
  underflow (or a singular iteration matrix), −2 too many steps, −3 non-finite state; stats = (n_f,
  n_accepted, n_rejected, n_jac).

``rhs``, ``rhs_work``, ``work_size``, ``jac``, ``events``, ``ecu`` and ``outputs`` are the generated model
functions of the module this text is appended to: numba resolves a compiled function's globals in its own
module, and a function that takes compiled functions as arguments is not cached on disk. The steps call
``rhs_work(t, y, p, dy, ws)`` on one work array of ``work_size(p)`` floats allocated per run, so an evaluation
allocates nothing (a symbolic model's ``rhs_work`` is its ``rhs``; the bus twin's holds its outputs, signals and
scratch there). A method's step is not a function of its own — a call per stage costs more than the stage does
on a small model (``docs/decisions.md``, "Solvers as parts") — but text: the placeholders ``method_setup()``,
``method_trial()`` and ``method_accept()`` below are replaced in each method's copy by that method's work arrays,
trial step and dense-output coefficients (:mod:`.tableau` names the variables they use and set).

Sampled-data control (``ecu_dt > 0``): ``ecu(t_k, y, p, w)`` is called at every tick ``t_k = k·ecu_dt`` of the
control unit's clock (counted from t = 0, so the clock runs on across calls that continue a run), exactly once,
with the state at ``t_k``; it may change the states the controller holds between ticks (their rates are zero) and
its memory ``w``. No step straddles a change of command — a zero-order hold integrated exactly:

* *eager* (after a tick that changed a held state): steps end on the next tick, which is applied before the step
  that starts there, and the first-same-as-last derivative is recomputed (the right-hand side jumps);
* *lazy* (after a tick that changed nothing: an idle traction control): steps are as long as the error allows;
  the ticks inside an accepted step are run on its dense output; the first one that changes a held state
  discards the step (the memory restored) and the step is taken again up to that tick, which then acts as in
  the eager mode. A unit that acts at every tick costs one step per tick; one that waits costs next to nothing.
  (A terminal event inside a step ends the run there; the unit's memory is then that of the step's last tick.)
"""
# ruff: noqa: F821
import math

import numba as nb
import numpy as np

from tractionosc.integrators.kernels import interpolate, write_samples
from tractionosc.integrators.step_control import next_step, rejected_step, rms_norm


@nb.njit(cache=True)
def initial_step(t0, y0, f0, p, rtol, atol, order, h_max, direction_span):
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
    h0 = min(h0, h_max, direction_span)
    y1 = y0 + h0 * f0
    f1 = np.empty(n)
    rhs(t0 + h0, y1, p, f1)
    d2 = 0.0
    for i in range(n):
        sc = atol + rtol * abs(y0[i])
        d2 += ((f1[i] - f0[i]) / sc) ** 2
    d2 = math.sqrt(d2 / n) / h0
    if not max(d1, d2) > 1e-15:  # also when a norm is NaN: the loop then stops on the non-finite state
        h1 = max(1e-6, h0 * 1e-3)
    else:
        h1 = (0.01 / max(d1, d2)) ** (1.0 / (order + 1.0))
    return min(100.0 * h0, h1, h_max, direction_span)


@nb.njit(cache=True, inline="always")
def unit_tick(t_tick, y, p, w, held):
    """The control unit's tick at ``t_tick`` on the state ``y`` (the states it holds changed in place, its memory
    ``w`` too); whether it changed a held state. ``held``: a work array."""
    n = y.shape[0]
    for i in range(n):
        held[i] = y[i]
    ecu(t_tick, y, p, w)
    for i in range(n):
        if y[i] != held[i]:
            return True
    return False


@nb.njit(cache=True, _nrt=False)
def events_in_step(kind, t, h, y0, f0, y1, f1, r1, r2, r3, r4, r5, p, g_old, g_new, ev_dir, ytmp, gtmp):
    """Earliest event root in (t, t + h]: returns (index or -1, t_event); ``ytmp``, ``gtmp``: work arrays."""
    n_ev = g_old.shape[0]
    best = -1
    best_t = t + h
    for i in range(n_ev):
        a = g_old[i]
        b = g_new[i]
        rising = a < 0.0 and b >= 0.0
        falling = a > 0.0 and b <= 0.0
        if not ((rising and ev_dir[i] >= 0) or (falling and ev_dir[i] <= 0)):
            continue
        lo, hi = t, t + h
        glo, ghi = a, b
        side = 0
        tol = 1e-13 * max(1.0, abs(t))
        for _ in range(200):
            if hi - lo <= tol:
                break
            tm = (lo * ghi - hi * glo) / (ghi - glo)  # regula falsi
            if not (lo < tm < hi):
                tm = 0.5 * (lo + hi)
            interpolate(kind, t, h, y0, f0, y1, f1, r1, r2, r3, r4, r5, tm, ytmp)
            events(tm, ytmp, p, gtmp)
            gm = gtmp[i]
            if (gm < 0.0) == (glo < 0.0) and gm != 0.0:
                lo, glo = tm, gm
                if side == -1:
                    ghi *= 0.5  # Illinois modification
                side = -1
            else:
                hi, ghi = tm, gm
                if side == 1:
                    glo *= 0.5
                side = 1
        if hi < best_t or best < 0:
            best = i
            best_t = hi
    return best, best_t


@nb.njit(cache=True)
def integrate(method, t0, t_end, y0, p, control, samples, event_tables, unit):
    """The loop; ``method`` the row of the table this copy runs (a constant in each copy). See the module
    docstring."""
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
    span = t_end - t0
    if fixed_h > 0.0:
        h = fixed_h
    elif h_init > 0.0:
        h = min(h_init, h_max, span)
    else:
        h = initial_step(t, y, f0, p, rtol, atol, order, h_max, span)
        nfev += 1
    k1 = f0.copy()
    f_end = np.empty(n)
    ytmp = np.empty(n)
    y1 = np.empty(n)
    err = np.empty(n)
    r1 = np.empty(n)
    r2 = np.empty(n)
    r3 = np.empty(n)
    r4 = np.empty(n)
    r5 = np.empty(n)
    method_setup()  # generated: the method's work arrays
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
    kind = DENSE_KIND[method]
    tick = 0.0
    next_tick = math.inf
    eager = True
    stop_at = math.inf
    w_saved = w.copy()
    held = np.empty(n)
    if ecu_dt > 0.0:
        tick = math.ceil(t0 / ecu_dt - 1e-9)
        next_tick = tick * ecu_dt
    while t < t_end:
        if steps >= max_steps:
            status = -2
            break
        steps += 1
        if t >= next_tick - 1e-12 * max(1.0, abs(t)):
            eager = unit_tick(next_tick, y, p, w, held)
            if eager:
                rhs_work(t, y, p, k1, ws)
                nfev += 1
                if n_ev > 0:
                    events(t, y, p, g_old)
            tick += 1.0
            next_tick = tick * ecu_dt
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
        method_trial()  # generated: the trial step (y1, f_end, err; nfev, njac; status -1 and break on failure)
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
        # ---- accepted: dense output coefficients, events, samples -----------------------
        naccept += 1
        method_accept()  # generated: the dense output's coefficients, where its kind has them
        t_new = t + h
        if not eager and next_tick < t_new - 1e-12 * max(1.0, abs(t_new)):
            # lazy ticks inside the step, on its dense output; the first that changes a held state discards it
            first_tick = tick
            for i in range(w.shape[0]):
                w_saved[i] = w[i]
            changed = False
            while next_tick < t_new - 1e-12 * max(1.0, abs(t_new)):
                interpolate(kind, t, h, y, k1, y1, f_end, r1, r2, r3, r4, r5, next_tick, ytmp)
                changed = unit_tick(next_tick, ytmp, p, w, held)
                if changed:
                    break
                tick += 1.0
                next_tick = tick * ecu_dt
            if changed:
                for i in range(w.shape[0]):
                    w[i] = w_saved[i]
                stop_at = next_tick
                tick = first_tick
                next_tick = tick * ecu_dt
                naccept -= 1
                h = stop_at - t
                continue
        stop = False
        if n_ev > 0:
            events(t_new, y1, p, g_new)
            idx, te = events_in_step(kind, t, h, y, k1, y1, f_end, r1, r2, r3, r4, r5, p, g_old, g_new, ev_dir, y_ev, g_ev)
            while idx >= 0:
                interpolate(kind, t, h, y, k1, y1, f_end, r1, r2, r3, r4, r5, te, ytmp)
                if n_events < ev_t.shape[0]:
                    ev_t[n_events] = te
                    ev_i[n_events] = idx
                    for i in range(n):
                        ev_y[n_events, i] = ytmp[i]
                n_events += 1
                if ev_term[idx]:
                    k = write_samples(kind, t, h, y, k1, y1, f_end, r1, r2, r3, r4, r5, te, sample_t0, sample_dt,
                                       k, out_t, out_y)
                    t = te
                    for i in range(n):
                        y[i] = ytmp[i]
                    stop = True
                    break
                # non-terminal: mark it consumed and look for a later root of another event in this step
                g_old[idx] = g_new[idx]
                idx2, te2 = events_in_step(kind, t, h, y, k1, y1, f_end, r1, r2, r3, r4, r5, p, g_old,
                                            g_new, ev_dir, y_ev, g_ev)
                if idx2 >= 0 and te2 >= te:
                    idx, te = idx2, te2
                else:
                    idx = -1
        if stop:
            status = 1
            break
        k = write_samples(kind, t, h, y, k1, y1, f_end, r1, r2, r3, r4, r5, t_new, sample_t0, sample_dt, k,
                           out_t, out_y)
        t = t_new
        for i in range(n):
            y[i] = y1[i]
            k1[i] = f_end[i]
        for i in range(n_ev):
            g_old[i] = g_new[i]
        if not finite:
            status = -3
            break
        # ---- next step size (PI control, Hairer II.4) ------------------------------------
        if fixed_h <= 0.0:
            h = next_step(h, enorm, err_old, order, PI_BETA[method], last_rejected, h_max)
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
