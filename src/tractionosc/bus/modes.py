"""Modal analysis of the twin: linearisation at an operating point, modes with their dominant states.

The Jacobian ``A = ∂f/∂y`` (central differences of the compiled right-hand side, :func:`.model.jac`)
is taken at the state the scenario reaches at time ``T`` with the inputs of that instant held.
Open loop (the default): the plant alone, the controllers' signals (pedals, steering and brake commands,
motor torque commands) held at their values at that instant. Closed loop (``closed_loop=True``, ``modes
--closed-loop``): plant and controllers together, the controllers' states included, so feedback such as the
driver's speed PI or the traction control's torque cut enters the modes. In both, positions (X, Y, yaw,
distance), the steering actuator, the driver's speed integral and the energy accumulators are left out: with
the path held they do not feed back into the vehicle's modes. For each eigenvalue ``λ = σ ± iω_d`` a mode is
reported with ``frequency_hz = |ω_d| / 2π`` (the damped frequency), ``damping_ratio = −σ/|λ|``
(negative: the operating point is unstable in that mode — the linear signature of a
self-excited oscillation) and its dominant states by participation factor
``p_ki = |l_k r_ki| / Σ_j |l_j r_ji|`` (right and left eigenvectors, Pérez-Arriaga et al. 1982),
which does not depend on the units of the states.

**Sampled controllers** (the control unit's, ``[ecu]``). Their commands are held between the unit's ticks, so
the closed loop is a sampled-data system, not an ODE: its linearisation is the map over one tick ``T`` of the
state ``z = (y, w_d)`` (the twin's state and the unit's dynamic memory: filter states, integrals, pending
commands) — the tick, then the flow with the commands held::

    z_{k+1} = diag(e^{A T}, I) · G · z_k,      A = ∂f/∂y (held commands are states of zero rate),
                                                G = ∂(tick)/∂z (central differences of the compiled tick)

whose eigenvalues ``μ`` are mapped to ``λ = ln μ / T`` (the continuous-time equivalent; ``|μ| < 1`` ⇔ stable).
This is exact for the linearised loop with its zero-order hold and computation delay; a continuous-time
Jacobian would miss both. The memory a controller marks as logic (flags, counters, the onset detector's state
machine: ``linear_memory``) is held at its value, and its amplitude limits (``LIMITS``, the active damping's
largest correction) are lifted: a small-signal model, valid while the loop stays inside them.
:func:`gain_margin` scales a controller's gains in that map.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.linalg

from .twin import BusTwin

EXCLUDED = ("x", "y", "yaw", "dist", "steer", "speed_int", "work", "dissipated")


@dataclass(frozen=True)
class Mode:
    frequency_hz: float
    damping_ratio: float
    eigenvalue: complex
    dominant_states: list[str]
    participation: list[float]

    def as_dict(self) -> dict:
        return {"frequency_hz": self.frequency_hz, "damping_ratio": self.damping_ratio,
                "eigenvalue_real": self.eigenvalue.real, "eigenvalue_imag": self.eigenvalue.imag,
                "dominant_states": self.dominant_states, "participation": self.participation}


def operating_point(twin: BusTwin, at: float) -> np.ndarray:
    """The twin's state at time ``at`` of its scenario (the run up to it), the point the modal table linearises
    at."""
    if at < 0 or at > twin.scenario.t_end:
        from ..errors import UserInputError

        raise UserInputError(f"--at {at} s is outside the scenario (0 to {twin.scenario.t_end:g} s)", field="--at")
    if at == 0:
        return twin.y0.copy()
    t, y, stats, status, wall = twin.integrate(t_end=at)
    if status == 1 and t[-1] < at - 1e-9:
        from ..errors import UserInputError

        raise UserInputError(f"the scenario ends at t = {t[-1]:.3f} s (the bus came to rest) before --at {at} s",
                             field="--at")
    return y[-1]


def operating_state(twin: BusTwin, at: float) -> tuple[np.ndarray, np.ndarray]:
    """The twin's state and its control unit's memory at time ``at`` (the run up to it)."""
    y = operating_point(twin, at)
    return y, (twin.last_memory if at > 0 else twin.memory.copy())


def jacobian(twin: BusTwin, t: float, y: np.ndarray, *, closed_loop: bool = False) -> np.ndarray:
    """∂f/∂y at (t, y), from the compiled entry points: of the plant alone with the controllers' signals held
    at their values there (open loop, the plant's states), or of plant and controllers together (closed loop,
    the controllers' states included)."""
    cm = twin.compiled()
    if closed_loop:
        n = twin.layout.n_states
        J = np.empty((n, n))
        cm.jac(t, y, twin.p, J)
        return J
    n = twin.layout.n_plant_states
    J = np.empty((n, n))
    cm.open_loop_jac(t, y, twin.p, n, J)
    return J


def _linear_memory(twin: BusTwin) -> np.ndarray:
    """Indices of the control unit's memory that the linearisation perturbs (see module docstring)."""
    from .controllers import BuildContext, is_sampled

    ctx = BuildContext(twin.params.values, twin.scenario, twin.layout, {}, 0.0)
    masks = []
    for choice in twin.controllers:
        if not is_sampled(choice.module):
            continue
        size = choice.module.memory(choice.settings, ctx).size
        mask = (np.asarray(choice.module.linear_memory(choice.settings, ctx), bool)
                if hasattr(choice.module, "linear_memory") else np.ones(size, bool))
        masks.append(mask)
    return np.flatnonzero(np.concatenate(masks)) if masks else np.zeros(0, int)


def tick_map(twin: BusTwin, t: float, y: np.ndarray, w: np.ndarray) -> tuple[np.ndarray, list[str]]:
    """The one-tick map's Jacobian ``M`` over ``(y, w_d)`` at ``(t, y, w)`` and the names of its variables."""
    cm = twin.compiled()
    T = twin.ecu_dt
    n = y.size
    dyn = _linear_memory(twin)
    z0 = np.concatenate([y, w[dyn]])

    def tick(z):
        yy = z[:n].copy()
        ww = w.copy()
        ww[dyn] = z[n:]
        cm.ecu(t, yy, twin.p, ww)
        return np.concatenate([yy, ww[dyn]])

    limits = _amplitude_limits(twin)
    saved = twin.p[limits].copy()
    twin.p[limits] = 1e300  # small-signal: an amplitude limit is not a gain (see module docstring)
    try:
        G = _tick_jacobian(tick, z0)
    finally:
        twin.p[limits] = saved
    J = np.empty((n, n))
    cm.jac(t, y, twin.p, J)
    flow = np.eye(z0.size)
    flow[:n, :n] = scipy.linalg.expm(J * T)
    names = twin.layout.state_names() + [f"ecu_memory[{i}]" for i in dyn]
    return flow @ G, names


def _amplitude_limits(twin: BusTwin) -> np.ndarray:
    """Indices in the parameter vector of the sampled controllers' amplitude limits (their ``LIMITS``)."""
    from .layout import controller_slots

    out = []
    for k, choice in enumerate(twin.controllers):
        c = controller_slots(twin.p, k)[0]
        out += [c + int(getattr(choice.module.Q, name)) for name in getattr(choice.module, "LIMITS", ())]
    return np.array(out, int)


def _tick_jacobian(tick, z0: np.ndarray) -> np.ndarray:
    """Central differences of the tick map at ``z0``."""
    G = np.empty((z0.size, z0.size))
    for j in range(z0.size):
        h = 1e-7 * max(1.0, abs(z0[j]))
        zp, zm = z0.copy(), z0.copy()
        zp[j] += h
        zm[j] -= h
        G[:, j] = (tick(zp) - tick(zm)) / (2 * h)
    return G


def _discrete_modes(M: np.ndarray, names: list[str], T: float, top: int) -> list[Mode]:
    keep = [i for i, nm in enumerate(names) if nm not in EXCLUDED]
    mu, vl, vr = scipy.linalg.eig(M[np.ix_(keep, keep)], left=True, right=True)
    kept = [names[i] for i in keep]
    out = []
    for k in range(len(mu)):
        if abs(mu[k]) < 1e-9 or mu[k].imag < -1e-12:
            continue  # a pure delay (an unused slot of the command FIFO), or the second of a conjugate pair
        lam = np.log(mu[k]) / T
        part = np.abs(vl[:, k].conj() * vr[:, k])
        part = part / part.sum() if part.sum() > 0 else part
        order = np.argsort(part)[::-1][:top]
        mag = abs(lam)
        out.append(Mode(frequency_hz=float(abs(lam.imag) / (2 * np.pi)),
                        damping_ratio=float(-lam.real / mag) if mag > 0 else 0.0, eigenvalue=complex(lam),
                        dominant_states=[kept[i] for i in order], participation=[float(part[i]) for i in order]))
    return out


def unstable_count(M: np.ndarray, names: list[str]) -> int:
    """How many eigenvalues of the tick map lie outside the unit circle, without the states left out of the modes
    (positions and accumulators are integrators, |μ| = 1 whatever the loop does)."""
    keep = [i for i, nm in enumerate(names) if nm not in EXCLUDED]
    return int(np.count_nonzero(np.abs(scipy.linalg.eigvals(M[np.ix_(keep, keep)])) > 1.0 + 1e-9))


def gain_margin(twin: BusTwin, controller: str, at: float, *, limit: float = 100.0) -> dict[str, Any]:
    """How far the gains of ``controller`` (its module's ``GAINS``: entries of its parameter block) can be scaled,
    all by one factor k, before the linearised sampled-data loop at time ``at`` loses stability: the factor above
    1 (``upper``) and below 1 (``lower``) at which one more eigenvalue of the tick map leaves the unit circle than
    at k = 1 (an operating point may be unstable in a mode the controller does not touch — a wheel sliding on the
    falling part of its tyre curve, the yaw of a bus spinning on ice: ``unstable_at_nominal`` counts them), None
    where it stays as stable up to ``limit`` (down to 1/limit); with ``upper_db``, ``lower_db`` = 20 log10 k."""
    from .layout import controller_slots

    module = dict((c.name, c.module) for c in twin.controllers)[controller]
    c = controller_slots(twin.p, twin.chain.index(controller))[0]
    idx = [c + int(getattr(module.Q, g)) for g in module.GAINS]
    y, w = operating_state(twin, at)
    base = twin.p[idx].copy()

    def count(k):
        twin.p[idx] = base * k
        try:
            return unstable_count(*tick_map(twin, at, y, w))
        finally:
            twin.p[idx] = base

    nominal = count(1.0)

    def edge(stable_k, unstable_k):  # bisection in log k between a factor as stable as nominal and one less
        for _ in range(30):
            mid = math.sqrt(stable_k * unstable_k)
            if count(mid) > nominal:
                unstable_k = mid
            else:
                stable_k = mid
        return math.sqrt(stable_k * unstable_k)

    found = {}
    for name, factor in (("upper", 2.0), ("lower", 0.5)):
        k, found[name] = 1.0, None
        while (k < limit) if factor > 1 else (k > 1.0 / limit):
            if count(k * factor) > nominal:
                found[name] = edge(k, k * factor)
                break
            k *= factor
    return {"upper": found["upper"], "lower": found["lower"], "unstable_at_nominal": nominal,
            "upper_db": 20 * math.log10(found["upper"]) if found["upper"] else None,
            "lower_db": 20 * math.log10(found["lower"]) if found["lower"] else None}


def modes(twin: BusTwin, at: float = 0.0, *, top: int = 3, closed_loop: bool = False,
          sampled: bool | None = None, state: tuple[np.ndarray, np.ndarray] | None = None) -> list[Mode]:
    """Modes of the linearised twin at time ``at``, oscillatory ones first by frequency, then real ones: of the
    open loop (the plant with the controllers' signals held) or of the closed loop (``closed_loop``): with
    sampled controllers in the chain the sampled-data loop's (see module docstring) unless ``sampled=False``
    (their commands then held, the continuous controllers' loops closed). ``state`` is the run's state and
    control-unit memory at ``at`` (:func:`operating_state`) when the caller has them: the run up to ``at`` is
    then not made again."""
    if closed_loop and (twin.ecu_dt > 0.0 if sampled is None else sampled):
        y, w = state if state is not None else operating_state(twin, at)
        M, names = tick_map(twin, at, y, w)
        result = _discrete_modes(M, names, twin.ecu_dt, top)
        result.sort(key=lambda m: (m.frequency_hz == 0.0, m.frequency_hz))
        return result
    y = state[0] if state is not None else operating_point(twin, at)
    A_full = jacobian(twin, at, y, closed_loop=closed_loop)
    names = twin.layout.state_names()[:A_full.shape[0]]
    keep = [i for i, n in enumerate(names) if n not in EXCLUDED]
    A = A_full[np.ix_(keep, keep)]
    lam, vl, vr = scipy.linalg.eig(A, left=True, right=True)
    kept_names = [names[i] for i in keep]
    result = []
    for k in range(len(lam)):
        if lam[k].imag < -1e-9:
            continue  # one of each conjugate pair
        part = np.abs(vl[:, k].conj() * vr[:, k])
        part = part / part.sum() if part.sum() > 0 else part
        order = np.argsort(part)[::-1][:top]
        mag = abs(lam[k])
        result.append(Mode(frequency_hz=float(abs(lam[k].imag) / (2 * np.pi)),
                           damping_ratio=float(-lam[k].real / mag) if mag > 0 else 0.0,
                           eigenvalue=complex(lam[k]), dominant_states=[kept_names[i] for i in order],
                           participation=[float(part[i]) for i in order]))
    result.sort(key=lambda m: (m.frequency_hz == 0.0, m.frequency_hz))
    return result


#: States whose participation makes a mode a drive-line mode: the motors' (rotor, twist, air-gap torque), and the
#: control unit's that act on them (held commands, filter states, integrals).
DRIVE_LINE_STATES = ("rotor", "twist", "torque_", "ad_torque", "tcs_cut", "regen_cut", "ecu_memory")
DRIVE_LINE_BAND = (1.0, 30.0)


def drive_line_modes(mode_list: list[Mode], *, share: float = 0.25) -> list[Mode]:
    """The oscillatory modes in 1–30 Hz in which the drive line's states (:data:`DRIVE_LINE_STATES`) hold at
    least ``share`` of the participation (of the ``top`` states the table kept)."""
    return _modes_held_by(mode_list, DRIVE_LINE_STATES, DRIVE_LINE_BAND, share)


def _modes_held_by(mode_list: list[Mode], prefixes: tuple[str, ...], band: tuple[float, float],
                   share: float) -> list[Mode]:
    """The modes in ``band`` (Hz) whose dominant states starting with ``prefixes`` hold at least ``share`` of the
    participation."""
    out = []
    for m in mode_list:
        held = sum(p for s, p in zip(m.dominant_states, m.participation) if s.startswith(prefixes))
        if band[0] <= m.frequency_hz <= band[1] and held >= share:
            out.append(m)
    return out


def drive_damping(mode_list: list[Mode]) -> float | None:
    """The smallest damping ratio of the drive-line modes (:func:`drive_line_modes`), or None without one."""
    found = drive_line_modes(mode_list)
    return min(m.damping_ratio for m in found) if found else None


#: States whose participation makes a mode an axle mode: the unsprung coordinates (corner or beam heave, beam
#: roll) and the rear housing's wind-up.
AXLE_STATES = ("zu_", "wu_", "phi_", "windup_")
AXLE_BAND = (1.0, 80.0)


def axle_modes(mode_list: list[Mode], *, share: float = 0.25) -> list[Mode]:
    """The oscillatory modes in 1–80 Hz in which the axles' states (:data:`AXLE_STATES`) hold at least ``share``
    of the participation: wheel hop, a beam's roll, the housing's wind-up."""
    return _modes_held_by(mode_list, AXLE_STATES, AXLE_BAND, share)


def _least(found: list[Mode]) -> dict[str, Any] | None:
    if not found:
        return None
    m = min(found, key=lambda m: m.damping_ratio)
    return {"damping_ratio": m.damping_ratio, "frequency_hz": m.frequency_hz, "dominant_states": m.dominant_states}


def damping_along(twin: BusTwin, times, *, closed_loop: bool = True, end: float | None = None) -> list[dict[str, Any]]:
    """The least damping ratio along a run: at each of ``times`` (s) the modes of the loop there (:func:`modes`),
    and of them the least damped drive-line mode (:func:`drive_line_modes`), axle mode (:func:`axle_modes`) and
    oscillatory mode of any kind above 0.5 Hz, each with its frequency and dominant states, beside the speed and
    the driven wheels' slip there. Times past the run's end (``end``, s; the bus came to rest) are left out. Each
    time is a run from the start (the control unit's memory must be the run's own)."""
    from .layout import O, S

    if end is None:  # the run's end (the caller who has the run gives it)
        end = float(twin.integrate()[0][-1])
    rows = []
    for at in (float(t) for t in times if 0.0 <= float(t) <= end):
        y, memory = operating_state(twin, at)
        found = modes(twin, at, closed_loop=closed_loop, state=(y, memory))
        out = twin.outputs(np.array([at]), y[None, :])[0]
        slips = [float(out[O.SLIP + w]) for w in sorted(set(twin.layout.motor_wheels))]
        vx = float(y[S.VX])
        rows.append({"t": at, "vx": vx, "slip": slips,
                     "drive_line": _least(drive_line_modes(found)), "axle": _least(axle_modes(found)),
                     "any": _least([m for m in found if m.frequency_hz >= 0.5])})
    return rows

