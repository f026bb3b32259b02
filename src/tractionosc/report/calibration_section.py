"""Report section of the calibration (issue 12): the twin fitted to a road test with known hidden values — the
spectra before and after, the parameter table with uncertainties, the sensitivity table."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..studies.calibration_study import Calibrations, PaperCalibration
from .figures import pyplot, save_figure


def _num(x: float) -> str:
    return f"{x:,.0f}" if 100 <= abs(x) < 1e9 else f"{x:.4g}"


def shapes_figure(target, before: dict, after: dict, path: Path) -> Path:
    """Each channel's spectral shape: recording, twin at the starting values, twin fitted."""
    plt = pyplot()
    n = len(target.channels)
    fig, axes = plt.subplots(1, n, figsize=(3.6 * n, 3.4), sharey=True)
    for ax, name in zip(np.atleast_1d(axes), target.channels):
        ax.plot(target.grid, target.shapes[name], color="k", lw=1.2, label="recording")
        ax.plot(target.grid, before[name], lw=0.9, ls="--", label="twin, preset")
        ax.plot(target.grid, after[name], lw=0.9, label="twin, fitted")
        ax.set_title(name, fontsize=9)
        ax.set_xlabel("f [Hz]")
        ax.grid(alpha=0.3)
    np.atleast_1d(axes)[0].set_ylabel("log10 PSD − its mean")
    np.atleast_1d(axes)[0].legend(fontsize=7)
    fig.tight_layout()
    return save_figure(fig, path)


def calibration_section(result: Calibrations, figdir: Path) -> tuple[list[str], list[Path]]:
    """The calibration part of the report."""
    road, paper = result.road_test, result.paper
    fit, hidden = road.fit, road.hidden
    figure = shapes_figure(road.target, road.before, road.after, figdir / "calibration-road-test.png")
    lines = ["## Calibrating the twin to a road test (issue 12)", "",
             f"`tractionosc calibrate` on a road test made by the twin itself with hidden values, on another road "
             f"(seed {hidden['road.seed']}), logged at ~200 Hz with jittered stamps, noise, torque offsets, rpm and "
             f"km/h (`tractionosc.bus.road_test`). Objective: {fit.objective}; channels "
             f"{', '.join(fit.channels)}; cost {fit.cost_initial:.4g} → {fit.cost_final:.4g} in {fit.evaluations} "
             "runs. Standard errors include the road-to-road scatter of the shapes (six other roads).", "",
             "| parameter | hidden | starting | fitted ± σ | error | identifiable |", "|---|---|---|---|---|---|"]
    for p in fit.parameters:
        truth = hidden.get(p["key"])
        fitted = f"{_num(p['value'])} ± {_num(p['stderr'])}" if p["stderr"] is not None else _num(p["value"])
        error = f"{100 * (p['value'] / truth - 1):+.1f} %" if truth and p["identifiable"] else "—"
        flag = "yes" if p["identifiable"] else f"no: {p['reason']}"
        lines.append(f"| `{p['key']}` [{p['unit']}] | {_num(truth) if truth else 'preset'} | {_num(p['initial'])} | "
                     f"{fitted} | {error} | {flag} |")
    lines += ["", "Sensitivity at the fit (+10 % of each parameter): peak frequency shift and RMS change in the band.",
              "", "| parameter | channel | peak shift [Hz] | RMS change |", "|---|---|---|---|"]
    for row in fit.sensitivity:
        lines.append(f"| `{row['parameter']}` | {row['channel']} | {row['peak_shift_hz']:+.3f} | "
                     f"{100 * row['rms_change']:+.1f} % |")
    lines += ["", f"![calibration](figures/{figure.name})", ""]
    return lines + paper_calibration_lines(paper), [figure]


def paper_calibration_lines(paper: PaperCalibration) -> list[str]:
    """The paper's bus calibrated to the paper: each target on the prior and on the calibrated preset, and the
    values the calibration changed."""
    targets, prior, calibrated, rows, cost = paper.targets, paper.prior, paper.calibrated, paper.rows, paper.cost
    lines = [f"### The paper's bus calibrated to the paper (`{calibrated}`, laid over `{prior}`)", "",
             f"Targets `{targets}`: {paper.source}. Each is a quantity of the twin's run, the range the paper gives "
             "and a tolerance (residual: distance from the range in tolerances, saturated at 3). Cost "
             f"½Σr² {cost[prior]:.2f} on `{prior}`, {cost[calibrated]:.2f} on `{calibrated}`.", "",
             f"| target | scenario | quantity | paper's range | `{prior}` | residual | `{calibrated}` | residual |",
             "|---|---|---|---|---|---|---|---|"]
    for a, b in zip(rows[prior], rows[calibrated]):
        lines.append(f"| {a['id']} | `{a['scenario']}` | {a['quantity']} of {a['channel']} | {_num(a['low'])}–"
                     f"{_num(a['high'])} {a['unit']} | {_num(a['value'])} | {a['residual']:+.2f} | {_num(b['value'])} | "
                     f"{b['residual']:+.2f} |")
    before, changed, free = paper.before, paper.changed, paper.free
    lines += ["", f"| parameter | `{prior}` | `{calibrated}` | range and why |", "|---|---|---|---|"]
    for r in changed:
        lo, hi, why = free.get(r["key"], ("", "", ""))
        lines.append(f"| `{r['key']}` [{r['unit']}] | {_num(before[r['key']]['value'])} | {_num(r['value'])} | "
                     f"{lo} – {hi}: {why} |")
    return lines + [""]
