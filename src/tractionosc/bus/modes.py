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
"""

from __future__ import annotations

from dataclasses import dataclass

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


def modes(twin: BusTwin, at: float = 0.0, *, top: int = 3, closed_loop: bool = False) -> list[Mode]:
    """Modes of the linearised twin at time ``at``, oscillatory ones first by frequency, then real ones: of the
    open loop (the plant with the controllers' signals held) or of the closed loop (``closed_loop``)."""
    y = operating_point(twin, at)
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
