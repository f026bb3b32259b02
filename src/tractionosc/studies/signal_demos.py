"""The recordings part of the report (SPEC §7) as results: energy spectral densities of the traction model's start
transient (the paper's Fig. 17 form), the detector on a simulated onset and on logs shaped like real ones, and
the worked example on the shipped recordings (the car's time base and spectra, the truck's MDF decoded)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..signals.detect import Zone

#: The traction model's motor torque whose start transient is analysed [N·m].
SPECTRA_TORQUE = 3000.0
#: The spectra's band [Hz] and how far apart the two peaks reported must be.
SPECTRA_BAND = (0.5, 30.0)
PEAK_SEPARATION = 1.0
#: The realistic logs drawn (names of :func:`tractionosc.signals.evaluation.realistic_cases`).
DRAWN_CASES = ("step at 12 s of 30 s", "from the first sample, 90 % of the log", "growing τ = 1 s", "bumps ζ = 0.05")
#: Where a peak of the car's wheel speeds is looked for [Hz].
CAR_BAND = (1.0, 20.0)


@dataclass(frozen=True)
class Spectrum:
    name: str
    f: np.ndarray  #: inside :data:`SPECTRA_BAND`
    esd: np.ndarray
    first_peak: float  #: [Hz]
    second_peak: float  #: the largest more than :data:`PEAK_SEPARATION` from the first (NaN if none)


@dataclass(frozen=True)
class Onset:
    t: np.ndarray
    v: np.ndarray
    zones: list[Zone]
    t_switch: float
    period: float


@dataclass(frozen=True)
class Panel:
    name: str
    t: np.ndarray
    x: np.ndarray
    zones: list[Zone]
    truth: tuple[float, float] | None  #: (true onset, true end) where the log has one


@dataclass(frozen=True)
class CarChannel:
    name: str
    f: np.ndarray
    psd: np.ndarray
    df: float
    averages: int
    peak: float
    peak_uncertainty: float
    zones: int


@dataclass(frozen=True)
class SignalDemos:
    spectra: list[Spectrum]
    onset: Onset
    evaluation: list[Any]  #: :class:`tractionosc.signals.evaluation.CaseResult` of every realistic case
    panels: list[Panel]
    car_false_zones: dict[str, int]
    car_timebase: Any  #: :class:`tractionosc.signals.timebase.TimebaseReport` of the car's FL channel
    car: list[CarChannel]
    truck: list[tuple[str, int, str, float]] | None  #: (channel, samples, unit, range); None without the io extra


def simulated_spectra() -> list[Spectrum]:
    """ESD of shaft torque, wheel speed and tyre (longitudinal) deflection of the traction model's transient, the
    acceleration trend removed. The radial tyre deflection is the bus's (it needs the twin)."""
    from ..signals.spectra import esd
    from .engine_demos import traction_run

    ds = traction_run(SPECTRA_TORQUE, t_end=4.0)
    fs = 1000.0
    series = {"shaft torque [N·m]": ds.shaft_torque.values, "wheel speed ω_k [rad/s]": ds.omega_k.values,
              "tyre longitudinal deflection x1 − x2 [m]": ds.x1.values - ds.x2.values}
    out = []
    for name, x in series.items():
        y = x - np.polyval(np.polyfit(ds.time.values, x, 1), ds.time.values)
        f, e = esd(y, fs)
        sel = (f > SPECTRA_BAND[0]) & (f < SPECTRA_BAND[1])
        order = np.argsort(e[sel])[::-1]
        fsel = f[sel]
        first = fsel[order[0]]
        second = next((fsel[k] for k in order if abs(fsel[k] - first) > PEAK_SEPARATION), np.nan)
        out.append(Spectrum(name, fsel, e[sel], float(first), float(second)))
    return out


def detector_panels() -> list[Panel]:
    """The realistic logs of :data:`DRAWN_CASES` read as recordings are read, with the detector's zones."""
    from ..signals.detect import detect
    from ..signals.evaluation import realistic_cases
    from ..signals.timebase import resample

    cases = realistic_cases()
    panels = []
    for name in DRAWN_CASES:
        log = cases[name]
        t, x, fs = resample(log.recording().channel("torque"))
        truth = None
        if log.kind in ("step", "growing", "from_start"):
            truth = (log.true_onset(), log.onset if log.kind == "from_start" else log.duration)
        panels.append(Panel(name, t, x, detect(x, fs, t0=float(t[0])), truth))
    return panels


def car_channels():
    """The shipped car recording: its FL time base and each wheel speed's Welch PSD, peak and detector zones."""
    from ..data import recording_path
    from ..signals import read_recording
    from ..signals.detect import detect
    from ..signals.spectra import dominant_frequency, welch
    from ..signals.timebase import inspect, resample

    car = read_recording(recording_path("wheel_speeds.csv"))
    channels = []
    for name in car.names:
        t, x, fs = resample(car.channel(name))
        p = welch(x, fs)
        peak = dominant_frequency(x, fs, CAR_BAND, psd=p)
        channels.append(CarChannel(name, p.f, p.p, p.df, p.averages, peak.frequency, peak.uncertainty,
                                   len(detect(x, fs, t0=t[0], channel=name))))
    return inspect(car.channel("FL")), channels


def truck_channels() -> list[tuple[str, int, str, float]] | None:
    """The shipped truck log's channels (MDF 4.11 raw CAN decoded with its DBC), None without the io extra."""
    from ..data import recording_path
    from ..signals import read_recording

    if not io_extra_available():
        return None
    truck = read_recording(recording_path("FCBF0606-00000001.MF4"), dbc=recording_path("CSS-Electronics-SAE-J1939-DEMO.dbc"))
    return [(n, len(c), c.unit, float(np.ptp(c.values))) for n, c in truck.channels.items()]


def io_extra_available() -> bool:
    """Whether the optional MDF/CAN readers (the ``io`` extra) are installed."""
    from importlib.util import find_spec

    return all(find_spec(name) is not None for name in ("asammdf", "cantools"))


def signal_demos() -> SignalDemos:
    """Every result of the recordings section."""
    from ..signals.evaluation import car_recording_false_zones, evaluation_table
    from .detector_checks import belt_onset

    timebase, car = car_channels()
    return SignalDemos(spectra=simulated_spectra(), onset=Onset(*belt_onset()), evaluation=evaluation_table(),
                       panels=detector_panels(), car_false_zones=car_recording_false_zones(), car_timebase=timebase,
                       car=car, truck=truck_channels())
