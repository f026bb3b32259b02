"""The analysis part of the report: the conclusions table and the belt oscillator's stability chart, drawn from
:func:`tractionosc.studies.belt_stability.belt_stability`."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..studies.belt_stability import BeltStability, StabilityChart
from ..studies.engine_demos import STRIBECK
from .figures import pyplot, save_figure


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


def stability_chart(chart: StabilityChart, path: Path) -> tuple[Path, list[str]]:
    """max Re λ over belt speed with the Hopf points; cycle amplitude by continuation and by simulation."""
    plt = pyplot()
    points, branch, cyc = chart.points, chart.branch, chart.cycles
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 6.5), sharex=True)
    a1.plot(branch.values, branch.max_real, label="max Re λ of steady sliding")
    a1.axhline(0, color="0.5", lw=0.6)
    for h in points:
        a1.plot(h.value, 0, "ro")
        a1.annotate(f"Hopf {h.value:.3g}\nl1 = {h.l1:.3g} ({h.criticality})", (h.value, 0), fontsize=7,
                    textcoords="offset points", xytext=(5, 8))
    a1.set_ylabel("max Re λ [1/s]")
    a1.legend(fontsize=7)
    a1.set_title(f"Stribeck belt oscillator (k = {STRIBECK['k']:g}, V21 = {STRIBECK['V21']:g}, V22 = {STRIBECK['V22']:g} "
                 "m/s, m = c = 1): stability over belt speed", fontsize=9)
    values = [c.value for c in cyc.cycles]
    amps = [c.amplitude["v"] for c in cyc.cycles]
    a2.plot(values, amps, "-", label="cycle amplitude of v (shooting + continuation)")
    sim_speeds, sim_amp = chart.simulated_speeds, chart.simulated_amplitudes
    a2.plot(sim_speeds, sim_amp, "o", label="simulated (engine), settled")
    a2.plot(chart.normal_form_speeds, chart.normal_form_amplitudes, "--", lw=0.8, label="normal-form prediction near V21")
    a2.set_xlabel("belt speed v_b [m/s]")
    a2.set_ylabel("amplitude of v [m/s]")
    a2.legend(fontsize=7)
    for ax in (a1, a2):
        ax.grid(alpha=0.3)
    table = ["| v_b [m/s] | " + " | ".join(f"{v:.2f}" for v in sim_speeds) + " |", "|---" * (len(sim_speeds) + 1) + "|",
             "| simulated amplitude | " + " | ".join(f"{a:.4f}" for a in sim_amp) + " |",
             "| continuation | " + " | ".join(f"{np.interp(v, values, amps):.4f}" for v in sim_speeds) + " |"]
    lines = ["Hopf points: " + "; ".join(f"v_b = {h.value:.6f} m/s, ω = {h.omega:.4f} rad/s, l1 = {h.l1:.4f} "
                                           f"(Guckenheimer–Holmes 2a = {h.l1_gh:.4f}), {h.criticality}"
                                           for h in points),
             f"Cycle branch: {len(cyc.cycles)} cycles, all {'stable' if all(c.stable for c in cyc.cycles) else 'not all stable'}, "
             f"folds: {cyc.folds or 'none'} ({cyc.stop_reason}).", "", *table]
    return save_figure(fig, path), lines


def analysis_section(result: BeltStability, figdir: Path) -> tuple[list[str], list[Path]]:
    """The analysis part of the report: the conclusions table and its stability chart."""
    rows = result.conclusions
    chart, chart_lines = stability_chart(result.chart, figdir / "analysis-stability-belt.png")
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
