"""The analytic models of SPEC §3 (the paper's Fig. 1), each with any friction law of §2.

Sign convention: each contact force F is the force *on the body* and equals ``law(w)`` with the
sliding velocity w signed accordingly (see :mod:`.contact`). All models are built once as SymPy
systems; simulation compiles them, analysis differentiates them.

* :func:`belt_oscillator` — ``m ẍ + d ẋ + c x = F(v_b − ẋ)`` (the canonical reference).
* :func:`drive_model` — the traction/driven model of eq. (11) **corrected** (erratum 4: ẋ₁ = V₁,
  restoring spring ``V̇₁ = −(c/M)(x₁ − x₂)``, ``V̇₂ = (F + c(x₁ − x₂))/m``) and, with
  ``mode="braking"`` or ``"complex"``, the braking model of eq. (19): regenerative braking is a
  negative motor torque M_t, complex braking adds the brake torque ``M_k(ω_k)`` of eq. (20). The
  printed eq. (19) also reverses the sign of the shaft torque c_m(φ_m − φ_k) in both rotational
  equations (a repulsive torsional spring, the same slip as erratum 4); the model keeps the
  restoring spring of eq. (11). Gear ratio 1 as in the paper; optional dampers d (tyre) and d_m
  (shaft) default to 0, i.e. the paper's equations.
  F is the road's longitudinal force on the wheel (forward positive); the sliding velocity of the
  contact is V₂sk = V₂ − ω_k r_k, so the law argument is ``w = −V₂sk``. Partial sliding with the
  rational law uses slip (6) in traction and (5) in braking; full sliding uses V₂sk. Braking runs
  stop at the terminal events ``wheel_lock`` (ω_k falls to 0; the locked-wheel model takes over)
  and ``standstill`` (V₂ falls to 0).
* :func:`locked_wheel` — eq. (24): the wheel does not turn, ``V̇₂ = (F + c(x₁ − x₂))/m`` with
  ``w = v_road − V₂`` (v_road = 0: the road at rest).
"""

from __future__ import annotations

import sympy as sp

from ..errors import UserInputError
from ..laws import Law
from ..laws.stribeck import BrakeTorque
from ..slip import V_LOW
from .base import EventSpec, OutputSpec, StateSpec, SymbolicModel
from .contact import DEFAULT_EPS_SMOOTH, build_contact


def _sym(name: str, positive: bool = False) -> sp.Symbol:
    return sp.Symbol(name, positive=True) if positive else sp.Symbol(name, real=True)


def _add_extra_states(parts, states: list, rhs: dict, symbols: dict) -> None:
    """States a law brings with it (the LuGre bristle z) join the model's."""
    for spec, sym, expr in parts.extra_states:
        states.append(spec)
        rhs[spec.name] = expr
        symbols[spec.name] = sym


def _check_positive(values: dict[str, float], names: tuple[str, ...], model: str) -> None:
    for n in names:
        if not values[n] > 0:
            raise UserInputError(f"{n} must be > 0, got {values[n]}", field=f"model.{n}", allowed="> 0")


def belt_oscillator(law: Law, *, mass: float, stiffness: float, damping: float = 0.0, belt_speed: float,
                    eps_smooth: float = DEFAULT_EPS_SMOOTH) -> SymbolicModel:
    """``m ẍ + d ẋ + c x = F(v_b − ẋ)``: a mass on a spring, dragged by a belt through friction."""
    values = {"mass": mass, "stiffness": stiffness, "damping": damping, "belt_speed": belt_speed}
    _check_positive(values, ("mass", "stiffness"), "belt-oscillator")
    if damping < 0:
        raise UserInputError(f"damping must be >= 0, got {damping}", field="model.damping", allowed=">= 0")
    x, v = _sym("x"), _sym("v")
    m, c = _sym("mass", True), _sym("stiffness", True)
    d, vb = _sym("damping"), _sym("belt_speed")
    F = sp.Symbol("F", real=True)
    parts = build_contact(law, sliding_velocity=vb - v, force=F, eps_smooth=eps_smooth)
    states = [StateSpec("x", "m", "position of the mass"), StateSpec("v", "m/s", "velocity of the mass")]
    rhs = {"x": v, "v": (-c * x - d * v + F) / m}
    symbols = {"x": x, "v": v, "mass": m, "stiffness": c, "damping": d, "belt_speed": vb, **parts.symbols}
    _add_extra_states(parts, states, rhs, symbols)
    outputs = (
        OutputSpec("friction_force", F, "N", "friction force on the mass"),
        OutputSpec("relative_velocity", vb - v, "m/s", "belt speed minus mass speed"),
        OutputSpec("energy", m * v**2 / 2 + c * x**2 / 2, "J", "kinetic + spring energy"),
    )
    return SymbolicModel(
        name="belt-oscillator", description="m x'' + d x' + c x = F(v_b - x')",
        states=tuple(states), parameters={**values, **parts.parameters},
        parameter_units={"mass": "kg", "stiffness": "N/m", "damping": "N*s/m", "belt_speed": "m/s", **parts.units},
        symbols=symbols, rhs=rhs, outputs=outputs, contact=parts.contact,
        metadata={"law": law.family, "law_summary": law.summary})


