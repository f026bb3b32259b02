"""Report section of the suppression strategies (issue 11): before/after time histories and spectra, the
comparison table of ``tractionosc suppress`` and the robustness table, drawn from
:func:`tractionosc.studies.suppression_study.suppression_study`."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from ..studies.suppression import format_optional
from ..studies.suppression_study import BeforeAfter, SuppressionStudy
from .figures import pyplot, save_figure

#: A case is drawn where a driven wheel's 3–15 Hz amplitude without the strategy reaches this [N·m].
DRAWN_AMPLITUDE = 300.0


def before_after_figure(case: BeforeAfter, path: Path) -> Path:
    """Wheel torque of the driven wheels off and on, and their spectra (Welch, after the first second)."""
    plt = pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(13, 4))
    for label, run in (("off", case.off), ("on", case.on)):
        alpha = 0.55 if label == "off" else 0.95
        for k, wheel in enumerate(case.wheels):
            axes[0].plot(run.time, run.torque[:, k], lw=0.6, alpha=alpha, label=f"{wheel} {label}")
            axes[1].semilogy(run.f, run.psd[k], lw=0.8, alpha=alpha, label=f"{wheel} {label}")
    axes[0].set_xlabel("t [s]")
    axes[0].set_ylabel("wheel torque [N·m]")
    axes[1].set_xlim(0, 30)
    axes[1].axvspan(3, 15, color="k", alpha=0.06)
    axes[1].set_xlabel("f [Hz]")
    axes[1].set_ylabel("PSD [(N·m)²/Hz]")
    for a in axes:
        a.grid(alpha=0.3)
        a.legend(fontsize=7, ncol=2)
    fig.suptitle(f"{case.scenario}: {case.strategy} off and on (band 3–15 Hz shaded)", fontsize=10)
    fig.tight_layout()
    return save_figure(fig, path)


def _f(x, spec: str) -> str:
    return format_optional(x, spec, "—")


def comparison_table(rows: list[dict[str, Any]]) -> list[str]:
    """The comparison rows as a Markdown table."""
    out = ["| scenario | strategy | wheel | 3–15 Hz amplitude off → on [N·m] | reduction | zones off / on | "
           "final speed off / on [km/h] | to 30 km/h [s] | stop [m] | energy [kJ] | peak torque rate [kN·m/s] | "
           "drive ζ off / on | gain margin [dB] | max sideslip [°] | life × reducer / shaft |",
           "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        out.append(
            f"| `{r['scenario']}` | {r['strategy']} | {r['wheel']} | {r['band_amplitude_off']:,.0f} → "
            f"{r['band_amplitude_on']:,.0f} | {100 * r['reduction']:.0f} % | {r['zones_off']} / {r['zones_on']} | "
            f"{r['final_speed_off']:.1f} / {r['final_speed_on']:.1f} | {_f(r['time_to_30_off'], '.2f')} / "
            f"{_f(r['time_to_30_on'], '.2f')} | {_f(r['stopping_distance_off'], '.1f')} / "
            f"{_f(r['stopping_distance_on'], '.1f')} | {r['battery_energy_off']:,.0f} / {r['battery_energy_on']:,.0f} | "
            f"{r['peak_torque_rate_off'] / 1e3:.1f} / {r['peak_torque_rate_on'] / 1e3:.1f} | "
            f"{_f(r.get('drive_damping_off'), '.3f')} / {_f(r.get('drive_damping_on'), '.3f')} | "
            f"{_f(r.get('gain_margin_db'), '.1f')} | {r['max_sideslip_off']:.0f} / {r['max_sideslip_on']:.0f} | "
            f"{_f(r.get('life_factor_reducer'), '.3g')} / {_f(r.get('life_factor_shaft'), '.3g')} |")
    return out


def _measure(strategy: str) -> tuple[str, str]:
    """Which amplitude a strategy's robustness is read in: the slip controller's target is the 0.3–15 Hz one."""
    return ("slow_amplitude", "0.3–15 Hz after 2 s") if strategy == "traction_control" else ("band_amplitude",
                                                                                            "3–15 Hz after 1 s")


def robustness_table(rows: list[dict[str, Any]]) -> list[str]:
    """The robustness rows as a Markdown table (one line per strategy, variation and scenario, the driven wheels
    side by side)."""
    out = ["| strategy | variation | scenario | wheel: amplitude off → on [N·m] (reduction) | final speed off / on "
           "[km/h] | stop off / on [m] | regen zones after off / on |", "|---|---|---|---|---|---|---|"]
    grouped: dict[tuple[str, str, str], list[dict[str, Any]]] = {}
    for r in rows:
        grouped.setdefault((r["strategy"], r["variation"], r["scenario"]), []).append(r)
    for (strategy, variation, sid), found in grouped.items():
        if "error" in found[0]:
            out.append(f"| {strategy} | {variation} | `{sid}` | refused: {found[0]['error']} | — | — | — |")
            continue
        key, label = _measure(strategy)
        cells = "; ".join(f"{r['wheel']} {r[key + '_off']:,.0f} → {r[key + '_on']:,.0f} "
                          f"({100 * (1 - r[key + '_on'] / r[key + '_off']) if r[key + '_off'] else 0:.0f} %"
                          f"{'' if r['oscillates'] else ', not oscillating'})" for r in found)
        first = found[0]
        zones = (f"{sum(r.get('regen_zones_after_off', 0) for r in found)} / "
                 f"{sum(r.get('regen_zones_after_on', 0) for r in found)}" if strategy == "regen_limiter" else "—")
        out.append(f"| {strategy} | {variation} | `{sid}` | {label}: {cells} | {first['final_speed_off']:.1f} / "
                   f"{first['final_speed_on']:.1f} | {_f(first['stopping_distance_off'], '.1f')} / "
                   f"{_f(first['stopping_distance_on'], '.1f')} | {zones} |")
    return out


def front_figure(points: list[dict[str, Any]], path: Path) -> Path:
    """The trade-off front: per scenario, the least 3–15 Hz reduction against the final speed's change and
    against the torque held back, one line per strategy over the damper's gain (each point labelled in kN·m·s/rad)."""
    plt = pyplot()
    scenarios = list(dict.fromkeys(p["scenario"] for p in points))
    fig, axes = plt.subplots(len(scenarios), 2, figsize=(12, 3.6 * len(scenarios)), squeeze=False)
    for row, sid in zip(axes, scenarios):
        for strategy in dict.fromkeys(p["strategy"] for p in points):
            mine = [p for p in points if (p["scenario"], p["strategy"]) == (sid, strategy)]
            red = [100 * p["reduction"] for p in mine]
            for ax, key, scale in ((row[0], "speed_change", 1.0), (row[1], "reserve_share", 100.0)):
                xs = [None if p[key] is None else scale * p[key] for p in mine]
                if any(x is None for x in xs):
                    continue
                ax.plot(xs, red, "o-", label=strategy)
                for x, y, p in zip(xs, red, mine):
                    ax.annotate(f"{p['gain'] / 1e3:g}", (x, y), fontsize=7, xytext=(3, 3), textcoords="offset points")
        row[0].set_xlabel("final speed change [%]")
        row[1].set_xlabel("torque held back, peak [% of the motor's peak torque]")
        for ax in row:
            ax.set_ylabel(f"{sid}: least 3–15 Hz reduction [%]")
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7)
    fig.suptitle("Reduction against cost over the damper's gain (labels: kN·m·s/rad)", fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 1 - 0.35 / fig.get_figheight()))  # the title above the top row, not on it
    return save_figure(fig, path)


