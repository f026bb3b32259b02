"""Report section of the bus twin: every §6.1 scenario with its figures and the §6.2 table, drawn from
:func:`tractionosc.studies.bus_study.bus_study`."""

from __future__ import annotations

import math

from pathlib import Path

from ..bus.layout import WHEELS
from ..studies.bus_study import SPECTRA_SCENARIO, BusStudy
from ..runs.metrics import TORQUE_THRESHOLD
from ..runs.columns import driven_columns, motor_of
from .figures import pyplot, save_figure
from .signal_figures import plot_psds


def _number(x: float) -> str:
    return f"{x:,.0f}" if abs(x) >= 100 else f"{x:.3g}"


def scenario_figure(sid: str, run, path: Path) -> Path:
    """Trajectory, speed, wheel speeds, wheel torques, oscillation metric and tyre deflection (Figs. 4–15)."""
    plt = pyplot()
    ds, m = run.ds, run.metric
    t = ds["time"].values
    fig, axes = plt.subplots(2, 3, figsize=(14, 7))
    ax = axes[0, 0]
    ax.plot(ds["X"].values, ds["Y"].values, lw=1)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("X [m]")
    ax.set_ylabel("Y [m]")
    ax.set_title("trajectory (CG)", fontsize=9)
    axes[0, 1].plot(t, ds["vx"].values * 3.6, lw=1)
    axes[0, 1].set_ylabel("vx [km/h]")
    axes[0, 1].set_title("speed", fontsize=9)
    paper_names = {"RL": "1 — left rear (RL)", "RR": "2 — right rear (RR)"}  # the paper's numbering
    for w in driven_columns(ds):
        lab = paper_names.get(WHEELS[w], WHEELS[w])
        axes[0, 2].plot(t, ds["wheel_speed"].values[:, w], lw=0.7, label=lab)
        axes[1, 0].plot(t, ds["wheel_torque"].values[:, w], lw=0.6, label=lab)
        axes[1, 1].plot(t, m.torque_rms[:, w], lw=0.9, label=lab)
        axes[1, 2].plot(t, ds["tire_deflection"].values[:, w] * 1e3, lw=0.6, label=lab)
    axes[0, 2].set_ylabel("ω [rad/s]")
    axes[0, 2].set_title("driving wheel speeds", fontsize=9)
    axes[1, 0].set_ylabel("T [N·m]")
    axes[1, 0].set_title("torque on the driving wheels", fontsize=9)
    axes[1, 1].axhline(TORQUE_THRESHOLD, color="k", lw=0.6, ls="--", label="zone threshold")
    for z in m.zones:
        axes[1, 1].axvspan(z.start, z.end, color="red" if z.wheel == "RL" else "orange", alpha=0.12)
    axes[1, 1].set_ylabel("band RMS [N·m]")
    axes[1, 1].set_title(f"oscillation metric, {m.band[0]:.1f}–{m.band[1]:.1f} Hz, zones shaded", fontsize=9)
    axes[1, 2].set_ylabel("radial deflection [mm]")
    axes[1, 2].set_title("rear tyre deflection", fontsize=9)
    for a in axes.ravel()[1:]:
        a.set_xlabel("t [s]")
        a.grid(alpha=0.3)
    axes[0, 0].grid(alpha=0.3)
    for a in (axes[0, 2], axes[1, 0], axes[1, 1], axes[1, 2]):
        a.legend(fontsize=7)
    fig.suptitle(f"{sid}: {run.twin.scenario.title}", fontsize=11)
    fig.tight_layout()
    return save_figure(fig, path)


def fragments_figure(run, path: Path, t0: float = 8.0, span: float = 3.0) -> Path:
    """Motor torque, wheel speed and tyre deflection over a 3 s fragment (the paper's Fig. 16)."""
    plt = pyplot()
    ds = run.ds
    t = ds["time"].values
    sel = (t >= t0) & (t <= t0 + span)
    fig, axes = plt.subplots(3, 1, figsize=(9, 6.5), sharex=True)
    for ax, (name, x, unit) in zip(axes, (("motor torque RL", ds["motor_torque"].values[:, motor_of(ds, "RL")], "N·m"),
                                          ("wheel speed RL", ds["wheel_speed"].sel(wheel="RL").values, "rad/s"),
                                          ("tyre radial deflection RL", ds["tire_deflection"].sel(wheel="RL").values * 1e3,
                                           "mm"))):
        ax.plot(t[sel], x[sel], lw=0.8)
        ax.set_ylabel(unit)
        ax.set_title(name, fontsize=9)
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel("t [s]")
    return save_figure(fig, path)


def _span(a: float, b: float) -> str:
    return "—" if math.isnan(a) else f"{a:.2f}–{b:.2f}"


def _time(a: float) -> str:
    return "—" if math.isnan(a) else f"{a:.2f}"


