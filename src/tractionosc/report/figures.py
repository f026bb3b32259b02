"""Figures of laws and tyres (matplotlib, Agg backend), written atomically as PNG."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from ..errors import UserInputError
from ..io_utils import atomic_path
from ..laws import Law, MagicFormulaTire

_LABELS = {"v": "sliding velocity v [m/s]", "s": "slip s [-]", "kappa": "longitudinal slip κ [-]",
           "omega": "wheel speed ω [rad/s]"}


def pyplot():
    """matplotlib's pyplot on the Agg backend (files, never a window): the one way the package draws."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def save_figure(fig: Any, path: str | Path, dpi: int = 120) -> Path:
    """Write ``fig`` atomically in the format its suffix names (``.png``, ``.svg``, ``.pdf``, ``.jpg``); inside
    :func:`~tractionosc.report.interactive.collecting`, its interactive twin is recorded too."""
    from .interactive import record

    fmt = {".jpg": "jpeg", ".jpeg": "jpeg"}.get(Path(path).suffix.lower(), Path(path).suffix.lower().lstrip(".") or "png")
    try:
        record(fig, path)
        with atomic_path(path) as tmp:
            fig.savefig(tmp, dpi=dpi, format=fmt, bbox_inches="tight")
    finally:
        pyplot().close(fig)
    return Path(path)


def law_curve(law: Law, low: float, high: float, n: int = 801) -> tuple[np.ndarray, np.ndarray]:
    """Sample the law's curve: its force in steady sliding (a law with states: with them at rest)."""
    x = np.linspace(low, high, n)
    return x, np.asarray(law.steady_force(x), dtype=float) * np.ones_like(x)


def plot_law(law: Law, path: str | Path, low: float | None = None, high: float | None = None,
             title: str | None = None) -> Path:
    """Draw one law over [low, high] (default: the family's example range; both finite, low below high) and
    save it."""
    if (low is None) != (high is None):
        raise UserInputError("give both ends of the range or neither", field="--range")
    if low is not None and not (math.isfinite(low) and math.isfinite(high)):
        raise UserInputError(f"must be finite, got {low} {high}", field="--range")
    if low is not None and not low < high:
        raise UserInputError(f"LOW must be below HIGH, got {low} {high}", field="--range")
    plt = pyplot()
    lo, hi = law.example_range if low is None or high is None else (low, high)
    x, y = law_curve(law, lo, hi)
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    name, kind = law.output
    static = law.static_limit(law.parameters()) if law.variables[0] == "v" else None
    if law.states:
        ax.plot(x, y, label="steady sliding (states at rest)")
        t, v, f = hysteresis_loop(law, amplitude=0.8 * hi, frequency=1.0)
        ax.plot(v, f, lw=0.8, label="dynamic, v = A sin(2π t), 1 Hz")
    elif static is not None:
        import sympy as sp

        from ..symbolic.namespaces import SYMPY

        ax.plot(x, y, label=f"smooth form: {law.summary}")
        speed = sp.Symbol("speed", positive=True)
        curve = sp.lambdify(speed, sp.sympify(law.kinetic_magnitude(speed, law.parameters(), SYMPY)), "numpy")
        kinetic = np.abs(np.asarray(curve(np.abs(x)), float) * np.ones_like(x))
        xs = np.concatenate([x[x < 0], [0, 0], x[x > 0]])
        ys = np.concatenate([-kinetic[x < 0], [-static, static], kinetic[x > 0]])
        ax.plot(xs, ys, "k--", lw=1, label="exact: |F| ≤ static limit sticking, kinetic curve sliding")
    else:
        ax.plot(x, y, label=law.summary)
    ax.axhline(0, color="0.7", lw=0.5)
    ax.axvline(0, color="0.7", lw=0.5)
    ax.set_xlabel(_LABELS.get(law.variables[0], law.variables[0]))
    ax.set_ylabel(f"{name} [{'N·m' if kind == 'torque' else 'N'}]")
    ax.set_title(title or law.family)
    ax.legend(fontsize=7, loc="best")
    ax.grid(alpha=0.3)
    return save_figure(fig, path)


def hysteresis_loop(law: Law, amplitude: float, frequency: float, periods: float = 2.0):
    """Force of a law with states (LuGre) under an imposed ``v = A sin(2π f t)``, its states integrated from rest
    with SciPy's Radau (such laws are stiff)."""
    from scipy.integrate import solve_ivp

    from ..symbolic.namespaces import NUMPY

    w = 2 * np.pi * frequency
    names = [name for name, _, _ in law.states]
    p = law.parameters()

    def rhs(t: float, z: np.ndarray) -> list[float]:
        rates = law.state_rates({"v": amplitude * np.sin(w * t), **dict(zip(names, z))}, p, NUMPY)
        return [float(rates[n]) for n in names]

    t = np.linspace(0.0, periods / frequency, 2001)
    sol = solve_ivp(rhs, (t[0], t[-1]), np.zeros(len(names)), method="Radau", t_eval=t, rtol=1e-8, atol=1e-12)
    v = amplitude * np.sin(w * sol.t)
    return sol.t, v, law(v, *sol.y)


def plot_tire(tire: MagicFormulaTire, path: str | Path, loads: Sequence[float] | None = None) -> Path:
    """Forces and moments of a Magic Formula tyre at several loads: F_x–κ, F_y–α, M_z–α (aligning), M_x–α
    (overturning), M_y–κ (rolling resistance) and the pneumatic trail t–α; the other slip zero, ISO-W signs."""
    if loads and any(not (math.isfinite(fz) and fz > 0) for fz in loads):
        raise UserInputError(f"loads must be finite and > 0, got {', '.join(f'{fz:g}' for fz in loads)}",
                             field="--load")
    plt = pyplot()
    fz0 = tire.nominal_load
    loads = list(loads) if loads else [0.5 * fz0, fz0, 1.5 * fz0]
    kappa = np.linspace(-1.0, 1.0, 801)
    alpha = np.radians(np.linspace(-20, 20, 801))
    fig, axes = plt.subplots(2, 3, figsize=(14, 7.5))
    panels = [(axes[0, 0], "kappa", "fx", "Fx [kN]", 1e3), (axes[0, 1], "alpha", "fy", "Fy [kN]", 1e3),
              (axes[0, 2], "alpha", "mz", "Mz [N·m]", 1.0), (axes[1, 0], "alpha", "mx", "Mx [N·m]", 1.0),
              (axes[1, 1], "kappa", "my", "My [N·m]", 1.0), (axes[1, 2], "alpha", "trail", "trail t [mm]", 1e-3)]
    for fz in loads:
        along_k = tire.evaluate(fz=fz, kappa=kappa)
        along_a = tire.evaluate(fz=fz, alpha=alpha)
        for ax, axis, key, _, scale in panels:
            x, out = (kappa, along_k) if axis == "kappa" else (np.degrees(alpha), along_a)
            ax.plot(x, out[key] / scale, label=f"Fz = {fz / 1e3:.1f} kN")
    for ax, axis, _, label, _ in panels:
        ax.set_xlabel("longitudinal slip κ [-]" if axis == "kappa" else "slip angle α [deg]")
        ax.set_ylabel(label)
    road = f", μ_road = {tire.mu_road:g}" if tire.mu_road else ""
    fig.suptitle(f"{Path(tire.tir.path).name} ({tire.tir.format_label}{road}; ISO-W, limit checks on)", fontsize=10)
    for ax in axes.ravel():
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
        ax.axhline(0, color="0.7", lw=0.5)
    return save_figure(fig, path)
