"""Recordings: spectra, onset detection, drive-line damage, a log against the twin."""

from __future__ import annotations

from pathlib import Path
from typing import List, Optional

import typer

from ..errors import UserInputError
from .common import app, JSON_HELP, print_json, figure_out


CHANNEL_HELP = "Channel to use (repeatable; default: all). With --map, the mapped roles, e.g. wheel_speed.RL."
DBC_HELP = "DBC file decoding raw CAN frames (MDF4 bus logs, BLF, ASC)."
MAP_HELP = "Channel map (TOML): which channel is which quantity, unit and scale."


def print_notes(notes: list[str]) -> None:
    """What a reader left out, on stderr (one line each), so that stdout stays the result."""
    for note in notes:
        typer.echo(f"tractionosc: note: {note}", err=True)


def spectra_out(result, plot: Optional[Path], band, as_json: bool, *, title: str, normalise: bool = False) -> bool:
    """The figure of a spectral result (``--plot``), its readers' notes, and its rows as JSON with ``--json``
    (then True: nothing else to print)."""
    if plot:
        from ..report.signal_figures import plot_psds

        plot_psds(result.curves, plot, band=band, title=title, normalise=normalise)
    print_notes(result.notes)
    if as_json:
        print_json(result.rows)
    return as_json


DISORDER_HELP = "Time stamps that go backwards: error, or sort them."
DUPLICATES_HELP = "Repeated time stamps: error, or mean of their values."
RECORDING_HELP = "Recording: CSV, Parquet, MDF 3/4, BLF/ASC, or a tractionosc netCDF run (channels name.WHEEL)."


@app.command()
def psd(file: Path = typer.Argument(..., help=RECORDING_HELP),
        channel: List[str] = typer.Option([], "--channel", help=CHANNEL_HELP),
        dbc: Optional[Path] = typer.Option(None, "--dbc", help=DBC_HELP),
        channel_map: Optional[Path] = typer.Option(None, "--map", help=MAP_HELP),
        band: Optional[tuple[float, float]] = typer.Option(None, "--band", help="LOW HIGH (Hz) for the peak."),
        df: float = typer.Option(0.25, "--df", help="Target frequency resolution (Hz) of the Welch segments."),
        fs: Optional[float] = typer.Option(None, "--fs", help="Resampling rate (Hz); default 1/median step."),
        resample_method: str = typer.Option("linear", "--resample", help="Resampling: linear or hold."),
        nans: str = typer.Option("error", "--nans", help="NaN values: error, drop or interpolate."),
        max_gap: Optional[float] = typer.Option(None, "--max-gap", help="Longest gap (s) resampling may bridge "
                                                                       "(default 10 median steps)."),
        time_column: Optional[str] = typer.Option(None, "--time-column", help="CSV/Parquet time column (s)."),
        disorder: str = typer.Option("error", "--disorder", help=DISORDER_HELP),
        duplicates: str = typer.Option("error", "--duplicates", help=DUPLICATES_HELP),
        plot: Optional[Path] = typer.Option(None, "--plot", help="Write the spectra to this PNG, SVG, PDF or JPEG."),
        as_json: bool = typer.Option(False, "--json", help=JSON_HELP)) -> None:
    """Welch PSD per channel with window, overlap, Δf, averages and the dominant frequency ± uncertainty."""
    from ..signals.api import psd_file

    plot = figure_out(plot, "--plot")
    result = psd_file(file, channels=channel, dbc=dbc, channel_map=channel_map, band=band, df=df, fs=fs,
                      method=resample_method, nans=nans, max_gap=max_gap, time_column=time_column, disorder=disorder,
                      duplicates=duplicates)
    if spectra_out(result, plot, band, as_json, title=file.name):
        return
    for r in result.rows:
        typer.echo(f"{r['channel']}: peak {r['peak_hz']:.4f} ± {r['peak_hz_uncertainty']:.4f} Hz "
                   f"(fs {r['fs']:.6g} Hz, Δf {r['df']:.4g} Hz, {r['window']}, {r['averages']} averages)")


