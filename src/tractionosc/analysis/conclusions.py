"""The paper's conclusions table (SPEC §4.6), computed: its method beside the rigorous one.

For each of the ten rows the full §3 model of the row's mode is built with the row's law
(partial sliding: the rational law with slip (6) or (5); full sliding: the Stribeck polynomial)
and parameters of one rear wheel of the ``ebus-18t`` preset (:func:`wheel_parameters`). Then

* the paper's method on the row's slice (:mod:`.bendixson`): Q, its classification, locus, eq. (3);
* the rigorous method on the model in relative coordinates (:mod:`.reduced`): the equilibrium
  branch over the row's parameter (motor torque, vehicle speed or mean speed) within the mode's
  region, its Hopf points with l₁, and the resulting excitation: ``soft`` (supercritical Hopf),
  ``hard`` (subcritical), ``none`` (no Hopf point: the steady state stays stable or loses stability
  through a real eigenvalue, i.e. a divergence, not an oscillation);
* a simulation of the reduced model next to the Hopf point (or at the middle of the region when
  there is none) that says whether a sustained oscillation was found (``limit_cycle_simulated``).

``agrees`` compares the paper's excitation with the rigorous one; ``why`` says where and why
they differ. Nothing in the table is typed in except the paper's own verdicts.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import sympy as sp

from ..laws import make_law
from ..laws.stribeck import BrakeTorque
from ..models import drive_model, locked_wheel
from ..params import load_parameters
from ..params.schema import G
from .bendixson import slice_divergence
from .hopf import AnalysisError, find_hopf
from .reduced import reduce_drive, reduce_locked

PAPER_ROWS = [
    (1, "traction/driven", "partial", ("x1", "V1"), "body 1 (x1, V1)", "conservative",
     "Q ≡ 0: \"the possibility of the occurrence of auto-oscillation\""),
    (2, "traction/driven", "partial", ("x2", "V2"), "wheel centre (x2, V2)", "none",
     "Q sign-constant: auto-oscillation cannot arise"),
    (3, "traction/driven", "partial", ("phi_k", "omega_k"), "wheel rotation (phi_k, omega_k)", "none",
     "Q sign-constant: auto-oscillation cannot arise"),
    (4, "traction/driven", "partial", ("phi_m", "omega_m"), "rotor (phi_m, omega_m)", "conservative",
     "Q ≡ 0: oscillation possible (as for body 1)"),
    (5, "traction/driven", "full", ("x2", "V2"), "wheel centre (x2, V2)", "soft",
     "Q sign-variable, L < 0: soft auto-oscillation for V21 < V2sk < V22"),
    (6, "traction/driven", "full", ("phi_k", "omega_k"), "wheel rotation (phi_k, omega_k)", "soft",
     "Q sign-variable, L < 0: soft auto-oscillation"),
    (7, "regenerative braking", "partial", ("x2", "V2"), "wheel centre (x2, V2)", "none",
     "Q sign-constant: oscillation processes cannot occur"),
    (8, "regenerative braking", "partial", ("phi_k", "omega_k"), "wheel rotation (phi_k, omega_k)", "none",
     "Q sign-constant: oscillation processes cannot occur"),
    (9, "complex braking", "partial", ("phi_k", "omega_k"), "wheel rotation (phi_k, omega_k)", "soft",
     "Q sign-variable, L < 0: soft excitation, dangerous in intensive braking"),
    (10, "braking, wheel locked", "full", ("x2", "V2"), "wheel centre (x2, V2)", "hard",
     "Q sign-variable, L > 0: hard (\"rigid\") excitation for 0 < V2sk < V21"),
]


@dataclass(frozen=True)
class WheelParameters:
    """One rear wheel of the bus, in the paper's Fig. 1 quantities (gear ratio 1: rotor at the wheel)."""

    sprung_mass: float
    wheel_mass: float
    stiffness: float
    wheel_inertia: float
    rotor_inertia: float
    shaft_stiffness: float
    radius: float
    normal_load: float
    mu_p: float = 0.8
    s_p: float = 0.12
    V21: float = 0.5
    V22: float = 1.0

    def drive(self) -> dict[str, float]:
        return {"sprung_mass": self.sprung_mass, "wheel_mass": self.wheel_mass, "stiffness": self.stiffness,
                "wheel_inertia": self.wheel_inertia, "rotor_inertia": self.rotor_inertia,
                "shaft_stiffness": self.shaft_stiffness, "radius": self.radius, "motor_torque": 0.0}

    @property
    def peak_force(self) -> float:
        return self.mu_p * self.normal_load

    def rational(self):
        return make_law("rational", {"mu_p": self.mu_p, "s_p": self.s_p, "fz": self.normal_load})

    def stribeck(self):
        # k such that the Stribeck maximum F(V21) equals the adhesion peak μ_p F_z
        g1 = (self.V21**2 + self.V22**2) / (3 * self.V21**2 * self.V22**2)
        g2 = 1 / (5 * self.V21**2 * self.V22**2)
        k = self.peak_force / (self.V21 * (1 - g1 * self.V21**2 + g2 * self.V21**4))
        return make_law("stribeck-poly", {"k": k, "V21": self.V21, "V22": self.V22})

    def brake(self) -> BrakeTorque:
        # eq. (20) with its maximum (40 % of the adhesion torque) at 2 m/s and its minimum at 4 m/s of
        # circumferential wheel speed (ω2/ω1 = 2 < √5, the validity condition)
        w1, w2 = 2.0 / self.radius, 4.0 / self.radius
        g3 = (w1**2 + w2**2) / (3 * w1**2 * w2**2)
        g4 = 1 / (5 * w1**2 * w2**2)
        k = 0.4 * self.peak_force * self.radius / (w1 * (1 - g3 * w1**2 + g4 * w1**4))
        return BrakeTorque(k=k, omega1=w1, omega2=w2)


