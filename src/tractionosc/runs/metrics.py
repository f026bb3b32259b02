"""Oscillation metric and zones of a twin run (SPEC §6.2), with the band taken from the modal table.

Band: the drive line has two limiting modes. While the tyre grips, the modal table's drive-line
modes (rotor and drive-line torsion states hold at least a quarter of the participation) give
``f_grip`` (lowest); when the wheel slides on the flat part of the tyre curve the road no longer
holds it and the drive line swings as a free two-inertia system, rotor against wheel,
``f_free = sqrt(c_m (1/J_w + 1/(J_m i²)))/2π`` (the mode the modal table shows at a sliding
operating point). The metric band is ``[0.6 f_grip, 1.25 f_free]``: the frequency shift with
sliding that the paper describes (its §3.2) stays inside. Signals are band-passed
with a 4th-order Butterworth filter run forwards and backwards (no phase lag, so zones line up
with the time axis). Per wheel, over a sliding window of ``window`` s (default 1 s, 5-8 periods):
band-limited RMS and peak-to-peak of the wheel torque (N·m) and of the wheel speed (rad/s).
A *zone* is a maximal interval, at least ``min_duration`` long, where the torque RMS exceeds
``torque_threshold`` (default 300 N·m at the wheel: 3 % of the 11 kN·m peak drive torque).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.ndimage import maximum_filter1d, minimum_filter1d, uniform_filter1d
from scipy.signal import butter, sosfiltfilt

from ..bus.layout import WHEELS

TORQUE_THRESHOLD = 300.0  # N·m
SPEED_THRESHOLD = 0.1  # rad/s
DRIVE_STATES = ("rotor", "twist")


def free_drive_line_frequency(p) -> float:
    """``f_free`` (Hz) of a drive line with its wheel free of the road (see module docstring): the highest of the
    layout's motors (each on its own wheel's inertia)."""
    from ..bus.layout import M, P, motor_row, motor_wheel, n_motors

    freqs = []
    for j in range(n_motors(p)):
        m = motor_row(p, j)
        j_rotor = p[m + M.J_ROTOR] * p[m + M.RATIO] ** 2
        j_wheel = p[P.J_WHEEL + motor_wheel(p, j)]
        freqs.append(float(np.sqrt(p[m + M.C_SHAFT] * (1.0 / j_wheel + 1.0 / j_rotor)) / (2 * np.pi)))
    return max(freqs)


def grip_drive_line_frequency(mode_list) -> float:
    """Lowest drive-line mode of a modal table (Hz)."""
    freqs = []
    for m in mode_list:
        share = sum(p for s, p in zip(m.dominant_states, m.participation) if s.startswith(DRIVE_STATES))
        if m.frequency_hz > 0 and share >= 0.25:
            freqs.append(m.frequency_hz)
    if not freqs:
        raise ValueError("no drive-line mode in the modal table")
    return min(freqs)


def drive_band(mode_list, p) -> tuple[float, float]:
    """``(f_lo, f_hi)`` of the metric from the twin's modes and parameters (see module docstring)."""
    return 0.6 * grip_drive_line_frequency(mode_list), 1.25 * free_drive_line_frequency(p)


@dataclass(frozen=True)
class Zone:
    wheel: str
    start: float
    end: float
    peak_rms: float
    peak_to_peak: float

    def as_dict(self) -> dict:
        return {"wheel": self.wheel, "start_s": self.start, "end_s": self.end, "peak_torque_rms_Nm": self.peak_rms,
                "peak_to_peak_Nm": self.peak_to_peak}


@dataclass(frozen=True)
class OscillationMetric:
    time: np.ndarray
    band: tuple[float, float]
    torque_rms: np.ndarray  # (n, 4)
    torque_p2p: np.ndarray
    speed_rms: np.ndarray
    speed_p2p: np.ndarray
    zones: list[Zone]

    def summary(self) -> dict:
        return {"band_hz": list(self.band),
                "max_torque_rms_Nm": dict(zip(WHEELS, map(float, self.torque_rms.max(axis=0)))),
                "max_torque_p2p_Nm": dict(zip(WHEELS, map(float, self.torque_p2p.max(axis=0)))),
                "max_speed_rms_rad_s": dict(zip(WHEELS, map(float, self.speed_rms.max(axis=0)))),
                "zones": [z.as_dict() for z in self.zones]}


def band_pass(x: np.ndarray, band, fs: float) -> np.ndarray:
    """The metric's zero-phase band-pass (4th-order Butterworth, forwards and backwards), along axis 0."""
    sos = butter(4, [band[0], min(band[1], 0.45 * fs)], btype="band", fs=fs, output="sos")
    return sosfiltfilt(sos, x - x.mean(axis=0), axis=0)


def oscillation_metric(ds, band: tuple[float, float], *, window: float = 1.0, settle: float = 1.0,
                       torque_threshold: float = TORQUE_THRESHOLD, min_duration: float = 0.5) -> OscillationMetric:
    """The metric of a §9.1 dataset ``ds``; the first ``settle`` s (filter start-up) are not zoned."""
    t = ds["time"].values
    fs = 1.0 / float(np.median(np.diff(t)))
    n_win = max(3, int(round(window * fs)))
    torque = band_pass(ds["wheel_torque"].values, band, fs)
    speed = band_pass(ds["wheel_speed"].values, band, fs)
    t_rms = np.sqrt(np.maximum(uniform_filter1d(torque**2, n_win, axis=0, mode="nearest"), 0.0))
    s_rms = np.sqrt(np.maximum(uniform_filter1d(speed**2, n_win, axis=0, mode="nearest"), 0.0))
    t_p2p = maximum_filter1d(torque, n_win, axis=0) - minimum_filter1d(torque, n_win, axis=0)
    s_p2p = maximum_filter1d(speed, n_win, axis=0) - minimum_filter1d(speed, n_win, axis=0)
    zones = []
    live = t >= t[0] + settle
    for w, name in enumerate(WHEELS):
        above = (t_rms[:, w] > torque_threshold) & live
        edges = np.flatnonzero(np.diff(np.r_[0, above.astype(int), 0]))
        for a, b in zip(edges[::2], edges[1::2]):
            if t[b - 1] - t[a] >= min_duration:
                zones.append(Zone(name, float(t[a]), float(t[b - 1]), float(t_rms[a:b, w].max()),
                                  float(t_p2p[a:b, w].max())))
    return OscillationMetric(t, band, t_rms, t_p2p, s_rms, s_p2p, zones)