@app.command()
def detect(file: Path = typer.Argument(..., help=RECORDING_HELP),
           channel: List[str] = typer.Option([], "--channel", help=CHANNEL_HELP),
           dbc: Optional[Path] = typer.Option(None, "--dbc", help=DBC_HELP),
           channel_map: Optional[Path] = typer.Option(None, "--map", help=MAP_HELP),
           band: tuple[float, float] = typer.Option((3.0, 12.0), "--band", help="Band (Hz) watched for oscillation."),
           threshold: Optional[float] = typer.Option(
               None, "--threshold", help="Relative confirmation level, times the noise floor's amplitude (default 6; "
                                         "with --min-amplitude alone, no relative level)."),
           min_amplitude: Optional[str] = typer.Option(
               None, "--min-amplitude", help="Absolute confirmation level in the channel's unit, a number or a "
                                             "quantity such as \"200 N*m\" (converted to the channel's unit)."),
           fs: Optional[float] = typer.Option(None, "--fs", help="Resampling rate (Hz); default 1/median step."),
           nans: str = typer.Option("error", "--nans", help="NaN values: error, drop or interpolate."),
           max_gap: Optional[float] = typer.Option(None, "--max-gap", help="Longest gap (s) resampling may bridge."),
           time_column: Optional[str] = typer.Option(None, "--time-column", help="CSV/Parquet time column (s)."),
           disorder: str = typer.Option("error", "--disorder", help=DISORDER_HELP),
           duplicates: str = typer.Option("error", "--duplicates", help=DUPLICATES_HELP),
           as_json: bool = typer.Option(False, "--json", help=JSON_HELP)) -> None:
    """Find auto-oscillation zones (sustained or growing, not decaying transients): start, end, frequency,
    amplitude and mean in the channel's unit, and the nature of each zone and of each channel's whole record —
    self-excited (a limit cycle: nearly constant envelope), forced (narrow-band response to random excitation:
    a Rayleigh envelope) or transient (ringing that decays) — with the statistics behind it (--json:
    nature_evidence). Relative and absolute levels both hold when both are given."""
    from ..signals.api import detect_file
    from ..signals.detect import DetectorSettings

    if threshold is None and min_amplitude is None:
        threshold = 6.0
    low = 2.5 if threshold is None else min(2.5, 0.5 * threshold)
    settings = DetectorSettings(band=band, threshold=threshold, low=low)
    result = detect_file(file, channels=channel, dbc=dbc, channel_map=channel_map, settings=settings,
                         min_amplitude=min_amplitude, fs=fs, nans=nans, max_gap=max_gap, time_column=time_column,
                         disorder=disorder, duplicates=duplicates)
    print_notes(result.notes)
    if as_json:
        print_json({"zones": result.rows, "records": result.records})
        return
    if not result.rows:
        typer.echo("no oscillation zone")
    for z in result.rows:
        unit = f" {z['unit']}" if z["unit"] else ""
        typer.echo(f"{z['channel']}: {z['start']:.3f}–{z['end']:.3f} s, {z['frequency_hz']:.3g} Hz, amplitude "
                   f"{z['amplitude']:.4g}{unit} (floor {z['floor']:.3g}), mean {z['mean']:.5g}{unit}, confirmed at "
                   f"{z['confirmed_at']:.3f} s, {z['nature']} (contrast {z['nature_evidence']['contrast']:.2f})")
    for r in result.records:
        e = r["nature_evidence"]
        typer.echo(f"{r['channel']}, whole record: {r['nature']} at {e['frequency_hz']:.3g} Hz (envelope contrast "
                   f"{e['contrast']:.2f}: 0 a limit cycle, 1 a narrow-band response; {e['rings']} ring(s))")


