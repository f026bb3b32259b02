"""Relative-coordinate reductions of the §3 drive models, where steady sliding is an equilibrium.

The drive models (eq. 11 corrected, eq. 19) have no equilibrium: under a constant torque the
vehicle accelerates. Their right-hand sides depend on the positions only through the spring
deflections e = x₁ − x₂ and θ = φ_m − φ_k, so the motion relative to the steadily accelerating
state is autonomous in (e, ė, θ, θ̇, w) with w = ω_k r − V₂ the sliding velocity of the contact
(law argument, = −V₂sk). The law may also depend on the vehicle speed V₂ itself (the slips of eqs.
(5)/(6) divide by it, the brake torque of eq. (20) depends on ω_k = (V₂ + w)/r); V₂ is then frozen
as the parameter ``speed`` (a quasi-static reduction: the speed changes slowly against the drive's
oscillations). For full sliding with the Stribeck polynomial the reduction is exact.

The locked wheel (eq. 24) reduces to (e, ė) about the mean speed V̄ = (M V₁ + m V₂)/(M + m),
frozen as ``speed``: V₁ = V̄ + m ė/(M + m), V₂ = V̄ − M ė/(M + m).

Both are derived from the full model's SymPy right-hand side by substitution, so they stay the
same equations (tests check their eigenvalues against the full Jacobian's).
"""

from __future__ import annotations

import sympy as sp

from ..models.base import OutputSpec, StateSpec, SymbolicModel


def reduce_drive(model: SymbolicModel) -> SymbolicModel:
    """The drive model in relative coordinates (the wheel's motion relative to the sprung mass), the reduction
    the Hopf analysis of the traction/braking modes uses."""
    s = model.symbols
    field = model.vector_field("smooth")
    f = {n: field[i] for i, n in enumerate(model.state_names)}
    e, de, th, dth, w = (sp.Symbol(n, real=True) for n in ("e", "de", "th", "dth", "w"))
    speed = sp.Symbol("speed", positive=True)
    r = s["radius"]
    subs = {s["x1"]: e + s["x2"], s["V1"]: de + s["V2"], s["phi_m"]: th + s["phi_k"], s["omega_m"]: dth + s["omega_k"]}
    back = {s["omega_k"]: (speed + w) / r, s["V2"]: speed}

    def rel(expr):
        # no simplification needed: x1 − x2 → e and φ_m − φ_k → θ cancel exactly on substitution
        return expr.xreplace(subs).xreplace(back)

    rhs = {"e": de, "de": rel(f["V1"] - f["V2"]), "th": dth, "dth": rel(f["omega_m"] - f["omega_k"]),
           "w": rel(r * f["omega_k"] - f["V2"])}
    states = [StateSpec("e", "m", "x1 - x2"), StateSpec("de", "m/s", "V1 - V2"),
              StateSpec("th", "rad", "phi_m - phi_k"), StateSpec("dth", "rad/s", "omega_m - omega_k"),
              StateSpec("w", "m/s", "omega_k r - V2 = -V2sk")]
    symbols = {n: sym for n, sym in zip(("e", "de", "th", "dth", "w"), (e, de, th, dth, w))}
    for extra in model.states[8:]:  # e.g. the LuGre bristle state
        rhs[extra.name] = rel(f[extra.name])
        states.append(extra)
        symbols[extra.name] = s[extra.name]
    params = dict(model.parameters)
    params["speed"] = 5.0
    units = dict(model.parameter_units, speed="m/s")
    symbols.update({k: s[k] for k in model.parameters})
    symbols["speed"] = speed
    outputs = (OutputSpec("sliding_velocity", -w, "m/s", "V2sk"),)
    return SymbolicModel(name=f"{model.name}-relative", description=f"{model.description}, relative coordinates",
                         states=tuple(states), parameters=params, parameter_units=units, symbols=symbols, rhs=rhs,
                         outputs=outputs, metadata=dict(model.metadata, reduced_from=model.name))


def reduce_locked(model: SymbolicModel) -> SymbolicModel:
    """The locked-wheel model (eq. 24) in relative coordinates, for its Hopf analysis."""
    s = model.symbols
    field = model.vector_field("smooth")
    f = {n: field[i] for i, n in enumerate(model.state_names)}
    e, de = sp.Symbol("e", real=True), sp.Symbol("de", real=True)
    speed = sp.Symbol("speed", real=True)
    M, m = s["sprung_mass"], s["wheel_mass"]
    subs = {s["x1"]: e + s["x2"], s["V1"]: speed + m * de / (M + m), s["V2"]: speed - M * de / (M + m)}
    rhs = {"e": de, "de": (f["V1"] - f["V2"]).xreplace(subs)}
    params = dict(model.parameters)
    params["speed"] = 1.0
    symbols = {"e": e, "de": de, **{k: s[k] for k in model.parameters}, "speed": speed}
    return SymbolicModel(name="locked-wheel-relative", description="eq. (24), relative to the mean speed",
                         states=(StateSpec("e", "m", "x1 - x2"), StateSpec("de", "m/s", "V1 - V2")),
                         parameters=params, parameter_units=dict(model.parameter_units, speed="m/s"),
                         symbols=symbols, rhs=rhs, metadata=dict(model.metadata, reduced_from=model.name))
