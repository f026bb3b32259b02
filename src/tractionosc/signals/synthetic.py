"""Synthetic logs shaped like real ones, with a known truth, for testing and evaluating the detector.

A :class:`SyntheticLog` is what a logger on an electric bus writes for one channel: a large mean
(wheel torque of 1.5–2.5 kN·m), white measurement noise, jittered time stamps around a nominal
rate (a logger at 400–500 Hz does not sample uniformly) and, on top, a known oscillation:

* ``step``: switched on at ``onset`` with full amplitude within one period;
* ``growing``: a soft onset, A₀·e^{(t − onset)/τ} capped at ``amplitude`` (self-excitation
  growing from almost nothing, e-folding time ``tau``);
* ``from_start``: present from the first sample for ``duration`` s (the rest quiet);
* ``bumps``: decaying responses A·e^{−ζωt}·sin(ω_d t) at the given times (no auto-oscillation);
* ``forced``: from ``onset`` on, the response of a stable mode (``frequency``, damping ratio ``zeta``)
  to white excitation — a narrow-band Gaussian process, scaled so that its RMS is ``amplitude``/√2,
  the RMS of a sinusoid of that amplitude (what a rough road makes of a damped drive-line mode).

It knows its true onset: for ``step`` and ``from_start`` the switch; for ``growing`` the moment the
oscillation's amplitude reaches the in-band noise amplitude (before that no detector can see it,
and the time it then takes to reach a detection level is the physics of growth, not detector
latency — both are reported by the evaluation). Nothing here knows any model: signals stay
model-free.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .recording import Channel, Recording


@dataclass(frozen=True)
class SyntheticLog:
    kind: str = "step"  # step, growing, from_start, bumps, forced, none
    duration: float = 30.0  # s, the log's length
    fs: float = 450.0  # Hz, the logger's nominal rate
    jitter: float = 0.15  # standard deviation of the time steps over the nominal step
    mean: float = 2000.0  # N·m
    noise: float = 40.0  # N·m, standard deviation of white noise
    frequency: float = 6.5  # Hz
    amplitude: float = 300.0  # N·m
    onset: float = 12.0  # s (step, growing); from_start: how long the oscillation lasts
    tau: float = 1.0  # s, e-folding time (growing)
    start_amplitude: float = 2.0  # N·m (growing)
    bumps: tuple[float, ...] = field(default=(4.0, 11.0, 19.0, 26.0))  # s (bumps)
    zeta: float = 0.1  # damping ratio of the bumps and of the forced mode
    seed: int = 0

    def times(self) -> np.ndarray:
        rng = np.random.default_rng(self.seed + 1000)
        n = int(self.duration * self.fs * 1.2) + 10
        steps = (1.0 + self.jitter * rng.standard_normal(n)) / self.fs
        steps = np.clip(steps, 0.2 / self.fs, None)  # jitter never reverses time
        t = np.cumsum(steps) - steps[0]
        return t[t <= self.duration]

    def envelope(self, t: np.ndarray) -> np.ndarray:
        """The oscillation's amplitude at ``t`` (0 where there is none)."""
        if self.kind == "step":
            return self.amplitude * np.clip((t - self.onset) * self.frequency, 0.0, 1.0)
        if self.kind == "growing":
            grown = self.start_amplitude * np.exp(np.clip((t - self.onset) / self.tau, None, 700.0))
            return np.where(t >= self.onset, np.minimum(grown, self.amplitude), 0.0)
        if self.kind == "from_start":
            return np.where(t < self.onset, self.amplitude, 0.0)
        return np.zeros_like(t)

    def values(self, t: np.ndarray) -> np.ndarray:
        rng = np.random.default_rng(self.seed)
        x = self.mean + self.noise * rng.standard_normal(t.size)
        x = x + self.envelope(t) * np.sin(2 * np.pi * self.frequency * t + 0.7)
        if self.kind == "bumps":
            wn = 2 * np.pi * self.frequency
            wd = wn * math.sqrt(1 - self.zeta**2)
            for tb in self.bumps:
                s = np.clip(t - tb, 0.0, None)
                x = x + np.where(t >= tb, self.amplitude * np.exp(-self.zeta * wn * s) * np.sin(wd * s), 0.0)
        if self.kind == "forced":
            x = x + np.where(t >= self.onset, self.forced_response(t), 0.0)
        return x

    def forced_response(self, t: np.ndarray) -> np.ndarray:
        """The ``forced`` kind's narrow-band process at ``t``: white noise through ω²/(s² + 2ζωs + ω²)
        (bilinear, at 20 × the mode's frequency or 1 kHz, whichever is more, after 30 time constants of
        settling), interpolated onto the log's stamps."""
        from scipy import signal

        rng = np.random.default_rng(self.seed + 2000)
        w = 2 * math.pi * self.frequency
        rate = max(1000.0, 20.0 * self.frequency)
        settle = int(30.0 / (self.zeta * w) * rate)
        b, a = signal.bilinear([w * w], [1.0, 2.0 * self.zeta * w, w * w], rate)
        y = signal.lfilter(b, a, rng.standard_normal(settle + int((t[-1] + 1.0) * rate)))[settle:]
        y *= self.amplitude / math.sqrt(2.0) / y.std()
        return np.interp(t, np.arange(y.size) / rate, y)

    def in_band_noise_amplitude(self, band: tuple[float, float] = (3.0, 12.0)) -> float:
        """√2 × the standard deviation of the white noise inside ``band`` (uniform sampling at fs)."""
        return self.noise * math.sqrt(2.0 * 2.0 * (band[1] - band[0]) / self.fs)

    def true_onset(self, band: tuple[float, float] = (3.0, 12.0)) -> float:
        """When the oscillation becomes as large as the in-band noise (see module docstring)."""
        if self.kind == "step":
            return self.onset
        if self.kind == "from_start":
            return 0.0
        if self.kind == "growing":
            level = self.in_band_noise_amplitude(band)
            return self.onset + self.tau * max(0.0, math.log(level / self.start_amplitude))
        return math.nan

    def time_to_reach(self, amplitude: float) -> float:
        """When the oscillation's envelope first reaches ``amplitude`` (nan if never)."""
        t = np.linspace(0.0, self.duration, int(self.duration * 2000) + 1)
        above = np.flatnonzero(self.envelope(t) >= amplitude)
        return float(t[above[0]]) if above.size else math.nan

    def recording(self, channel: str = "torque", unit: str = "Nm") -> Recording:
        t = self.times()
        return Recording(f"synthetic:{self.kind}", "synthetic",
                         {channel: Channel(channel, t, self.values(t), unit, f"synthetic:{self.kind}")})

    def write_csv(self, path, channel: str = "torque", unit: str = "Nm", scale: float = 1.0) -> None:
        """A CSV as a logger writes it: ``time[s],torque[Nm]`` (``scale`` converts to that unit)."""
        t = self.times()
        x = self.values(t) * scale
        with open(path, "w", encoding="utf-8") as fh:
            fh.write(f"time[s],{channel}[{unit}]\n")
            for a, b in zip(t, x):
                fh.write(f"{a:.6f},{b:.4f}\n")
