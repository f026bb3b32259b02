"""File-level entry points used by the CLI: psd, detect, compare. They read and compute; they draw nothing
(the spectra come back for the caller to plot), so that signals stay below the report in the data flow.

Any recording kind of :mod:`.readers` works on either side, a tractionosc netCDF run included.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Any, Sequence

import numpy as np

from .. import checks
from ..errors import UserInputError
from ..units import to_unit
from .channelmap import apply_map, load_map
from .compare import compare_series
from .detect import DetectorSettings, detect
from .nature import classify_record
from .readers import read_recording
from .recording import Recording
from .spectra import PSD, dominant_frequency, welch
from .timebase import resample


@dataclass
class FileResult:
    """Rows for the table or JSON, spectra to plot (``(label, PSD)``) and the readers' notes."""

    rows: list[dict[str, Any]]
    curves: list[tuple[str, PSD]] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    records: list[dict[str, Any]] = field(default_factory=list)  # per channel: the whole record's verdict


def load(path, *, channels: Sequence[str] = (), dbc=None, channel_map=None, time_column=None) -> Recording:
    """A recording, through a channel map if one is given, with only ``channels`` kept."""
    if channel_map is not None:
        entries = load_map(channel_map)
        rec = read_recording(path, dbc=dbc, time_column=time_column, channels=sorted({e.channel for e in entries}))
        mapped = apply_map(rec, entries, str(channel_map))
        mapped.skipped = rec.skipped
        return mapped.select(list(channels) or None)
    return read_recording(path, dbc=dbc, time_column=time_column, channels=list(channels) or None)


def notes_of(rec: Recording) -> list[str]:
    """The recording's skipped items as note lines naming its file."""
    return [f"{rec.source}: skipped {item}" for item in rec.skipped]


def uniform(rec: Recording, name: str, *, fs=None, method="linear", nans="error", max_gap=None, disorder="error",
            duplicates="error"):
    """A channel on a uniform grid ``(t, x, fs)`` (see :func:`~.timebase.resample`); a constant channel is an
    error."""
    ch = rec.channel(name)
    t, x, rate = resample(ch, fs, method=method, nans=nans, max_gap=max_gap, disorder=disorder, duplicates=duplicates)
    if np.ptp(x) == 0:
        raise UserInputError(f"channel {name!r} is constant: nothing to analyse", source=rec.source)
    return t, x, rate


def psd_file(path, *, channels=(), dbc=None, channel_map=None, band=None, df=0.25, fs=None, method="linear",
             nans="error", max_gap=None, time_column=None, disorder="error", duplicates="error") -> FileResult:
    """Welch PSD and dominant frequency per channel of a recording (rows and the spectra to plot)."""
    checks.above(df, 0.0, "--df")
    checks.band(band)
    rec = load(path, channels=channels, dbc=dbc, channel_map=channel_map, time_column=time_column)
    result = FileResult([], notes=notes_of(rec))
    for name in rec.names:
        t, x, rate = uniform(rec, name, fs=fs, method=method, nans=nans, max_gap=max_gap, disorder=disorder,
                             duplicates=duplicates)
        if band is not None and band[1] > rate / 2:
            raise UserInputError(f"band {band[0]:g}–{band[1]:g} Hz reaches past the Nyquist frequency of {name!r}",
                                 field="--band", allowed=f"HIGH <= {rate / 2:g} Hz")
        p = welch(x, rate, df=df, name=name)
        peak = dominant_frequency(x, rate, band, psd=p)
        result.rows.append({"channel": name, "unit": rec.channel(name).unit, "fs": rate, "df": p.df,
                            "window": p.window, "overlap": p.overlap, "nperseg": p.nperseg, "averages": p.averages,
                            "resampled": f"{method} onto {rate:.6g} Hz", "band": list(band) if band else None,
                            "peak_hz": peak.frequency, "peak_hz_uncertainty": peak.uncertainty})
        result.curves.append((name, p))
    return result


def detect_file(path, *, channels=(), dbc=None, channel_map=None, settings=DetectorSettings(), min_amplitude=None,
                fs=None, method="linear", nans="error", max_gap=None, time_column=None, disorder="error",
                duplicates="error") -> FileResult:
    """Zones per channel, each with its nature, and in ``records`` the nature of each channel's strongest
    oscillation in the band over the whole record (:func:`.nature.classify_record`: the verdict where no zone
    is found, e.g. a forced response that never rises from its own level). ``min_amplitude`` is a number in
    each channel's unit or a quantity string (``"200 N*m"``) converted to it; it replaces
    ``settings.min_amplitude``."""
    if settings.threshold is not None:
        checks.above(settings.threshold, 1.0, "--threshold")
    checks.band(settings.band)
    rec = load(path, channels=channels, dbc=dbc, channel_map=channel_map, time_column=time_column)
    result = FileResult([], notes=notes_of(rec))
    for name in rec.names:
        channel_settings = settings
        if min_amplitude is not None:
            unit = rec.channel(name).unit
            level = to_unit(min_amplitude, unit, field="--min-amplitude", source=f"{rec.source}: {name}")
            channel_settings = replace(settings, min_amplitude=level)
        t, x, rate = resample(rec.channel(name), fs, method=method, nans=nans, max_gap=max_gap, disorder=disorder,
                              duplicates=duplicates)
        if np.ptp(x) == 0:  # nothing moves, nothing oscillates: no zone (an undriven wheel's torque)
            result.notes.append(f"{rec.source}: {name} is constant, no zone")
            continue
        for zone in detect(x, rate, t0=float(t[0]), channel=name, settings=channel_settings):
            result.rows.append({**zone.to_dict(), "unit": rec.channel(name).unit})
        result.records.append({"channel": name, **classify_record(x, rate, settings.band).to_dict()})
    return result


def compare_files(recording, simulation, *, pairs: Sequence[tuple[str, str]], dbc=None, channel_map=None,
                  band=(3.0, 12.0), df=0.25, time_column=None, nans="error", max_gap=None, disorder="error",
                  duplicates="error") -> FileResult:
    """Recording channel against simulation variable, pair by pair. The simulation is read as a
    recording too (a netCDF run, per-wheel variables as ``name.WHEEL``), each side resampled onto
    its own uniform grid."""
    checks.above(df, 0.0, "--df")
    checks.band(band)
    if not pairs:
        raise UserInputError("name at least one pair RECORDING_CHANNEL=SIMULATION_VARIABLE", field="--pair")
    rec = load(recording, channels=[a for a, _ in pairs], dbc=dbc, channel_map=channel_map, time_column=time_column)
    sim = read_recording(simulation, channels=sorted({b for _, b in pairs}))
    result = FileResult([], notes=notes_of(rec) + notes_of(sim))
    policies = dict(nans=nans, max_gap=max_gap, disorder=disorder, duplicates=duplicates)
    for a, b in pairs:
        _, x, rate = uniform(rec, a, **policies)
        _, y, sim_fs = uniform(sim, b, **policies)
        comp, (pa, pb) = compare_series(a, x, rate, b, y, sim_fs, tuple(band), df)
        result.rows.append(comp.to_dict())
        result.curves += [(f"recording {a}", pa), (f"simulation {b}", pb)]
    return result
