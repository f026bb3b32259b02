"""Measured performance of the onset detector (docs/validation.md; tests; benchmarks/signals.py).

* synthetic onsets: a sinusoid of frequency f switched on at t₀ with a linear amplitude ramp over
  ``growth_periods`` periods, in white noise; error of ``start`` and latency of ``confirmed_at``;
* decaying transients (bump responses): damped sinusoids of damping ratio ζ in noise; false zones;
* a simulated run with a known onset: the Stribeck belt oscillator held at a stable belt speed, then
  switched at t₀ into the falling branch, where its cycle grows (engine run, measurement noise added).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .detect import DetectorSettings, detect


@dataclass(frozen=True)
class OnsetResult:
    growth_periods: float
    snr: float
    detected: bool
    start_error: float  # s, start − t₀
    latency: float  # s, confirmed_at − t₀
    period: float

    @property
    def start_error_periods(self) -> float:
        return self.start_error / self.period


def synthetic_onset(f=6.5, growth_periods=1.0, amplitude=5.0, noise=1.0, fs=200.0, t0=20.0, duration=40.0,
                    seed=0, settings=DetectorSettings()) -> OnsetResult:
    rng = np.random.default_rng(seed)
    t = np.arange(0, duration, 1 / fs)
    ramp = np.clip((t - t0) * f / growth_periods, 0, 1)
    x = rng.normal(0, noise, t.size) + amplitude * ramp * np.sin(2 * np.pi * f * (t - t0))
    zones = [z for z in detect(x, fs, settings=settings) if z.end > t0]
    if not zones:
        return OnsetResult(growth_periods, amplitude / noise, False, math.nan, math.nan, 1 / f)
    z = zones[0]
    return OnsetResult(growth_periods, amplitude / noise, True, z.start - t0, z.confirmed_at - t0, 1 / f)


def false_zones_in_transients(zeta=0.1, f=8.0, amplitude=30.0, noise=1.0, fs=200.0, bumps=(5, 12, 25, 33),
                              duration=40.0, seed=0, settings=DetectorSettings()) -> int:
    rng = np.random.default_rng(seed)
    t = np.arange(0, duration, 1 / fs)
    x = rng.normal(0, noise, t.size)
    wn = 2 * np.pi * f
    for tb in bumps:
        m = t >= tb
        x[m] += amplitude * np.exp(-zeta * wn * (t[m] - tb)) * np.sin(wn * math.sqrt(1 - zeta**2) * (t[m] - tb))
    return len(detect(x, fs, settings=settings))


def simulated_onset(t0=30.0, t_end=150.0, fs=50.0, noise=0.005, seed=0, settings=DetectorSettings(band=(0.1, 0.3), baseline=20.0)):
    """Belt oscillator (m = c = 1: 0.16 Hz) at v_b = 0.9 (stable) until t₀, then v_b = 1.2 (unstable)."""
    from ..laws import make_law
    from ..models import belt_oscillator
    from ..simulate import RunSettings, simulate

    law = make_law("stribeck-poly", {"k": 3.0, "V21": 1.0, "V22": 2.0})
    model = belt_oscillator(law, mass=1.0, stiffness=1.0, damping=0.0, belt_speed=0.9)
    first = simulate(model, {"x": float(law(0.9)) + 0.01}, RunSettings(t_end=t0, sample_rate=fs))
    y0 = np.array([float(first.x[-1]), float(first.v[-1])])
    second = simulate(model, y0, RunSettings(t_end=t_end - t0, sample_rate=fs), parameters={"belt_speed": 1.2})
    v = np.concatenate([first.v.values[:-1], second.v.values])
    rng = np.random.default_rng(seed)
    v = v + rng.normal(0, noise, v.size)
    zones = [z for z in detect(v, fs, settings=settings) if z.end > t0]
    return zones, t0, 1 / 0.159