def wheel_parameters(preset: str = "ebus-18t") -> WheelParameters:
    """Fig. 1 parameters of one rear wheel from the preset (sources: the preset's, see params show)."""
    b = load_parameters(preset).values
    tyres = 2 if b.tire.rear_dual else 1
    axle = b.suspension.rear_axle_mass
    return WheelParameters(
        sprung_mass=(b.vehicle.rear_axle_load - axle) / 2, wheel_mass=axle / 2,
        stiffness=tyres * b.tire.longitudinal_stiffness, wheel_inertia=b.tire.rear_wheel_inertia,
        rotor_inertia=b.drive.rotor_inertia * b.drive.gear_ratio**2, shaft_stiffness=b.drive.shaft_stiffness,
        radius=b.tire.rolling_radius, normal_load=b.vehicle.rear_axle_load * G / 2, mu_p=b.road.mu)


def _row_model(mode: str, sliding: str, w: WheelParameters):
    law = w.rational() if sliding == "partial" else w.stribeck()
    if mode.startswith("braking, wheel locked"):
        return locked_wheel(law, sprung_mass=w.sprung_mass, wheel_mass=w.wheel_mass, stiffness=w.stiffness)
    kind = {"traction/driven": "traction", "regenerative braking": "braking", "complex braking": "complex"}[mode]
    return drive_model(law, mode=kind, brake=w.brake() if kind == "complex" else None, **w.drive())


def _region(mode: str, sliding: str, model, w: WheelParameters) -> dict[str, np.ndarray]:
    r = w.radius
    if mode.startswith("braking, wheel locked"):
        v2 = np.linspace(0.01, 1.5 * w.V22, 400)
        return {"V2": v2}
    if sliding == "full":
        slide = np.linspace(0.01, 1.5 * w.V22, 300)
        v2 = np.full_like(slide, 5.0)
        return {"V2": v2, "omega_k": (v2 + slide) / r}
    V, S = np.meshgrid(np.linspace(1.0, 20.0, 40), np.linspace(-0.95, 0.95, 41) * w.s_p)
    V, S = V.ravel(), S.ravel()
    if mode == "traction/driven":
        omega = V / (r * (1 + S))  # s = (V2 − ωr)/(ωr)
    else:
        S = np.abs(S)
        omega = V * (1 - S) / r  # s = (V2 − ωr)/V2, braking side
    return {"V2": V, "omega_k": omega}


def _sliding_expr(model, mode, sliding):
    """The variable the locus Q = 0 is written in: V2sk in full sliding, the paper's slip in partial."""
    s = model.symbols
    if mode.startswith("braking, wheel locked"):
        return s["V2"] - s["road_speed"], "V2sk"
    if sliding == "partial":
        u = s["omega_k"] * s["radius"]
        return ((s["V2"] - u) / u, "s") if mode == "traction/driven" else ((s["V2"] - u) / s["V2"], "s")
    return s["V2"] - s["omega_k"] * s["radius"], "V2sk"


