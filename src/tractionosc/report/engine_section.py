"""The simulation-engine part of the report: stick-slip periods, belt oscillator runs, traction run — drawn from
:func:`tractionosc.studies.engine_demos.engine_demos`."""

from __future__ import annotations

from pathlib import Path

from ..studies.engine_demos import COULOMB, STRIBECK, EngineDemos
from .figures import pyplot, save_figure


def period_table(demos: EngineDemos) -> list[str]:
    """Simulated stick-slip periods of the belt oscillator against the exact formula and the paper's, as
    Markdown rows."""
    lines = ["| R1 [N] | R2 [N] | m [kg] | c [N/m] | v_b [m/s] | simulated τ [s] | exact τ [s] | paper τ [s] | "
             "sim. vs exact | paper vs exact | T_ст [s] |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in demos.periods:
        lines.append(f"| {r.static:g} | {r.kinetic:g} | {r.mass:g} | {r.stiffness:g} | {r.belt_speed:g} | "
                     f"{r.simulated:.9f} | {r.exact:.9f} | {r.paper:.6f} | {r.relative_error:.1e} | "
                     f"{100 * r.paper_error:.1f} % | {r.conservative:.4f} |")
    return lines


def coulomb_figure(demos: EngineDemos, path: Path) -> Path:
    """Phase portrait and time history of the Coulomb belt oscillator's stick-slip cycle."""
    plt = pyplot()
    ds = demos.coulomb
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 3.8))
    t = ds.time.values
    a1.plot(t, ds.x.values, label="x [m]")
    a1.plot(t, ds.v.values, label="v [m/s]")
    a1.fill_between(t, -0.6, 1.3, where=ds.stuck.values.astype(bool), color="0.85", label="stuck")
    a1.set_xlabel("t [s]")
    a1.legend(fontsize=7)
    a1.set_title(f"Coulomb belt oscillator, exact stick-slip (R1 = {COULOMB['static']:g}, R2 = {COULOMB['kinetic']:g}, "
                 f"v_b = {COULOMB['belt_speed']:g})", fontsize=9)
    a2.plot(ds.x.values, ds.v.values, lw=0.8)
    a2.set_xlabel("x [m]")
    a2.set_ylabel("v [m/s]")
    a2.set_title("phase portrait from rest: onto the stick-slip cycle", fontsize=9)
    for ax in (a1, a2):
        ax.grid(alpha=0.3)
    return save_figure(fig, path)


def stribeck_figure(demos: EngineDemos, path: Path) -> tuple[Path, list[str]]:
    """Phase portraits at several belt speeds and the settled amplitude against belt speed (a sweep)."""
    plt = pyplot()
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.0))
    for vb, ds in demos.portraits:
        a1.plot(ds.x.values, ds.v.values, lw=0.7, label=f"v_b = {vb} m/s")
    a1.set_xlabel("x [m]")
    a1.set_ylabel("v [m/s]")
    a1.set_title("Stribeck belt oscillator: growth onto limit cycles", fontsize=9)
    a1.legend(fontsize=7)
    speeds, amp = demos.sweep_speeds, demos.sweep_amplitudes
    a2.plot(speeds, amp, "o-")
    a2.axvspan(STRIBECK["V21"], STRIBECK["V22"], color="orange", alpha=0.15, label="F' < 0 (V21 < v_b < V22)")
    a2.set_xlabel("belt speed v_b [m/s]")
    a2.set_ylabel("settled velocity amplitude [m/s]")
    a2.set_title("sweep over belt speed (tractionosc sweep, 2 workers)", fontsize=9)
    a2.legend(fontsize=7)
    for ax in (a1, a2):
        ax.grid(alpha=0.3)
    table = ["| v_b [m/s] | " + " | ".join(f"{v:g}" for v in speeds) + " |",
             "|---" * (len(speeds) + 1) + "|",
             "| amplitude of v [m/s] | " + " | ".join(f"{a:.3f}" for a in amp) + " |"]
    return save_figure(fig, path), table


def traction_figure(demos: EngineDemos, path: Path) -> Path:
    """Two runs of the traction model: steady slip on the rising branch, and past the hump."""
    plt = pyplot()
    fig, axes = plt.subplots(3, 1, figsize=(9, 6.5), sharex=True)
    for torque, ds in demos.traction:
        t = ds.time.values
        label = f"M_t = {torque / 1e3:g} kN·m"
        axes[0].plot(t, -ds.sliding_velocity.values, label=label)
        axes[1].plot(t, ds.omega_m.values - ds.omega_k.values, label=label, lw=0.8)
        axes[2].plot(t, ds.shaft_torque.values, label=label)
    axes[0].axhspan(0.5, 0.9, color="orange", alpha=0.15, label="falling branch V21 < w < V22")
    axes[0].set_ylabel("w = ω_k r − V2 [m/s]")
    axes[1].set_ylabel("ω_m − ω_k [rad/s]")
    axes[2].set_ylabel("shaft torque [N·m]")
    axes[2].set_xlabel("t [s]")
    axes[0].set_title("traction model, eq. (11) corrected, Stribeck polynomial: 3 kN·m settles on the rising "
                      "branch; 5.5 kN·m runs past the hump to the viscous branch", fontsize=8)
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    return save_figure(fig, path)


def engine_section(demos: EngineDemos, figdir: Path) -> tuple[list[str], list[Path]]:
    """The engine part of the report: periods, figures and the solver comparison."""
    figs = [coulomb_figure(demos, figdir / "engine-coulomb-belt.png")]
    stribeck, amp_table = stribeck_figure(demos, figdir / "engine-stribeck-belt.png")
    figs.append(stribeck)
    figs.append(traction_figure(demos, figdir / "engine-traction.png"))
    lines = ["## Simulation engine (SPEC §3, §5)", "",
             "### Stick-slip period of the Coulomb belt oscillator (erratum 7)", "",
             "Simulated with the exact stick-slip switch (events located on the dense output, rtol 1e-10); "
             "exact τ = [π + 2·atan(v/(ωa))]/ω + 2a/v; the paper's τ = π/ω + 2(R1 − R2)/(c v) is its v → 0 limit.",
             "", *period_table(demos), "",
             f"![Coulomb belt](figures/{figs[0].name})", "",
             "### Stribeck belt oscillator (eq. 8, corrected eq. 9)", "",
             "Steady sliding is unstable where the friction curve falls (V21 < v_b < V22): the motion grows "
             "onto a limit cycle; outside it decays.", "", *amp_table, "",
             f"![Stribeck belt](figures/{figs[1].name})", "",
             "### Traction model, eq. (11) corrected", "",
             "With the Stribeck polynomial the steady slip velocity w solves F(w) = traction force. At 3 kN·m it "
             "lies on the rising branch and the drive settles after a damped shaft oscillation; at 5.5 kN·m the "
             "solution on the falling branch is unstable and the slip runs past V22 to the viscous branch "
             "instead of oscillating (the analysis issue examines when a cycle exists).", "",
             f"![traction](figures/{figs[2].name})", ""]
    return lines, figs