DRIVE_UNITS = {"sprung_mass": "kg", "wheel_mass": "kg", "stiffness": "N/m", "damping": "N*s/m",
               "wheel_inertia": "kg*m**2", "rotor_inertia": "kg*m**2", "shaft_stiffness": "N*m/rad",
               "shaft_damping": "N*m*s/rad", "radius": "m", "motor_torque": "N*m"}
DRIVE_MODES = ("traction", "braking", "complex")


def drive_model(law: Law, *, mode: str = "traction", sprung_mass: float, wheel_mass: float, stiffness: float,
                wheel_inertia: float, rotor_inertia: float, shaft_stiffness: float, radius: float,
                motor_torque: float, damping: float = 0.0, shaft_damping: float = 0.0,
                brake: BrakeTorque | None = None, eps_smooth: float = DEFAULT_EPS_SMOOTH) -> SymbolicModel:
    """The 8-state model of eq. (11) corrected / eq. (19) (see module docstring)."""
    if mode not in DRIVE_MODES:
        raise UserInputError(f"unknown drive mode {mode!r}", field="model.type", allowed=", ".join(DRIVE_MODES))
    values = {"sprung_mass": sprung_mass, "wheel_mass": wheel_mass, "stiffness": stiffness, "damping": damping,
              "wheel_inertia": wheel_inertia, "rotor_inertia": rotor_inertia, "shaft_stiffness": shaft_stiffness,
              "shaft_damping": shaft_damping, "radius": radius, "motor_torque": motor_torque}
    _check_positive(values, ("sprung_mass", "wheel_mass", "stiffness", "wheel_inertia", "rotor_inertia",
                             "shaft_stiffness", "radius"), mode)
    for n in ("damping", "shaft_damping"):
        if values[n] < 0:
            raise UserInputError(f"{n} must be >= 0, got {values[n]}", field=f"model.{n}", allowed=">= 0")
    if mode == "complex" and brake is None:
        raise UserInputError("complex braking needs a [brake] law (brake-poly, eq. 20)", field="brake")
    names = ("x1", "V1", "x2", "V2", "phi_k", "omega_k", "phi_m", "omega_m")
    x1, V1, x2, V2, pk, wk, pm, wm = (_sym(n) for n in names)
    M, m, c, d = _sym("sprung_mass", True), _sym("wheel_mass", True), _sym("stiffness", True), _sym("damping")
    Jk, Jm, cm, dm = (_sym("wheel_inertia", True), _sym("rotor_inertia", True), _sym("shaft_stiffness", True),
                      _sym("shaft_damping"))
    r, Mt = _sym("radius", True), _sym("motor_torque")
    F = sp.Symbol("F", real=True)
    u = wk * r
    v2sk = V2 - u
    slip = (V2 - u) / u if mode == "traction" else (V2 - u) / V2  # eq. (6) traction, eq. (5) braking
    kappa = (u - V2) / sp.Max(sp.Abs(V2), V_LOW)
    parts = build_contact(law, sliding_velocity=-v2sk, force=F, slip=slip, kappa=kappa, eps_smooth=eps_smooth)
    brake_torque = sp.Integer(0)
    params = dict(values)
    units = dict(DRIVE_UNITS)
    symbols = {n: s for n, s in zip(names, (x1, V1, x2, V2, pk, wk, pm, wm))}
    symbols.update({"sprung_mass": M, "wheel_mass": m, "stiffness": c, "damping": d, "wheel_inertia": Jk,
                    "rotor_inertia": Jm, "shaft_stiffness": cm, "shaft_damping": dm, "radius": r,
                    "motor_torque": Mt, **parts.symbols})
    if mode == "complex":
        assert brake is not None
        bexpr = brake.expression(substitute=False)
        mapping = {}
        for name, sym in brake.parameter_symbols().items():
            new = sp.Symbol(f"brake.{name}", positive=True)
            mapping[sym] = new
            symbols[new.name] = new
            params[new.name] = float(brake.parameters()[name])
            units[new.name] = ""
        brake_torque = bexpr.xreplace(mapping).xreplace({brake.variable_symbols()["omega"]: wk})
    shaft = cm * (pm - pk) + dm * (wm - wk)
    spring = c * (x1 - x2) + d * (V1 - V2)
    rhs = {"x1": V1, "V1": -spring / M, "x2": V2, "V2": (F + spring) / m,
           "phi_k": wk, "omega_k": (shaft - F * r - brake_torque) / Jk,
           "phi_m": wm, "omega_m": (-shaft + Mt) / Jm}
    states = [StateSpec("x1", "m", "sprung mass position"), StateSpec("V1", "m/s", "sprung mass velocity"),
              StateSpec("x2", "m", "wheel centre position"), StateSpec("V2", "m/s", "wheel centre velocity"),
              StateSpec("phi_k", "rad", "wheel angle"), StateSpec("omega_k", "rad/s", "wheel speed"),
              StateSpec("phi_m", "rad", "rotor angle"), StateSpec("omega_m", "rad/s", "rotor speed")]
    _add_extra_states(parts, states, rhs, symbols)
    outputs = (
        OutputSpec("friction_force", F, "N", "road force on the wheel (forward positive)"),
        OutputSpec("sliding_velocity", v2sk, "m/s", "V2sk = V2 - omega_k r (paper's notation)"),
        OutputSpec("shaft_torque", shaft, "N*m", "torque of the shaft c_m between rotor and wheel"),
        OutputSpec("brake_torque", brake_torque, "N*m", "brake torque M_k(omega_k), eq. (20)"),
    )
    # braking ends where the analytic model ends: the wheel locks (continue with locked_wheel, eq. 24)
    # or the wheel centre comes to rest
    events = (EventSpec("wheel_lock", wk, -1, True), EventSpec("standstill", V2, -1, True)) if mode != "traction" else ()
    return SymbolicModel(
        name=mode, description=f"{mode} model: eq. (11) corrected" + (", eq. (19)/(20)" if mode != "traction" else ""),
        states=tuple(states), parameters={**params, **parts.parameters}, parameter_units={**units, **parts.units},
        symbols=symbols, rhs=rhs, outputs=outputs, events=events, contact=parts.contact,
        metadata={"law": law.family, "law_summary": law.summary, "mode": mode})


