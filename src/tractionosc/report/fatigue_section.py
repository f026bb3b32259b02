"""Report section of the drive line's fatigue (issue 28): what the paper's oscillating scenarios cost the
reducer, the shaft and the motor bearing, against the same manoeuvre on a smooth road, and the life each
suppression strategy gains (read from the suppression section's rows, which carry it); drawn from
:func:`tractionosc.studies.drive_line_damage.drive_line_damage`."""

from __future__ import annotations

from pathlib import Path

from ..studies.drive_line_damage import ScenarioDamage
from .fatigue_figures import plot_damage


def _g(x) -> str:
    return "—" if x is None else f"{x:.3g}"


def fatigue_section(damage: list[ScenarioDamage], figdir: Path) -> tuple[list[str], list[Path]]:
    """The fatigue part of the report: a table per scenario and component, rough against flat, and figures."""
    lines = ["## What the oscillation costs the drive line (issue 28)", "",
             "Miner's damage per km of each driven wheel's components from the run's wheel torque (`tractionosc "
             "damage RUN.nc` prints the same rows): the reducer's output stage by its load duration distribution "
             "(ISO 6336-6, torque exponent 6.61), the drive shaft by rainflow-counted torque cycles (ASTM E1049, the "
             "residue as half cycles, Goodman mean correction, FKM slope 8), the motor bearing by its revolutions at "
             "each load (ISO 281, exponent 3). The S–N data are the preset's documented estimates (`[fatigue]` of "
             "`ebus-18t`): the absolute lives scale with them, the ratios below do not. Reference: the same "
             "manoeuvre on a flat road (no road excitation, so no oscillation).", "",
             "| scenario | wheel | component | damage per km, class C road | flat road | ratio | DEL range class C / "
             "flat [N·m] |", "|---|---|---|---|---|---|---|"]
    figures = []
    for case in damage:
        sid = case.scenario
        for r, f in zip(case.rough, case.flat):
            ratio = (r["damage_per_km"] / f["damage_per_km"]) if r["damage_per_km"] and f["damage_per_km"] else None
            lines.append(f"| `{sid}` | {r['channel'].split('.')[1]} | {r['component']} | {_g(r['damage_per_km'])} | "
                         f"{_g(f['damage_per_km'])} | {_g(ratio)} | {r['equivalent_range']:,.0f} / "
                         f"{f['equivalent_range']:,.0f} |")
        figures.append(plot_damage(case.results, figdir / f"damage-{sid}.png", title=f"{sid}, class C road"))
    lines += ["", "The life each suppression strategy gains (damage per km off ÷ on, reducer and shaft) is the "
              "last column of the suppression table above; `tractionosc suppress --json` gives "
              "`damage_per_km_COMPONENT_off/on` and `life_factor_COMPONENT` per driven wheel.", ""]
    lines += [f"![{p.stem}](figures/{p.name})" for p in figures] + [""]
    return lines, figures
