"""The recordings part of the report: spectra of simulated runs, detector zones, a worked example."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..data import recording_path
from ..laws import make_law
from ..models import drive_model
from ..signals import read_recording
from ..studies.detector_checks import belt_onset
from ..signals.detect import detect
from ..signals.evaluation import car_recording_false_zones, evaluation_table, format_table, realistic_cases
from ..signals.spectra import dominant_frequency, esd, welch
from ..signals.timebase import inspect, resample
from ..simulate import RunSettings, simulate
from .figures import pyplot, save_figure
from .signal_figures import plot_zone_panels, plot_zones


def simulated_spectra(path: Path) -> tuple[Path, list[str]]:
    """ESD of shaft torque, wheel speed and tyre (longitudinal) deflection of the traction model's
    transient: the paper's Fig. 17 form. The radial tyre deflection is in the bus section (it needs the twin)."""
    plt = pyplot()
    law = make_law("stribeck-poly", {"k": 40000.0, "V21": 0.5, "V22": 0.9})
    model = drive_model(law, mode="traction", sprung_mass=4000.0, wheel_mass=400.0, stiffness=1.0e6, damping=2000.0,
                        wheel_inertia=30.0, rotor_inertia=70.0, shaft_stiffness=1.2e5, shaft_damping=50.0,
                        radius=0.47, motor_torque=3000.0)
    ds = simulate(model, {"V1": 5.0, "V2": 5.0, "omega_k": 5.6 / 0.47, "omega_m": 5.6 / 0.47},
                  RunSettings(t_end=4.0, sample_rate=1000.0))
    fs = 1000.0
    series = {"shaft torque [N·m]": ds.shaft_torque.values, "wheel speed ω_k [rad/s]": ds.omega_k.values,
              "tyre longitudinal deflection x1 − x2 [m]": ds.x1.values - ds.x2.values}
    fig, axes = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
    lines = ["| signal | ESD peak [Hz] | second peak [Hz] |", "|---|---|---|"]
    for ax, (name, x) in zip(axes, series.items()):
        y = x - np.polyval(np.polyfit(ds.time.values, x, 1), ds.time.values)  # remove the acceleration trend
        f, e = esd(y, fs)
        sel = (f > 0.5) & (f < 30)
        ax.semilogy(f[sel], e[sel])
        ax.set_ylabel("ESD")
        ax.set_title(name, fontsize=8)
        ax.grid(alpha=0.3, which="both")
        order = np.argsort(e[sel])[::-1]
        fsel = f[sel]
        first = fsel[order[0]]
        second = next((fsel[k] for k in order if abs(fsel[k] - first) > 1.0), np.nan)
        lines.append(f"| {name} | {first:.2f} | {second:.2f} |")
    axes[-1].set_xlabel("frequency [Hz]")
    fig.suptitle("traction model, eq. (11) corrected, 3 kN·m: energy spectral densities of the start transient",
                 fontsize=9)
    return save_figure(fig, path), lines


def zones_figure(path: Path) -> tuple[Path, list[str]]:
    """The belt oscillator switched unstable: a zone that grows out of a decaying transient."""
    t, v, zones, t_switch, period = belt_onset()
    out = plot_zones(t, v, zones, path, title=f"belt oscillator switched into the falling branch at {t_switch:g} s",
                     ylabel="v [m/s]")
    lines = [f"- simulated onset (belt oscillator, v_b 0.9 → 1.2 m/s at {t_switch:g} s): " + "; ".join(
        f"zone {z.start:.2f}–{z.end:.2f} s, start {(z.start - t_switch) / period:.2f} periods after the switch, "
        f"confirmed at {z.confirmed_at:.2f} s, {z.frequency_hz:.3f} Hz" for z in zones)]
    return out, lines


def realistic_evaluation(path: Path) -> tuple[Path, list[str]]:
    """The detector on logs shaped like real ones: the table of every case and four of them drawn."""
    cases = realistic_cases()
    rows = evaluation_table()
    car = car_recording_false_zones()
    panels = []
    for name in ("step at 12 s of 30 s", "from the first sample, 90 % of the log", "growing τ = 1 s", "bumps ζ = 0.05"):
        log = cases[name]
        t, x, fs = resample(log.recording().channel("torque"))
        truth = None
        if log.kind in ("step", "growing", "from_start"):
            truth = (log.true_onset(), log.onset if log.kind == "from_start" else log.duration)
        panels.append((name, t, x, detect(x, fs, t0=float(t[0])), truth))
    out = plot_zone_panels(panels, path, title="wheel torque logs as loggers write them (mean 2 kN·m, noise, "
                                               "jittered 400–500 Hz): zones shaded, dashed where confirmed")
    lines = ["Every case is a torque channel with a mean of 1.5–2.5 kN·m, white noise of 30–50 N·m and time "
             "stamps jittered around 400–500 Hz, read as a recording is read (resampled linearly) and run through "
             "the detector with its defaults. Start latency is in periods of the oscillation after the true onset; "
             "for growing onsets the true onset is when the amplitude reaches the in-band noise, and the "
             "detector's own latency (after the amplitude reached the start level, 2.5 × floor, and the "
             "confirmation level, 6 × floor) is given beside it. Targets: start within 2 periods, confirmed "
             "within 1 s, no false zone.", "", *format_table(rows), "",
             "False zones on the shipped car recording (comma2k19 RAV4 wheel speeds, road events but no "
             "auto-oscillation): " + ", ".join(f"{k} {v}" for k, v in car.items()) + "."]
    return out, lines