def _rigorous(mode: str, sliding: str, model, w: WheelParameters):
    """(reduced model, parameter, low, high, guess, hopf points, branch)."""
    adhesion_torque = w.peak_force * w.radius
    if mode.startswith("braking, wheel locked"):
        red = reduce_locked(model)
        param, low, high, guess = "speed", 0.02, 1.5 * w.V22, {}
    else:
        red = reduce_drive(model)
        if mode == "traction/driven" and sliding == "partial":
            # slip from 1 % of the peak up to the adhesion peak
            param, low, high, guess = "motor_torque", 0.02 * adhesion_torque, 0.99 * adhesion_torque, {"w": 0.01}
        elif mode == "traction/driven":
            param, low, high, guess = "motor_torque", 0.05 * adhesion_torque, 1.3 * adhesion_torque, {"w": 0.01}
        elif mode == "regenerative braking":
            param, low, high, guess = "motor_torque", -0.99 * adhesion_torque, -0.02 * adhesion_torque, {"w": -0.5}
        else:  # complex braking: regenerative torque fixed, vehicle speed varied across the brake law
            red.parameters["motor_torque"] = -0.3 * adhesion_torque
            param, low, high, guess = "speed", 1.0, 15.0, {"w": -0.05}
    try:
        points, branch = find_hopf(red, param, low, high, guess=guess)
    except AnalysisError:
        points, branch = [], None
    if sliding == "partial" and branch is not None:
        points = [h for h in points if _in_partial(red, h, mode, w)]
    return red, param, low, high, points, branch


def _in_partial(red, h, mode, w: WheelParameters) -> bool:
    wv = h.state["w"]
    V = red.parameters["speed"] if h.param != "speed" else h.value
    s = -wv / (V + wv) if mode == "traction/driven" else -wv / V
    return abs(s) < w.s_p


