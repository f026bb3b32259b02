"""File-level entry points used by the CLI: psd, detect, compare."""

from __future__ import annotations

from pathlib import Path
from typing import Any, Sequence

import numpy as np

from ..errors import UserInputError
from .channelmap import apply_map, load_map
from .compare import compare_series, load_simulation, simulation_series
from .detect import DetectorSettings, detect
from .readers import read_recording
from .recording import Recording
from .spectra import dominant_frequency, welch
from .timebase import resample


def load(path, *, channels: Sequence[str] = (), dbc=None, channel_map=None, time_column=None) -> Recording:
    if channel_map is not None:
        entries = load_map(channel_map)
        rec = read_recording(path, dbc=dbc, time_column=time_column, channels=sorted({e.channel for e in entries}))
        rec = apply_map(rec, entries, str(channel_map))
        return rec.select(list(channels) or None)
    return read_recording(path, dbc=dbc, time_column=time_column, channels=list(channels) or None)


def uniform(rec: Recording, name: str, *, fs=None, method="linear", nans="error", max_gap=None):
    ch = rec.channel(name)
    t, x, rate = resample(ch, fs, method=method, nans=nans, max_gap=max_gap)
    if np.ptp(x) == 0:
        raise UserInputError(f"channel {name!r} is constant: nothing to analyse", source=rec.source)
    return t, x, rate


def psd_file(path, *, channels=(), dbc=None, channel_map=None, band=None, df=0.25, fs=None, method="linear",
             nans="error", max_gap=None, time_column=None, plot=None) -> list[dict[str, Any]]:
    rec = load(path, channels=channels, dbc=dbc, channel_map=channel_map, time_column=time_column)
    rows, curves = [], []
    for name in rec.names:
        t, x, rate = uniform(rec, name, fs=fs, method=method, nans=nans, max_gap=max_gap)
        p = welch(x, rate, df=df, name=name)
        peak = dominant_frequency(x, rate, band, psd=p)
        rows.append({"channel": name, "unit": rec.channel(name).unit, "fs": rate, "df": p.df, "window": p.window,
                     "overlap": p.overlap, "nperseg": p.nperseg, "averages": p.averages,
                     "resampled": f"{method} onto {rate:.6g} Hz", "band": list(band) if band else None,
                     "peak_hz": peak.frequency, "peak_hz_uncertainty": peak.uncertainty})
        curves.append((name, p))
    if plot:
        from ..report.signal_figures import plot_psds

        plot_psds(curves, plot, band=band, title=Path(path).name)
    return rows


def detect_file(path, *, channels=(), dbc=None, channel_map=None, settings=DetectorSettings(), fs=None,
                method="linear", nans="error", max_gap=None, time_column=None) -> dict[str, Any]:
    rec = load(path, channels=channels, dbc=dbc, channel_map=channel_map, time_column=time_column)
    zones = []
    for name in rec.names:
        t, x, rate = uniform(rec, name, fs=fs, method=method, nans=nans, max_gap=max_gap)
        zones += [z.to_dict() for z in detect(x, rate, t0=float(t[0]), channel=name, settings=settings)]
    return {"zones": zones, "settings": {"band": list(settings.band), "threshold": settings.threshold,
                                         "low": settings.low, "decay_ratio": settings.decay_ratio,
                                         "periods": settings.periods, "baseline_s": settings.baseline_seconds}}


def compare_files(recording, simulation, *, pairs: Sequence[tuple[str, str]], dbc=None, channel_map=None,
                  band=(3.0, 12.0), df=0.25, time_column=None, plot=None) -> list[dict[str, Any]]:
    if not pairs:
        raise UserInputError("name at least one pair RECORDING_CHANNEL=SIMULATION_VARIABLE", field="--pair")
    rec = load(recording, channels=[a for a, _ in pairs], dbc=dbc, channel_map=channel_map, time_column=time_column)
    ds = load_simulation(simulation)
    out, curves = [], []
    try:
        for a, b in pairs:
            _, x, rate = uniform(rec, a)
            _, y, sim_fs = simulation_series(ds, b, str(simulation))
            comp, (pa, pb) = compare_series(a, x, rate, b, y, sim_fs, tuple(band), df)
            out.append(comp.to_dict())
            curves += [(f"recording {a}", pa), (f"simulation {b}", pb)]
    finally:
        ds.close()
    if plot:
        from ..report.signal_figures import plot_psds

        plot_psds(curves, plot, band=band, title="recording against simulation", normalise=True)
    return out