@app.command()
def damage(file: Path = typer.Argument(..., help=RECORDING_HELP + " A bus run needs nothing else."),
           channel: List[str] = typer.Option([], "--channel", help="Torque channel (repeatable; a run's default: "
                                                                 "every driven wheel's wheel_torque.W)."),
           component: List[str] = typer.Option([], "--component", help="Component of the parameters' [fatigue] "
                                                                     "(repeatable; default all: reducer, shaft, "
                                                                     "bearing in the preset)."),
           exponent: Optional[float] = typer.Option(None, "--exponent", help="Exponent of the damage-equivalent "
                                                                            "load (default: the component's)."),
           reference_cycles: Optional[float] = typer.Option(None, "--reference-cycles",
                                                            help="Cycle count of the damage-equivalent load "
                                                                 "(default: the component's reference_cycles)."),
           duty: Optional[Path] = typer.Option(None, "--duty", help="Duty file: speed and rotation channels, torque "
                                                                  "and rotation scales (docs/validation-fatigue.md)."),
           params: Optional[str] = typer.Option(None, "--params", help="Parameter preset or file whose [fatigue] "
                                                                     "is used (default: a run's own, else ebus-18t)."),
           sn: Optional[Path] = typer.Option(None, "--sn", help="S-N file of [fatigue.NAME] tables, loads with "
                                                              "units (instead of --params)."),
           bins: int = typer.Option(32, "--bins", help="Bins of the rainflow matrix and the load duration "
                                                      "distribution (each axis)."),
           dbc: Optional[Path] = typer.Option(None, "--dbc", help=DBC_HELP),
           channel_map: Optional[Path] = typer.Option(None, "--map", help=MAP_HELP),
           time_column: Optional[str] = typer.Option(None, "--time-column", help="CSV/Parquet time column (s)."),
           plot: Optional[Path] = typer.Option(None, "--plot", help="Write the rainflow matrices and load duration "
                                                                    "distributions to this PNG, SVG, PDF or JPEG."),
           as_json: bool = typer.Option(False, "--json", help=JSON_HELP)) -> None:
    """Fatigue of the drive line from a torque history: load duration distribution (revolutions per torque
    bin, both signs), rainflow matrix (ASTM E1049; the residue counted as half cycles), damage-equivalent
    load, Miner's damage against each component's S-N curve (ISO 6336-6 gears, ISO 281 bearings, shafts
    with Goodman), per km and per hour. Loads are torques at the wheel, N*m."""
    from ..fatigue.api import damage_file

    plot = figure_out(plot, "--plot")
    result = damage_file(file, channels=channel, components=component, exponent=exponent,
                         reference_cycles=reference_cycles, duty=duty, params=params, sn=sn, bins=bins, dbc=dbc,
                         channel_map=channel_map, time_column=time_column)
    if plot:
        from ..report.fatigue_figures import plot_damage

        plot_damage(result.results, plot, title=file.name)
    print_notes(result.notes)
    if as_json:
        print_json(result.rows)
        return
    for r in result.rows:
        per_km = f", {r['damage_per_km']:.3g}/km (life {r['life_km']:.4g} km)" if r["damage_per_km"] else ""
        typer.echo(f"{r['channel']} {r['component']} ({r['method']}, k = {r['exponent']:g}): equivalent range "
                   f"{r['equivalent_range']:.5g} N*m at {r['reference_cycles']:.3g} cycles, damage {r['damage']:.4g}"
                   f"{per_km}, {r['damage_per_hour']:.3g}/h; {r['cycles_counted']:g} cycles "
                   f"({r['half_cycles']} half)")


@app.command()
def compare(recording: Path = typer.Argument(..., help=RECORDING_HELP),
            simulation: Path = typer.Argument(..., help="Simulation result (netCDF from simulate), or any recording."),
            pair: List[str] = typer.Option([], "--pair", help="RECORDING_CHANNEL=SIMULATION_VARIABLE (repeatable; "
                                                            "a variable per wheel as name.WHEEL)."),
            dbc: Optional[Path] = typer.Option(None, "--dbc", help=DBC_HELP),
            channel_map: Optional[Path] = typer.Option(None, "--map", help=MAP_HELP),
            band: tuple[float, float] = typer.Option((3.0, 12.0), "--band", help="Band (Hz) compared."),
            df: float = typer.Option(0.25, "--df", help="Frequency resolution (Hz)."),
            nans: str = typer.Option("error", "--nans", help="NaN values: error, drop or interpolate."),
            max_gap: Optional[float] = typer.Option(None, "--max-gap", help="Longest gap (s) resampling may bridge."),
            disorder: str = typer.Option("error", "--disorder", help=DISORDER_HELP),
            duplicates: str = typer.Option("error", "--duplicates", help=DUPLICATES_HELP),
            plot: Optional[Path] = typer.Option(None, "--plot", help="Write the overlaid spectra to this PNG, SVG, "
                                                                     "PDF or JPEG."),
            as_json: bool = typer.Option(False, "--json", help=JSON_HELP)) -> None:
    """Overlay spectra of a recording and a simulation; peak-frequency difference and spectral similarity."""
    from ..signals.api import compare_files

    plot = figure_out(plot, "--plot")
    pairs = []
    for item in pair:
        a, sep, b = item.partition("=")
        if not sep or not a.strip() or not b.strip():
            raise UserInputError(f"expected RECORDING_CHANNEL=SIMULATION_VARIABLE, got {item!r}", field="--pair")
        pairs.append((a.strip(), b.strip()))
    if not pairs and channel_map is not None:
        from ..signals.channelmap import load_map

        pairs = [(e.name, f"{e.role}.{e.wheel}" if e.wheel else e.role) for e in load_map(channel_map)]
    result = compare_files(recording, simulation, pairs=pairs, dbc=dbc, channel_map=channel_map, band=band,
                           df=df, nans=nans, max_gap=max_gap, disorder=disorder, duplicates=duplicates)
    if spectra_out(result, plot, band, as_json, title="recording against simulation", normalise=True):
        return
    for r in result.rows:
        typer.echo(f"{r['recording_channel']} vs {r['simulation_variable']}: peaks {r['peak_recording_hz']:.3f} / "
                   f"{r['peak_simulation_hz']:.3f} Hz (difference {r['peak_difference_hz']:+.3f} Hz), similarity "
                   f"{r['spectral_similarity']:.3f}, band RMS ratio {r['band_rms_ratio']:.3g}")
