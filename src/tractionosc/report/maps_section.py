"""Report section of the design maps (issue 13): where the paper's bus is safe, with and without active damping;
drawn from :func:`tractionosc.studies.design_maps.design_maps`."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ..studies.design_maps import AT, SCENARIO, DesignMap
from .map_figures import plot_map


def maps_section(maps: list[DesignMap], figdir: Path) -> tuple[list[str], list[Path]]:
    """Four maps of the paper's dry-turn scenario, their figures and a table of what each says."""
    lines = ["## Design maps (SPEC §8, issue 13)", "",
             f"`{SCENARIO}` over a 3 × 3 grid of the drive line's stiffness c_m or the rear axle load (mass follows the "
             "load) against road friction, each cell simulated (largest band RMS of the driven wheels' torque) and "
             f"linearised at t = {AT:g} s, inside the inner wheel's oscillation zone (closed loop, so that active damping "
             "enters the modes). Safe: band amplitude under the zone threshold. Commands: `tractionosc map "
             f"{SCENARIO} --x KEY=LO:HI:N --y road.mu=0.4:0.9:3 --at {AT:g} --closed-loop [--set "
             "active_damping.enabled=true] --out map.nc --plot map.png`.", "",
             "| map | active damping | safe cells | band amplitude [N·m] min–max | drive-line ζ min–max | cells ζ < 0 | figure |",
             "|---|---|---|---|---|---|---|"]
    figures = []
    totals = {"cells": 0, "unstable": 0, "unsafe": 0, "unsafe_stable": 0}
    for m in maps:
        ds, damping = m.map, m.active_damping
        path = plot_map(ds, figdir / f"map-{m.name}-{'ad' if damping else 'plain'}.png")
        figures.append(path)
        amp, zeta = ds["band_amplitude"].values, ds["drive_damping"].values
        unsafe = ds["safe"].values == 0
        totals["cells"] += amp.size
        totals["unstable"] += int(np.sum(zeta < 0))
        totals["unsafe"] += int(unsafe.sum())
        totals["unsafe_stable"] += int(np.sum(unsafe & (zeta > 0)))
        lines.append(f"| {ds.attrs['x_key']} × {ds.attrs['y_key']} | {'on' if damping else 'off'} | "
                     f"{int(ds['safe'].values.sum())} of {ds['safe'].size} | {_span(amp, '.0f')} | "
                     f"{_span(zeta, '.3f')} | {int(np.sum(zeta < 0))} | ![{path.stem}](figures/{path.name}) |")
    lines += ["", _reading(totals), ""]
    return lines, figures


def _reading(t: dict[str, int]) -> str:
    """What the maps say together, from the counts (the explanation only where the counts bear it out)."""
    text = (f"Over the {t['cells']} cells: {t['unstable']} with an undamped drive-line mode at the operating point "
            f"(ζ < 0), {t['unsafe']} oscillating above the threshold in the simulation, {t['unsafe_stable']} of them "
            "with every drive-line mode damped.")
    if t["unsafe_stable"] > t["unsafe"] / 2:
        text += (" Most of the oscillation is therefore not a small-signal instability of the operating point: it "
                 "grows from the tyre's large excursions over the falling branch of F_x(κ) (the paper's hard "
                 "excitation), and only the simulated map answers the design question here. The linear boundary is "
                 "the right tool where the operating point does lose stability: `tests/test_sweeps.py` checks that "
                 "the simulated onset follows the ζ = 0 contour when active damping is fed the non-collocated wheel "
                 "speed.")
    return text


def _span(values: np.ndarray, fmt: str) -> str:
    finite = values[np.isfinite(values)]
    if not finite.size:
        return "—"
    lo, hi = float(finite.min()), float(finite.max())
    return f"{lo:{fmt}}–{hi:{fmt}}" if not math.isclose(lo, hi) else f"{lo:{fmt}}"
