"""The recordings part of the report: spectra of simulated runs, detector zones, a worked example — drawn from
:func:`tractionosc.studies.signal_demos.signal_demos`."""

from __future__ import annotations

from pathlib import Path

from ..signals.evaluation import format_table
from ..studies.signal_demos import SignalDemos
from .figures import pyplot, save_figure
from .signal_figures import plot_zone_panels, plot_zones


def simulated_spectra(demos: SignalDemos, path: Path) -> tuple[Path, list[str]]:
    """ESD of shaft torque, wheel speed and tyre (longitudinal) deflection of the traction model's
    transient: the paper's Fig. 17 form. The radial tyre deflection is in the bus section (it needs the twin)."""
    plt = pyplot()
    fig, axes = plt.subplots(len(demos.spectra), 1, figsize=(8, 7), sharex=True)
    lines = ["| signal | ESD peak [Hz] | second peak [Hz] |", "|---|---|---|"]
    for ax, s in zip(axes, demos.spectra):
        ax.semilogy(s.f, s.esd)
        ax.set_ylabel("ESD")
        ax.set_title(s.name, fontsize=8)
        ax.grid(alpha=0.3, which="both")
        lines.append(f"| {s.name} | {s.first_peak:.2f} | {s.second_peak:.2f} |")
    axes[-1].set_xlabel("frequency [Hz]")
    fig.suptitle("traction model, eq. (11) corrected, 3 kN·m: energy spectral densities of the start transient",
                 fontsize=9)
    return save_figure(fig, path), lines


def zones_figure(demos: SignalDemos, path: Path) -> tuple[Path, list[str]]:
    """The belt oscillator switched unstable: a zone that grows out of a decaying transient."""
    o = demos.onset
    out = plot_zones(o.t, o.v, o.zones, path, title=f"belt oscillator switched into the falling branch at {o.t_switch:g} s",
                     ylabel="v [m/s]")
    lines = [f"- simulated onset (belt oscillator, v_b 0.9 → 1.2 m/s at {o.t_switch:g} s): " + "; ".join(
        f"zone {z.start:.2f}–{z.end:.2f} s, start {(z.start - o.t_switch) / o.period:.2f} periods after the switch, "
        f"confirmed at {z.confirmed_at:.2f} s, {z.frequency_hz:.3f} Hz" for z in o.zones)]
    return out, lines


def realistic_evaluation(demos: SignalDemos, path: Path) -> tuple[Path, list[str]]:
    """The detector on logs shaped like real ones: the table of every case and four of them drawn."""
    panels = [(p.name, p.t, p.x, p.zones, p.truth) for p in demos.panels]
    out = plot_zone_panels(panels, path, title="wheel torque logs as loggers write them (mean 2 kN·m, noise, "
                                               "jittered 400–500 Hz): zones shaded, dashed where confirmed")
    lines = ["Every case is a torque channel with a mean of 1.5–2.5 kN·m, white noise of 30–50 N·m and time "
             "stamps jittered around 400–500 Hz, read as a recording is read (resampled linearly) and run through "
             "the detector with its defaults. Start latency is in periods of the oscillation after the true onset; "
             "for growing onsets the true onset is when the amplitude reaches the in-band noise, and the "
             "detector's own latency (after the amplitude reached the start level, 2.5 × floor, and the "
             "confirmation level, 6 × floor) is given beside it. Targets: start within 2 periods, confirmed "
             "within 1 s, no false zone.", "", *format_table(demos.evaluation), "",
             "False zones on the shipped car recording (comma2k19 RAV4 wheel speeds, road events but no "
             "auto-oscillation): " + ", ".join(f"{k} {v}" for k, v in demos.car_false_zones.items()) + "."]
    return out, lines


def worked_example(demos: SignalDemos, path: Path) -> tuple[Path, list[str]]:
    """The worked example on the shipped recordings: the car's time base and spectra, the truck's MDF decoded."""
    rep = demos.car_timebase
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(8, 4))
    lines = [f"Car recording (comma2k19 RAV4, 60 s, four wheel speeds in m/s): {rep.samples} samples, median step "
             f"{rep.median_step * 1e3:.1f} ms, steps {rep.min_step * 1e3:.2f}–{rep.max_step * 1e3:.1f} ms, jitter "
             f"{rep.jitter:.2f}, no duplicates, gaps or NaNs; resampled linearly onto {1 / rep.median_step:.2f} Hz.", "",
             "| wheel | Welch Δf [Hz] | averages | dominant 1–20 Hz [Hz] | detector zones |", "|---|---|---|---|---|"]
    for c in demos.car:
        ax.semilogy(c.f, c.psd, lw=0.8, label=c.name)
        lines.append(f"| {c.name} | {c.df:.3f} | {c.averages} | {c.peak:.2f} ± {c.peak_uncertainty:.2f} | {c.zones} |")
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("PSD [(m/s)²/Hz]")
    ax.set_title("comma2k19 RAV4 wheel speeds: Welch PSD (Hann, 50 %, resampled linearly)", fontsize=9)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7)
    if demos.truck is None:
        lines += ["", "Truck J1939 log (MDF 4.11 raw CAN with its DBC): not read here — reading MDF and CAN needs "
                  "the io extra (`pip install 'tractionosc[io]'`)."]
        return save_figure(fig, path), lines
    desc = ", ".join(f"{n} ({samples} samples, {unit}, range {span:g})" for n, samples, unit, span in demos.truck)
    lines += ["", f"Truck J1939 log (MDF 4.11 raw CAN, decoded with the DBC through asammdf): {desc} — the vehicle "
              "stands, so both signals are constant and `psd`/`detect` refuse them with one clear line."]
    return save_figure(fig, path), lines


def signals_section(demos: SignalDemos, figdir: Path) -> tuple[list[str], list[Path]]:
    """The recordings part of the report: simulated spectra, the detector's evaluation, the worked example."""
    spec, spec_lines = simulated_spectra(demos, figdir / "signals-simulated-esd.png")
    zon, zone_lines = zones_figure(demos, figdir / "signals-zones.png")
    real, real_lines = realistic_evaluation(demos, figdir / "signals-detector-cases.png")
    ex, ex_lines = worked_example(demos, figdir / "signals-car-psd.png")
    lines = ["## Recordings, spectra and onset detection (SPEC §7)", "",
             "### Spectra of a simulated run (the paper's Fig. 17 form)", "",
             "The three signals share the drive's modes; the radial tyre deflection of the paper is in the bus section below.",
             "", *spec_lines, "", f"![esd](figures/{spec.name})", "",
             "### The onset detector on logs shaped like real ones", "", *real_lines, "",
             f"![detector cases](figures/{real.name})", "",
             "### Detector zones on a simulated run", "", *zone_lines, "", f"![zones](figures/{zon.name})", "",
             "### Worked example on the shipped recordings", "", *ex_lines, "", f"![car](figures/{ex.name})", ""]
    return lines, [spec, real, zon, ex]