def _simulate_cycle(red, param, value, x_eq, amplitude_guess=0.05, decay_rate=1.0) -> bool:
    """Is there a sustained oscillation at ``param = value``? Start next to the equilibrium (kicked by
    ``amplitude_guess`` in the relative velocity) and run ten decay times of the slowest mode (at least
    20 s, at most 400 s): sustained means the last tenth still swings at least 90 % as wide as the
    tenth before it, and visibly."""
    from ..simulate import RunSettings, simulate

    x0 = np.asarray(x_eq, float).copy()
    idx = red.state_names.index("de") if "de" in red.state_names else 1
    x0[idx] += amplitude_guess
    t_end = float(np.clip(10.0 / max(abs(decay_rate), 1e-9), 20.0, 400.0))
    try:
        ds = simulate(red, x0, RunSettings(t_end=t_end, sample_rate=200.0, rtol=1e-8, atol=1e-10),
                      parameters={param: value})
    except Exception:  # a diverging run is no limit cycle
        return False
    y = ds[red.state_names[idx]].values
    n = len(y)
    last, before = y[9 * n // 10:], y[8 * n // 10: 9 * n // 10]
    if not np.all(np.isfinite(last)):
        return False
    return bool(np.ptp(last) > 1e-3 * max(1.0, abs(amplitude_guess)) and np.ptp(last) >= 0.9 * np.ptp(before))


def _decay_rate(branch, value) -> float:
    """|Re λ| of the slowest mode of the branch at ``value``."""
    if branch is None or not len(branch.values):
        return 1.0
    k = int(np.argmin(np.abs(branch.values - value)))
    return float(np.min(np.abs(branch.eigenvalues[k].real)))


def analyze_row(row, w: WheelParameters) -> dict[str, Any]:
    """One row of the paper's conclusions table computed: the paper's Bendixson verdict, the rigorous Hopf
    analysis and, where a cycle is predicted, a simulation of it."""
    number, mode, sliding, (pos, vel), slice_name, paper_exc, verdict = row
    model = _row_model(mode, sliding, w)
    region = _region(mode, sliding, model, w)
    variable, variable_name = _sliding_expr(model, mode, sliding)
    sl = slice_divergence(model, pos, vel, sliding=variable, sliding_name=variable_name, region=region)
    red, param, low, high, points, branch = _rigorous(mode, sliding, model, w)
    if points:
        excitation = "hard" if any(h.l1 > 0 for h in points) else "soft"
        h0 = points[0]
        side = 1.0 if h0.dmu * h0.l1 < 0 else -1.0
        probe = h0.value + side * 0.02 * (high - low) if excitation == "soft" else h0.value - side * 0.02 * (high - low)
        x_eq = list(h0.state.values())
        cycle = _simulate_cycle(red, param, probe, x_eq, amplitude_guess=0.05 if excitation == "soft" else 0.5,
                                decay_rate=_decay_rate(branch, probe))
    else:
        excitation = "none"
        mid = 0.5 * (low + high)
        cycle = False
        if branch is not None and len(branch.values):
            k = int(np.argmin(np.abs(branch.values - mid)))
            cycle = _simulate_cycle(red, param, float(branch.values[k]), branch.states[k],
                                    decay_rate=_decay_rate(branch, float(branch.values[k])))
    agrees = paper_exc == excitation
    why = _why(number, paper_exc, excitation, sl, points, branch, param)
    return {
        "row": number, "mode": mode, "sliding": sliding, "slice": slice_name,
        "Q": sp.sstr(sl.Q), "classification": sl.classification, "classification_method": sl.method,
        "locus": sl.locus_text(variable_name), "discriminant": sp.sstr(sl.discriminant) if sl.discriminant is not None else "",
        "L_paper": f"{sp.sstr(sl.L)} (sign over the region: {sl.L_sign})",
        "paper_excitation": paper_exc, "paper_verdict": verdict,
        "l1": [h.l1 for h in points],
        "hopf": [_hopf_entry(h, red, mode, w) for h in points],
        "excitation": excitation, "limit_cycle_simulated": cycle, "agrees": agrees, "why": why,
        "parameter": param, "range": [low, high],
        "folds": list(branch.folds) if branch is not None else [],
    }


def _hopf_entry(h, red, mode, w: WheelParameters) -> dict[str, Any]:
    entry = {"param": h.param, "value": h.value, "omega": h.omega, "frequency_hz": h.omega / (2 * math.pi),
             "l1": h.l1, "criticality": h.criticality}
    if "w" in h.state:
        V = h.value if h.param == "speed" else red.parameters["speed"]
        entry["sliding_velocity"] = -h.state["w"]  # V2sk
        entry["slip"] = (-h.state["w"] / (V + h.state["w"]) if mode == "traction/driven" else -h.state["w"] / V)
    else:
        entry["sliding_velocity"] = h.value  # locked wheel: V2sk is the mean speed
    return entry


def _why(number, paper, rigorous, sl, points, branch, param) -> str:
    if paper == rigorous:
        if rigorous == "none":
            return "agrees: no Hopf point, the steady sliding state stays stable over the region"
        return f"agrees: {rigorous} excitation ({', '.join(h.criticality for h in points)} Hopf)"
    if paper == "conservative":
        return ("differs: Q ≡ 0 only says this slice alone is conservative (erratum 6: Bendixson is then silent); "
                "coupled to the slipping tyre the whole system has no Hopf point and its steady state is stable")
    parts = []
    if rigorous == "none":
        unstable = branch is not None and np.any(branch.max_real > 0)
        if unstable:
            parts.append("the steady states in the falling range lose stability through a real eigenvalue "
                         "(a divergence: the slip runs away), not through a Hopf point")
        else:
            parts.append("no Hopf point in the region and the steady state stays stable")
    else:
        crit = ", ".join(f"{h.criticality} at {param} = {h.value:.4g} (l1 = {h.l1:.3g})" for h in points)
        parts.append(f"the rigorous analysis finds a {rigorous} excitation: {crit}")
    if sl.classification == "sign-variable":
        parts.append("a sign-variable Q does not imply a limit cycle (Bendixson only excludes cycles)")
    parts.append("eq. (3) is not the first Lyapunov coefficient (erratum 5)")
    return "differs: " + "; ".join(parts)


def conclusions_table(preset: str = "ebus-18t", progress=None) -> list[dict[str, Any]]:
    """The paper's ten conclusions (SPEC §4.6) for the wheel of ``preset``, one dict a row; ``progress(i, n)``
    is called after each."""
    w = wheel_parameters(preset)
    rows = []
    for i, row in enumerate(PAPER_ROWS):
        rows.append(analyze_row(row, w))
        if progress:
            progress(i + 1, len(PAPER_ROWS))
    return rows
