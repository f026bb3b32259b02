"""Event location on an accepted step's dense output.

An event is a sign change of ``g_i(t, y)`` (the model's ``events``) in direction ``ev_dir[i]`` (+1 rising, −1
falling, 0 both); its root is found by regula falsi with the Illinois modification to
``|Δt| <= 1e-13·max(1, |t|)`` (Dowell & Jarratt, BIT 11 (1971) 168). The earliest root in the step comes first; a
terminal event (``ev_term[i]``) ends the run there. Calls the model's ``events``: compiled inside each generated
model module.
"""
# ruff: noqa: F821
import numba as nb

from tractionosc.integrators.kernels import interpolate


@nb.njit(cache=True, _nrt=False)
def earliest_event(t, h, R, p, g_old, g_new, ev_dir, ytmp, gtmp):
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
            interpolate(t, h, R, tm, ytmp)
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


@nb.njit(cache=True, _nrt=False)
def events_in_step(t, h, R, p, g_old, g_new, ev_dir, ev_term, y_ev, g_ev, ytmp, ev_t, ev_i, ev_y, n_events):
    """Record the events of the step ``[t, t + h]`` in time order (``g_old`` at its start, ``g_new`` at its end;
    ``ev_t``, ``ev_i``, ``ev_y`` hold as many as they can, ``n_events`` counts them all). Returns (terminal?,
    its time, the count); on a terminal event ``ytmp`` holds the state there."""
    idx, te = earliest_event(t, h, R, p, g_old, g_new, ev_dir, y_ev, g_ev)
    while idx >= 0:
        interpolate(t, h, R, te, ytmp)
        if n_events < ev_t.shape[0]:
            ev_t[n_events] = te
            ev_i[n_events] = idx
            for i in range(ytmp.shape[0]):
                ev_y[n_events, i] = ytmp[i]
        n_events += 1
        if ev_term[idx]:
            return True, te, n_events
        # non-terminal: mark it consumed and look for a later root of another event in this step
        g_old[idx] = g_new[idx]
        idx2, te2 = earliest_event(t, h, R, p, g_old, g_new, ev_dir, y_ev, g_ev)
        if idx2 >= 0 and te2 >= te:
            idx, te = idx2, te2
        else:
            idx = -1
    return False, t + h, n_events
