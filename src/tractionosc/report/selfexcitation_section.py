"""Report section of the paper's own question asked of the bus (issue 24, item 2): does its drive line
self-excite? Drawn from :func:`tractionosc.studies.selfexcitation.selfexcitation`; the verdict is read from its
numbers."""

from __future__ import annotations

from pathlib import Path

from ..studies.selfexcitation import SelfExcitation


def selfexcitation_section(result: SelfExcitation, figdir: Path) -> tuple[list[str], list[Path]]:
    """Lines of the section (it draws no figure: `analyze --corner --plot` draws the stability map)."""
    corner = result.corner
    mu, points = result.mu, result.points
    lines = ["## Does the bus self-excite? (SPEC §4 asked of the bus, issue 24)", "",
             f"The preset's rear corner with its tyre file (the paper's Fig. 1 drive, μ = {mu:g}, frozen speed; "
             "`tractionosc analyze --corner` gives every μ and the stability map): its steady slip continued in the "
             "motor torque through the adhesion peak, the Hopf points with their first Lyapunov coefficient l1 "
             "(< 0: soft excitation), the least damping ratio on each branch of μ(κ).", "",
             "| speed [m/s] | Hopf points (slip, f, l1) | least ζ, rising branch | least ζ, falling branch | "
             "slip runaway on the falling branch [1/s] |", "|---|---|---|---|---|"]
    for row in corner:
        hopf = "; ".join(f"κ {h['slip']:.3f}, {h['frequency_hz']:.2f} Hz, l1 {h['l1']:.3g} ({h['excitation']})"
                         for h in row["hopf"]) or "none"
        runaway = row["largest_real_eigenvalue_falling"]
        lines.append(f"| {row['speed_m_s']:g} | {hopf} | {row['least_damping_rising']:+.3f} | "
                     f"{row['least_damping_falling']:+.3f} | {runaway:+.2f} |" if runaway is not None else
                     f"| {row['speed_m_s']:g} | {hopf} | {row['least_damping_rising']:+.3f} | — | — |")
    lines += ["", f"The twin as it is (every path between traction and vertical motion on): the sampled-data loop "
              f"linearised at {points} points of each run (`tractionosc modes SCENARIO --along N --closed-loop`), the "
              "least damped drive-line mode (rotor, twist, air-gap torque, the control unit's states) and axle mode "
              "(wheel hop, the beam's roll, the housing's wind-up):", "",
              "| run | what | largest driven-wheel slip | least ζ, drive line | least ζ, axle |", "|---|---|---|---|---|"]
    for run in result.runs:
        d, a = run.drive_line, run.axle
        label = f"`{run.scenario}`" + (" with " + ", ".join(f"`{k} = {v}`" for k, v in run.overrides.items())
                                       if run.overrides else "")
        lines.append(f"| {label} | {run.what} | {run.largest_slip:.2f} | {d['damping_ratio']:+.3f} ({d['frequency_hz']:.2f} Hz) | "
                     f"{a['damping_ratio']:+.3f} ({a['frequency_hz']:.1f} Hz, {a['dominant_states'][0]}) |")
    drive, axle = result.least_drive_line, result.least_axle
    undamped_corner = [r for r in corner if r["hopf"]]
    soft = all(h["excitation"] == "soft" for r in undamped_corner for h in r["hopf"])
    lines += [""]
    if drive > 0 and axle > 0:
        verdict = (f"**Verdict: no drive-line or axle mode of the bus loses its damping in the paper's manoeuvres** "
                   f"(least ζ {drive:+.3f} and {axle:+.3f}); the bus section's table gives the nature of "
                   "every oscillation zone. ")
    else:
        verdict = (f"**Verdict: a mode of the bus loses its damping in a manoeuvre** (least ζ drive line "
                   f"{drive:+.3f}, axle {axle:+.3f}). ")
    if undamped_corner:
        speeds = ", ".join(f"{r['speed_m_s']:g}" for r in undamped_corner)
        verdict += (f"The drive line can self-excite only where the slip is held past the adhesion peak, at {speeds} m/s "
                    f"of those computed, through {'supercritical Hopf points (soft excitation)' if soft else 'Hopf points'} "
                    f"of the free rotor-against-wheel mode, {undamped_corner[0]['hopf'][0]['frequency_hz']:.1f} Hz — "
                    "and there the steady slip itself runs away. The twin reproduces the paper's symptoms, not its "
                    "auto-oscillation (docs/validation-bus.md §7).")
    else:
        verdict += "The corner has no Hopf point at the speeds computed."
    return lines + [verdict, ""], []
