"""The solvers the engine offers, by name, and one call that runs a compiled model segment.

The compiled methods are the rows of :data:`tractionosc.integrators.METHODS` (``dopri5`` the default for
non-stiff models, ``rk4`` at a fixed ``step`` as a reference and for real-time-like loops, ``ros2`` for stiff
ones: LuGre, small-ε regularisation); ``radau`` is SciPy's ``Radau`` with the compiled RHS and Jacobian (a Python
loop), the cross-check of ``ros2``.

``auto`` picks ``ros2`` for stiff models (a LuGre state, or a regularised stiction law) and
``dopri5`` otherwise. The choice among candidates is measured in ``docs/decisions.md``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import SolverError, UserInputError  # noqa: F401  (SolverError lives in errors; imported from here too)
from ..integrators import INDEX, method
from ..io_utils import deferred_interrupts

_NO_MEMORY = np.zeros(0)


def solver_names() -> tuple[str, ...]:
    """``auto``, the compiled methods of the table (read when asked: a row added to it is a solver at once), and
    SciPy's ``radau``."""
    return ("auto", *INDEX, "radau")


def fixed_step(name: str, step: float) -> float:
    """The fixed step to run the method ``name`` with: ``step`` for a compiled method without an error estimate
    (RK4), else 0 (step-size control)."""
    return step if name in INDEX and not method(name).adaptive else 0.0


@dataclass(frozen=True)
class SegmentResult:
    status: int
    t: float
    y: np.ndarray
    k: int
    event_times: np.ndarray
    event_index: np.ndarray
    event_states: np.ndarray
    stats: np.ndarray


def run_segment(compiled, method: str, t0: float, t_end: float, y0: np.ndarray, p: np.ndarray, *, rtol: float,
                atol: float, max_step: float, fixed_step: float, out_t: np.ndarray, out_y: np.ndarray,
                sample_dt: float, k0: int, max_steps: int = 50_000_000, max_events: int = 100_000,
                ecu_memory: np.ndarray | None = None, ecu_dt: float = 0.0) -> SegmentResult:
    """Integrate ``compiled`` from t0 to t_end (or a terminal event) writing samples from index k0; with
    ``ecu_dt > 0`` the model's sampled-data controller runs on that clock with its memory ``ecu_memory``
    (changed in place, so a run continued by the next call carries it on)."""
    n = y0.shape[0]
    ev_t = np.empty(max_events)
    ev_i = np.empty(max_events, dtype=np.int64)
    ev_y = np.empty((max_events, n))
    if method == "radau":
        if ecu_dt > 0.0:
            raise UserInputError("a sampled-data controller runs only with the compiled solvers", field="run.solver",
                                 allowed=", ".join(INDEX))
        return _run_scipy(compiled, t0, t_end, y0, p, rtol, atol, max_step, out_t, out_y, sample_dt, k0)
    # A signal handler that raises while numba-compiled code calls back into the interpreter crashes
    # it (SIGSEGV, or a SystemError): Ctrl-C and SIGTERM are held until the call returns, and callers
    # keep each call short (the engine and the twin integrate in spans) so that they still act at once.
    with deferred_interrupts():
        status, t, y, k, n_ev, stats = compiled.integrate(
            INDEX[method], t0, t_end, y0.astype(float), p,
            (float(rtol), float(atol), 0.0, float(max_step), float(fixed_step), int(max_steps)),
            (out_t, out_y, 0.0, float(sample_dt), int(k0)),
            (compiled.event_direction, compiled.event_terminal, ev_t, ev_i, ev_y),
            (_NO_MEMORY if ecu_memory is None else ecu_memory, float(ecu_dt)))
    n_ev = min(n_ev, max_events)
    return SegmentResult(status, t, y, k, ev_t[:n_ev].copy(), ev_i[:n_ev].copy(), ev_y[:n_ev].copy(), stats)


def _run_scipy(compiled, t0, t_end, y0, p, rtol, atol, max_step, out_t, out_y, sample_dt, k0) -> SegmentResult:
    from scipy.integrate import solve_ivp

    n = y0.shape[0]
    dy = np.empty(n)
    J = np.empty((n, n))
    g = np.empty(len(compiled.event_names))

    def f(t, y):
        compiled.rhs(t, y, p, dy)
        return dy.copy()

    def jac(t, y):
        compiled.jac(t, y, p, J)
        return J.copy()

    def make_event(i):
        def ev(t, y):
            compiled.events(t, y, p, g)
            return g[i]

        ev.terminal = bool(compiled.event_terminal[i])
        ev.direction = float(compiled.event_direction[i])
        return ev

    events = [make_event(i) for i in range(len(g))]
    sol = solve_ivp(f, (t0, t_end), y0, method="Radau", rtol=rtol, atol=atol, jac=jac, dense_output=True,
                    events=events or None, max_step=max_step)
    t_last = float(sol.t[-1])
    k = k0
    while k < out_t.shape[0] and k * sample_dt <= t_last + 1e-12 * max(1.0, abs(t_last)):
        ts = max(k * sample_dt, t0)
        out_t[k] = ts
        out_y[k] = sol.sol(ts)
        k += 1
    times, index, states = [], [], []
    for i, (te, ye) in enumerate(zip(sol.t_events or [], sol.y_events or [])):
        for tt, yy in zip(te, ye):
            times.append(tt)
            index.append(i)
            states.append(yy)
    order = np.argsort(times)
    status = 1 if sol.status == 1 else (0 if sol.status == 0 else -1)
    if status < 0:
        raise SolverError(f"SciPy Radau failed at t = {t_last:.6g} s: {sol.message}")
    stats = np.array([sol.nfev, len(sol.t) - 1, 0, sol.njev], dtype=np.int64)
    return SegmentResult(status, t_last, sol.y[:, -1].copy(), k, np.array(times)[order],
                         np.array(index, dtype=np.int64)[order], np.array(states).reshape(-1, n)[order], stats)


def check_solver(name: str, source: str | None = None) -> str:
    """``name`` if it is a solver, else a clear error."""
    if name not in solver_names():
        raise UserInputError(f"unknown solver {name!r}", source=source, field="run.solver",
                             allowed=", ".join(solver_names()))
    return name


def failure_message(status: int, t: float, y: np.ndarray, state_names, method: str) -> str:
    """One line saying how and where the integration failed, and what to change."""
    pairs = list(zip(state_names, y))
    largest = sorted(pairs, key=lambda p: -abs(p[1]) if np.isfinite(p[1]) else -np.inf)[:6]
    values = ", ".join(f"{n} = {v:.6g}" for n, v in largest) + (", ..." if len(pairs) > 6 else "")
    if status == -1:
        return (f"{method}: step size underflow at t = {t:.9g} s, largest states [{values}]: the equations are "
                f"singular or extremely stiff there (check the parameters and the initial state; a stiff system "
                f"wants solver = \"rosenbrock\")")
    if status == -2:
        return f"{method}: too many steps before t = {t:.9g} s (raise run.max_steps or loosen rtol)"
    bad = [n for n, v in pairs if not np.isfinite(v)]
    return (f"{method}: state {', '.join(bad) or '?'} became non-finite at t = {t:.9g} s: the equations overflow "
            f"or leave their domain there (check the parameters and the initial state)")