def nature_table_md(rows: list[dict[str, Any]]) -> list[str]:
    """The figures by nature of the comparison rows as a Markdown table, off / on."""
    def pair(r, key, spec, scale=1.0):
        return " / ".join(_f(None if r.get(f"{key}_{k}") is None else scale * r[f"{key}_{k}"], spec)
                          for k in ("off", "on"))

    out = ["| scenario | strategy | wheel | self-excited / forced / transient zones' amplitude off → on [N·m] | "
           "record | least drive-line ζ | least axle ζ | largest ring p-p [N·m] | 10 % settling [s] | "
           "torque held back, peak [%] | headroom, least [%] |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        if "record_nature_off" not in r:
            continue
        zones = ", ".join(f"{r[f'amplitude_{n}_off']:,.0f} → {r[f'amplitude_{n}_on']:,.0f}"
                          for n in ("self_excited", "forced", "transient"))
        out.append(f"| `{r['scenario']}` | {r['strategy']} | {r['wheel']} | {zones} | {r['record_nature_off']} / "
                   f"{r['record_nature_on']} | {pair(r, 'least_drive_line_damping', '.3f')} | "
                   f"{pair(r, 'least_axle_damping', '.3f')} | {pair(r, 'ring_peak_to_peak', ',.0f')} | "
                   f"{pair(r, 'ring_settling', '.2f')} | {pair(r, 'reserve_peak_share', '.1f', 100.0)} | "
                   f"{pair(r, 'headroom_least_share', '.0f', 100.0)} |")
    return out


def suppression_section(study: SuppressionStudy, figdir: Path) -> tuple[list[str], list[Path]]:
    """The suppression part of the report."""
    rows, robust = study.rows, study.robustness
    figures = [before_after_figure(case, figdir / f"suppress-{case.strategy}-{case.scenario}.png")
               for case in study.before_after
               if any(r["band_amplitude_off"] >= DRAWN_AMPLITUDE for r in rows
                      if (r["strategy"], r["scenario"]) == (case.strategy, case.scenario))]
    lines = ["## Suppressing the oscillations (SPEC §8, issue 11)", "",
             "Three strategies, each a controller on the control unit (1 kHz, one tick of computation delay, "
             "commands held between ticks), each off by default: **active damping** (a torque correction from the "
             "rotor speed over the ratio minus the wheel speed, band-passed 2–30 Hz), the **traction control** "
             "redesigned as a PI slip controller on the rotor speed (against the threshold map it replaces), and "
             "the **regeneration limiter** (the streaming onset detector inside the loop; the held-back "
             "regeneration goes to the friction brakes). Amplitude: √2 σ of the wheel torque band-passed to "
             "3–15 Hz after the first second; zones: the §6.2 metric's; drive ζ: the smallest damping ratio of the "
             "drive-line modes of the linearised sampled-data loop 5 s into the run; gain margin: how far the "
             "strategy's gains scale before one more mode of that loop is unstable. `tractionosc suppress` prints "
             "the table for every scenario and strategy.", "", *comparison_table(rows), "",
             "### Robust to model error", "",
             "Each strategy tuned on the preset, unchanged, on twins that differ (c_m ±50 %, mass 15 / 19 t, "
             "μ 0.3 / 0.9, tyre vertical and longitudinal stiffness ±30 %, current-loop lag ×3), in the scenarios "
             "its targets name:", "", *robustness_table(robust), "",
             *[f"![{p.stem}](figures/{p.name})" for p in figures], ""]
    front_path = front_figure(study.front, figdir / "suppress-front.png")
    figures.append(front_path)
    lines += ["### Judged by nature (issue 25)", "",
              "For six of the cases (`tractionosc suppress` gives them for every case), off / on: the §6.2 zones' "
              "amplitude split by their nature (self-excited, forced, transient: "
              "the signal, the closed-loop damping at the zone, the same run on a flat road), the whole record's "
              "verdict, the least damping ratio of the closed loop's drive-line and axle modes at six times along "
              "the run, the largest peak-to-peak of the 3–15 Hz wheel torque within 1 s of a torque step (a pedal "
              "ramp's end or a re-grip) and its 10 % settling time (— : none, or not within the second), the "
              "torque the drive held back from the driver's demand and the headroom left below the envelope "
              "(shares of the motor's peak torque). `inertia_decoupling`: the damper with the rotor following the "
              "wheel (J_r i dω_w/dt at the rotor, gated by the yaw-corrected slip); `combined`: with the "
              "drivability filter on the pedal as well.", "", *nature_table_md(rows), "",
              "The trade-off over the damper's gain, with and without the decoupling, at part and at full pedal: "
              "the least reduction over the driven wheels against the final speed's change and against the "
              "torque held back.", "", f"![{front_path.stem}](figures/{front_path.name})", ""]
    return lines, figures
