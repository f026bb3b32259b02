"""The channels as the paper's loggers saw them (issue 24): ABS period measurement, the inverter's torque estimate,
sampling and holding at the logger rate — against closed forms."""

import math

import numpy as np
import pytest

from tractionosc.bus.sensors import abs_wheel_speed, first_order_lag, hold_at


def test_abs_speed_of_a_steady_wheel_is_exact():
    t = np.linspace(0.0, 2.0, 4001)
    speed = abs_wheel_speed(t, np.full(t.size, 25.0), teeth=100, timeout=0.1)
    assert np.all(speed[t > 0.03] == pytest.approx(25.0, rel=1e-9))
    assert np.all(speed[t < 2 * 2 * math.pi / 100 / 25.0 - 1e-4] == 0.0)  # nothing before the second edge


def test_abs_speed_is_the_mean_over_the_last_tooth_pitch():
    """Period measurement: pitch / (t_k − t_{k−1}) is the mean of ω over that interval, held to the next edge."""
    t = np.linspace(0.0, 1.0, 200_001)
    omega = 20.0 + 4.0 * np.sin(2 * math.pi * 7.0 * t)
    teeth = 80
    speed = abs_wheel_speed(t, omega, teeth, timeout=0.1)
    angle = 20.0 * t + 4.0 / (2 * math.pi * 7.0) * (1 - np.cos(2 * math.pi * 7.0 * t))
    pitch = 2 * math.pi / teeth
    edges = np.interp(np.arange(1, int(angle[-1] // pitch) + 1) * pitch, angle, t)
    for k in (10, 50, 90):
        inside = (t > edges[k] + 1e-5) & (t < edges[k + 1] - 1e-5)
        assert np.allclose(speed[inside], pitch / (edges[k] - edges[k - 1]), rtol=1e-6)


def test_a_locked_wheel_reads_zero_eventually():
    t = np.linspace(0.0, 3.0, 30001)
    omega = np.where(t < 1.0, 10.0, 0.0)
    speed = abs_wheel_speed(t, omega, teeth=100, timeout=0.1)
    assert speed[np.searchsorted(t, 0.99)] == pytest.approx(10.0, rel=1e-6)
    late = t > 1.2
    pitch = 2 * math.pi / 100
    assert np.all(speed[late] <= pitch / (t[late] - 1.0 + 1e-3))  # falls as pitch over the time since the edge
    assert speed[-1] == pytest.approx(pitch / (3.0 - 1.0 + pitch / 10.0), rel=1e-3)  # 2 s after the last edge


def test_first_order_lag_is_exact_for_a_ramp():
    tau = 0.002
    t = np.sort(np.r_[0.0, np.random.default_rng(1).uniform(0.0, 0.05, 300)])
    y = first_order_lag(t, t.copy(), tau)
    np.testing.assert_allclose(y, t - tau * (1 - np.exp(-t / tau)), rtol=0, atol=1e-13)
    np.testing.assert_array_equal(first_order_lag(t, t.copy(), 0.0), t)


def test_hold_at_changes_only_at_the_logger_ticks():
    t = np.arange(0.0, 1.0, 0.005)
    held = hold_at(t, np.sin(t * 20), 100.0)
    changes = t[1:][np.diff(held) != 0]
    assert np.allclose((changes * 100.0) % 1.0 * 0, 0) and np.allclose(np.round(changes * 100.0), changes * 100.0)
    assert held[0] == np.sin(0.0)


def test_a_bus_run_carries_the_logged_channels():
    from tractionosc.bus.twin import BusTwin

    twin = BusTwin.from_scenario("straight-accel-dry", t_end=3.0)
    ds = twin.run()
    for name in ("abs_wheel_speed", "rotor_wheel_speed", "torque_estimate"):
        assert name in ds and np.all(np.isfinite(ds[name].values))
    late = ds["time"].values > 1.0
    true, seen = ds["wheel_speed"].values[late], ds["abs_wheel_speed"].values[late]
    assert np.abs(seen - true).max() < 0.05 * np.abs(true).max()
    assert np.allclose(ds["torque_estimate"].values[late], ds["motor_torque"].values[late], rtol=0.05, atol=20.0)