def bus_section(study: BusStudy, figdir: Path) -> tuple[list[str], list[Path]]:
    """The bus part of the report: every scenario with its figures, the detector against the metric, the §6.2
    table."""
    runs = study.runs
    calibrated_preset = study.calibrated
    figures: list[Path] = []
    lines = ["## The electric bus digital twin (SPEC §6)", "",
             f"Every §6.1 scenario simulated on the compiled twin ({next(iter(runs.values())).twin.layout.n_plant_states} "
             "plant states, Magic Formula tyres from the shipped `.tir`, ISO 8608 road of the preset's class, the "
             "paths between traction and vertical motion of `[mechanisms]` on). The metric band comes from the drive line's two limits: "
             "0.6 × its lowest mode in the modal table at the start of each run (tyre gripping) to 1.25 × the free "
             "rotor-against-wheel mode (tyre sliding); zones: band RMS of the wheel torque above "
             f"{TORQUE_THRESHOLD:g} N·m for at least 0.5 s.", "",
             "| scenario | simulated | wall [s] | steps | final speed [km/h] | zones |", "|---|---|---|---|---|---|"]
    for sid, run in runs.items():
        ds = run.ds
        zones = ", ".join(f"{z.wheel} {z.start:.1f}–{z.end:.1f} s" for z in run.metric.zones) or "none"
        lines.append(f"| `{sid}` | {ds.attrs['t_final']:.1f} s | {ds.attrs['wall_seconds']:.2f} | "
                     f"{ds.attrs['n_steps_accepted']} | {ds['vx'].values[-1] * 3.6:.1f} | {zones} |")
        figures.append(scenario_figure(sid, run, figdir / f"bus-{sid}.png"))
    lines += ["", "### The metric's zones and the onset detector's, on the same runs", "",
              "Each run written as netCDF and read back as a recording; `detect` on `wheel_torque` with the "
              f"metric's band and `--min-amplitude` √2 × {TORQUE_THRESHOLD:g} N·m (no relative level). The metric "
              "asks whether the 1-s band RMS exceeds its level; the detector where the oscillation leaves the noise "
              "(start), when it is sustained at that amplitude (confirmed) and when it falls back.", "",
              "| scenario | wheel | metric zone [s] | detector zone [s] | confirmed at [s] | overlap |",
              "|---|---|---|---|---|---|"]
    for sid, pairs in study.detector.items():
        for pair in pairs:
            lines.append(f"| `{sid}` | {pair.wheel} | {_span(pair.metric_start, pair.metric_end)} | "
                         f"{_span(pair.detector_start, pair.detector_end)} | {_time(pair.detector_confirmed_at)} | "
                         f"{pair.overlap:.2f} |")
    lines += ["", "### What the paper says and what the twin shows (SPEC §6.2)", "",
              f"Both presets: `ebus-18t` (the default, every estimate as first made) and `{calibrated_preset}`, the same "
              "bus calibrated to the paper's reported measurements (`tractionosc calibrate --targets klimov-2023`; the "
              "calibration section gives the values and each target's residual).", "",
              f"| scenario | paper says | `ebus-18t` shows | verdict | `{calibrated_preset}` shows | verdict |",
              "|---|---|---|---|---|---|"]
    calibrated = {(c.scenario, c.paper): c for c in study.calibrated_claims}
    for c in study.claims:
        k = calibrated.get((c.scenario, c.paper))
        after = f"{k.twin}; {k.metric} | **{k.verdict}**" if k else "— | —"
        lines.append(f"| `{c.scenario}` | {c.paper} | {c.twin}; {c.metric} | **{c.verdict}** | {after} |")
    lines += ["", "Every statement over 8 road profiles (`road.seed` 1–8): the verdicts, each measure's min / median "
              "/ max, each peak frequency's median ± standard deviation over the roads, and the nature of every zone "
              "of every road (`tractionosc nature`: the wheel torque's envelope, the closed-loop drive-line damping at "
              "the zone, the same run on a flat road):", "",
              "| scenario | verdicts | measures | peak frequencies | zones' nature |", "|---|---|---|---|---|"]
    for row in study.seed_rows:
        verdicts = ", ".join(f"{n} {v}" for v, n in row["verdicts"].items() if n)
        measures = "; ".join(f"{k} " + " / ".join(_number(x) for x in v) for k, v in row.items()
                             if isinstance(v, tuple) and not k.startswith(("uncertainty_", "f_")))
        if "inner_first" in row:
            measures += f"; inner wheel locks first in {row['inner_first']} of {row['seeds']}"
        peaks = "; ".join(f"{k[len('uncertainty_'):]} {v[0]:.2f} ± {v[1]:.2f} Hz" for k, v in row.items()
                          if k.startswith("uncertainty_")) or "—"
        nature = ", ".join(f"{n} {v}" for v, n in row.get("natures", {}).items() if n) or "no zone"
        lines.append(f"| `{row['scenario']}` | {verdicts} | {measures or '—'} | {peaks} | {nature} |")
    lines.append("")
    if study.spectra is not None:
        run = runs[SPECTRA_SCENARIO]
        figures.append(fragments_figure(run, figdir / "bus-straight-accel-dry-fragments.png"))
        figures.append(plot_psds(study.spectra, figdir / "bus-straight-accel-dry-psd.png", band=run.metric.band,
                                 title="straight-accel-dry: PSDs of motor torque, wheel speed, tyre deflection "
                                       "(the paper's Fig. 17)", normalise=True))
        table = [m for m in run.modal if m.frequency_hz > 0]
        lines += ["Modal table of `straight-accel-dry` at t = 0 (oscillatory modes):", "",
                  "| f [Hz] | damping ratio | dominant states |", "|---|---|---|"]
        lines += [f"| {m.frequency_hz:.2f} | {m.damping_ratio:+.3f} | {', '.join(m.dominant_states)} |" for m in table]
        lines.append("")
    lines += [f"![{p.stem}](figures/{p.name})" for p in figures]
    lines.append("")
    return lines, figures
