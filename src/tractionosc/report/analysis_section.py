"""The analysis part of the report: the conclusions table and the belt oscillator's stability chart."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..analysis.conclusions import conclusions_table
from ..analysis.cycles import continue_cycles
from ..analysis.hopf import find_hopf
from ..laws import make_law
from ..models import belt_oscillator
from ..simulate import RunSettings, simulate
from .figures import pyplot, save_figure

STRIBECK = {"k": 3.0, "V21": 1.0, "V22": 2.0}


def conclusions_lines(rows) -> list[str]:
    """The conclusions table as Markdown rows."""
    lines = ["| # | mode | sliding | slice | paper says | Q (paper's method, computed) | locus Q = 0 | "
             "rigorous: Hopf points | excitation: paper / rigorous | cycle simulated | agrees? |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        hopf = "; ".join(f"{h['criticality']} at {h['param']} = {h['value']:.4g} ({h['frequency_hz']:.2f} Hz, "
                         f"l1 = {h['l1']:.3g})" for h in r["hopf"]) or "none"
        lines.append(f"| {r['row']} | {r['mode']} | {r['sliding']} | {r['slice']} | {r['paper_verdict']} | "
                     f"{r['classification']} ({r['classification_method']}) | {r['locus']} | {hopf} | "
                     f"{r['paper_excitation']} / **{r['excitation']}** | {'yes' if r['limit_cycle_simulated'] else 'no'} | "
                     f"{'yes' if r['agrees'] else 'no'} |")
    lines += ["", "Why the rows differ:", ""]
    lines += [f"- row {r['row']}: {r['why']}" for r in rows if not r["agrees"]]
    return lines


def stability_chart(path: Path) -> tuple[Path, list[str]]:
    """max Re λ over belt speed with the Hopf points; cycle amplitude by continuation and by simulation."""
    plt = pyplot()
    law = make_law("stribeck-poly", STRIBECK)
    model = belt_oscillator(law, mass=1.0, stiffness=1.0, damping=0.0, belt_speed=0.3)
    points, branch = find_hopf(model, "belt_speed", 0.3, 2.7, guess={"x": float(law(0.3))})
    cyc = continue_cycles(model, points[0], 0.3, 2.7)
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 6.5), sharex=True)
    a1.plot(branch.values, branch.max_real, label="max Re λ of steady sliding")
    a1.axhline(0, color="0.5", lw=0.6)
    for h in points:
        a1.plot(h.value, 0, "ro")
        a1.annotate(f"Hopf {h.value:.3g}\nl1 = {h.l1:.3g} ({h.criticality})", (h.value, 0), fontsize=7,
                    textcoords="offset points", xytext=(5, 8))
    a1.set_ylabel("max Re λ [1/s]")
    a1.legend(fontsize=7)
    a1.set_title("Stribeck belt oscillator (k = 3, V21 = 1, V22 = 2 m/s, m = c = 1): stability over belt speed",
                 fontsize=9)
    values = [c.value for c in cyc.cycles]
    amps = [c.amplitude["v"] for c in cyc.cycles]
    a2.plot(values, amps, "-", label="cycle amplitude of v (shooting + continuation)")
    sim_speeds = np.linspace(1.05, 1.95, 10)
    sim_amp = []
    for vb in sim_speeds:
        ds = simulate(model, {"x": float(law(vb)) + 0.05}, RunSettings(t_end=300.0, sample_rate=20.0),
                      parameters={"belt_speed": vb})
        sim_amp.append(float(np.ptp(ds.v.values[ds.time.values > 200]) / 2))
    a2.plot(sim_speeds, sim_amp, "o", label="simulated (engine), settled")
    near = list(np.linspace(1.0, 1.06, 30))  # the normal form is a local approximation
    pred = [(points[0].amplitudes(v) or {"v": np.nan})["v"] for v in near]
    a2.plot(near, pred, "--", lw=0.8, label="normal-form prediction near V21")
    a2.set_xlabel("belt speed v_b [m/s]")
    a2.set_ylabel("amplitude of v [m/s]")
    a2.legend(fontsize=7)
    for ax in (a1, a2):
        ax.grid(alpha=0.3)
    table = ["| v_b [m/s] | " + " | ".join(f"{v:.2f}" for v in sim_speeds) + " |", "|---" * 11 + "|",
             "| simulated amplitude | " + " | ".join(f"{a:.4f}" for a in sim_amp) + " |",
             "| continuation | " + " | ".join(f"{np.interp(v, values, amps):.4f}" for v in sim_speeds) + " |"]
    lines = [f"Hopf points: " + "; ".join(f"v_b = {h.value:.6f} m/s, ω = {h.omega:.4f} rad/s, l1 = {h.l1:.4f} "
                                           f"(Guckenheimer–Holmes 2a = {h.l1_gh:.4f}), {h.criticality}"
                                           for h in points),
             f"Cycle branch: {len(cyc.cycles)} cycles, all {'stable' if all(c.stable for c in cyc.cycles) else 'not all stable'}, "
             f"folds: {cyc.folds or 'none'} ({cyc.stop_reason}).", "", *table]
    return save_figure(fig, path), lines


def analysis_section(figdir: Path, progress=None) -> tuple[list[str], list[Path]]:
    """The analysis part of the report: the conclusions table and its stability chart."""
    rows = conclusions_table(progress=progress)
    chart, chart_lines = stability_chart(figdir / "analysis-stability-belt.png")
    lines = ["## Auto-oscillation analysis (SPEC §4)", "",
             "### The paper's conclusions, computed (§4.6)", "",
             "Each row: the paper's own method (Bendixson's Q on the row's 2-D slice, classified over the mode's "
             "region; eq. (3)) computed on the corrected model, beside the rigorous answer for the whole drive "
             "(equilibrium branch in relative coordinates, Hopf points, first Lyapunov coefficient l1, and a "
             "simulation). Parameters: one rear wheel of the ebus-18t preset (`tractionosc analyze --json`).", "",
             *conclusions_lines(rows), "",
             "### Stability chart of the Stribeck belt oscillator", "", *chart_lines, "",
             f"![stability](figures/{chart.name})", ""]
    return lines, [chart]
