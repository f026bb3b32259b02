"""The channels as the paper's loggers saw them (issue 24): what an ABS sensor and an inverter report, next to
the twin's true states.

The paper's "wheel speed" and "motor torque" are logged signals, not states:

* ``abs_wheel_speed`` — an inductive or Hall sensor over a tone ring of ``N`` teeth gives an edge each time the
  wheel turns 2π/N; the ABS unit's speed is one tooth pitch over the time between the last two edges, held
  until the next edge (period measurement; Bosch, *Automotive Handbook*, wheel-speed sensors). With no edge for
  ``abs_timeout`` s the speed falls as pitch / (time since the last edge) — the unit knows at least that much
  — so a locked wheel reads 0 eventually. The edges are found on the wheel angle, the time integral of the
  twin's wheel speed (trapezoidal over the run's samples, linear in between): the sensor's quantisation in
  time and its averaging over one pitch are both in it.
* ``rotor_wheel_speed`` — the inverter's rotor speed (resolver) over the reducer ratio: the drive line's
  wheel-side speed as the motor sees it.
* ``torque_estimate`` — the inverter's air-gap torque estimate from its measured phase currents: the twin's
  air-gap torque through a first-order lag (the current measurement and estimator; exact discretisation on
  the run's samples).

All three are then sampled at ``logger_rate`` and held (zero-order) on the run's time grid, as a CAN logger
records them. They are computed after the run from its samples (they feed nothing back), so they need a
sample rate well above the tooth rate only for the edges' timing: the error of an edge is below one sample's
share of the angle interpolation, which is second order in the step.
"""

from __future__ import annotations

import math

import numpy as np


def hold_at(t: np.ndarray, x: np.ndarray, rate: float) -> np.ndarray:
    """``x`` sampled at ``rate`` (ticks at t₀ + k/rate) and held between ticks, on the grid ``t`` (along axis 0)."""
    ticks = t[0] + np.floor((t - t[0]) * rate + 1e-9) / rate
    idx = np.clip(np.searchsorted(t, ticks + 1e-12, side="right") - 1, 0, t.size - 1)
    return x[idx]


def abs_wheel_speed(t: np.ndarray, omega: np.ndarray, teeth: int, timeout: float) -> np.ndarray:
    """The ABS unit's speed (rad/s) of one wheel on the grid ``t`` from its true speed ``omega`` (module
    docstring); 0 until the second edge. A wheel turning backwards gives edges too (the sensor cannot tell the
    direction): the angle used is the integral of |ω|."""
    pitch = 2.0 * math.pi / teeth
    angle = np.concatenate([[0.0], np.cumsum(0.5 * (np.abs(omega[1:]) + np.abs(omega[:-1])) * np.diff(t))])
    n_edges = int(angle[-1] // pitch)
    out = np.zeros(t.size)
    if n_edges < 2:
        return out
    edges = np.interp(np.arange(1, n_edges + 1) * pitch, angle, t)
    k = np.searchsorted(edges, t, side="right") - 1  # the last edge at or before each sample
    ok = k >= 1
    last, before = edges[np.maximum(k, 1)], edges[np.maximum(k, 1) - 1]
    speed = pitch / np.maximum(last - before, 1e-12)
    stale = t - last > timeout
    speed = np.where(stale, np.minimum(speed, pitch / np.maximum(t - before, 1e-12)), speed)
    out[ok] = speed[ok]
    return out


def first_order_lag(t: np.ndarray, x: np.ndarray, tau: float) -> np.ndarray:
    """``x`` through 1/(τ s + 1), exactly discretised for ``x`` linear between samples, starting in steady state
    (along axis 0)."""
    if tau <= 0:
        return x.copy()
    y = np.empty_like(x, dtype=float)
    y[0] = x[0]
    dt = np.diff(t)
    a = np.exp(-dt / tau)
    b = 1.0 - tau / dt * (1.0 - a)  # weight of the new sample for a ramp between samples
    for i in range(1, t.size):
        y[i] = a[i - 1] * y[i - 1] + (1.0 - a[i - 1] - b[i - 1]) * x[i - 1] + b[i - 1] * x[i]
    return y


def logger_channels(t, wheel_speed, rotor_speed, torque, ratios, sensors) -> dict[str, np.ndarray]:
    """``abs_wheel_speed`` (time, wheel), ``rotor_wheel_speed`` and ``torque_estimate`` (time, motor), held at the
    logger rate. ``sensors`` is the parameters' ``[sensors]`` block; ``ratios`` the reducer ratio per motor."""
    rate = sensors.logger_rate
    abs_speed = np.column_stack([abs_wheel_speed(t, wheel_speed[:, w], sensors.abs_teeth, sensors.abs_timeout)
                                 for w in range(wheel_speed.shape[1])])
    rotor_wheel = rotor_speed / np.asarray(ratios, float)[None, :]
    estimate = first_order_lag(t, torque, sensors.torque_estimate_time_constant)
    return {"abs_wheel_speed": hold_at(t, abs_speed, rate), "rotor_wheel_speed": hold_at(t, rotor_wheel, rate),
            "torque_estimate": hold_at(t, estimate, rate)}