def worked_example(path: Path) -> tuple[Path, list[str]]:
    """The worked example on the shipped recordings: the car's time base and spectra, the truck's MDF decoded."""
    car = read_recording(recording_path("wheel_speeds.csv"))
    rep = inspect(car.channel("FL"))
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(8, 4))
    lines = [f"Car recording (comma2k19 RAV4, 60 s, four wheel speeds in m/s): {rep.samples} samples, median step "
             f"{rep.median_step * 1e3:.1f} ms, steps {rep.min_step * 1e3:.2f}–{rep.max_step * 1e3:.1f} ms, jitter "
             f"{rep.jitter:.2f}, no duplicates, gaps or NaNs; resampled linearly onto {1 / rep.median_step:.2f} Hz.", "",
             "| wheel | Welch Δf [Hz] | averages | dominant 1–20 Hz [Hz] | detector zones |", "|---|---|---|---|---|"]
    for name in car.names:
        t, x, fs = resample(car.channel(name))
        p = welch(x, fs)
        peak = dominant_frequency(x, fs, (1.0, 20.0), psd=p)
        zones = detect(x, fs, t0=t[0], channel=name)
        ax.semilogy(p.f, p.p, lw=0.8, label=name)
        lines.append(f"| {name} | {p.df:.3f} | {p.averages} | {peak.frequency:.2f} ± {peak.uncertainty:.2f} | {len(zones)} |")
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("PSD [(m/s)²/Hz]")
    ax.set_title("comma2k19 RAV4 wheel speeds: Welch PSD (Hann, 50 %, resampled linearly)", fontsize=9)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7)
    if not io_extra_available():
        lines += ["", "Truck J1939 log (MDF 4.11 raw CAN with its DBC): not read here — reading MDF and CAN needs "
                  "the io extra (`pip install 'tractionosc[io]'`)."]
        return save_figure(fig, path), lines
    truck = read_recording(recording_path("FCBF0606-00000001.MF4"), dbc=recording_path("CSS-Electronics-SAE-J1939-DEMO.dbc"))
    desc = ", ".join(f"{n} ({len(c)} samples, {c.unit}, range {np.ptp(c.values):g})" for n, c in truck.channels.items())
    lines += ["", f"Truck J1939 log (MDF 4.11 raw CAN, decoded with the DBC through asammdf): {desc} — the vehicle "
              "stands, so both signals are constant and `psd`/`detect` refuse them with one clear line."]
    return save_figure(fig, path), lines


def io_extra_available() -> bool:
    """Whether the optional MDF/CAN readers (the ``io`` extra) are installed."""
    from importlib.util import find_spec

    return all(find_spec(name) is not None for name in ("asammdf", "cantools"))


def signals_section(figdir: Path) -> tuple[list[str], list[Path]]:
    """The recordings part of the report: simulated spectra, the detector's evaluation, the worked example."""
    spec, spec_lines = simulated_spectra(figdir / "signals-simulated-esd.png")
    zon, zone_lines = zones_figure(figdir / "signals-zones.png")
    real, real_lines = realistic_evaluation(figdir / "signals-detector-cases.png")
    ex, ex_lines = worked_example(figdir / "signals-car-psd.png")
    lines = ["## Recordings, spectra and onset detection (SPEC §7)", "",
             "### Spectra of a simulated run (the paper's Fig. 17 form)", "",
             "The three signals share the drive's modes; the radial tyre deflection of the paper is in the bus section below.",
             "", *spec_lines, "", f"![esd](figures/{spec.name})", "",
             "### The onset detector on logs shaped like real ones", "", *real_lines, "",
             f"![detector cases](figures/{real.name})", "",
             "### Detector zones on a simulated run", "", *zone_lines, "", f"![zones](figures/{zon.name})", "",
             "### Worked example on the shipped recordings", "", *ex_lines, "", f"![car](figures/{ex.name})", ""]
    return lines, [spec, real, zon, ex]