def locked_wheel(law: Law, *, sprung_mass: float, wheel_mass: float, stiffness: float, damping: float = 0.0,
                 road_speed: float = 0.0, eps_smooth: float = DEFAULT_EPS_SMOOTH) -> SymbolicModel:
    """Eq. (24): translation of body 1 and the locked wheel sliding on the road."""
    values = {"sprung_mass": sprung_mass, "wheel_mass": wheel_mass, "stiffness": stiffness, "damping": damping,
              "road_speed": road_speed}
    _check_positive(values, ("sprung_mass", "wheel_mass", "stiffness"), "locked-wheel")
    if damping < 0:
        raise UserInputError(f"damping must be >= 0, got {damping}", field="model.damping", allowed=">= 0")
    names = ("x1", "V1", "x2", "V2")
    x1, V1, x2, V2 = (_sym(n) for n in names)
    M, m, c, d, vr = (_sym("sprung_mass", True), _sym("wheel_mass", True), _sym("stiffness", True),
                      _sym("damping"), _sym("road_speed"))
    F = sp.Symbol("F", real=True)
    parts = build_contact(law, sliding_velocity=vr - V2, force=F, eps_smooth=eps_smooth)
    spring = c * (x1 - x2) + d * (V1 - V2)
    rhs = {"x1": V1, "V1": -spring / M, "x2": V2, "V2": (F + spring) / m}
    states = [StateSpec("x1", "m", "sprung mass position"), StateSpec("V1", "m/s", "sprung mass velocity"),
              StateSpec("x2", "m", "wheel centre position"), StateSpec("V2", "m/s", "wheel centre velocity")]
    symbols = {n: s for n, s in zip(names, (x1, V1, x2, V2))}
    symbols.update({"sprung_mass": M, "wheel_mass": m, "stiffness": c, "damping": d, "road_speed": vr,
                    **parts.symbols})
    _add_extra_states(parts, states, rhs, symbols)
    outputs = (OutputSpec("friction_force", F, "N", "road force on the wheel"),
               OutputSpec("sliding_velocity", V2 - vr, "m/s", "V2sk = V2 - v_road"))
    return SymbolicModel(
        name="locked-wheel", description="eq. (24): locked wheel, translation only", states=tuple(states),
        parameters={**values, **parts.parameters},
        parameter_units={"sprung_mass": "kg", "wheel_mass": "kg", "stiffness": "N/m", "damping": "N*s/m",
                         "road_speed": "m/s", **parts.units},
        symbols=symbols, rhs=rhs, outputs=outputs, contact=parts.contact, metadata={"law": law.family})
