"""Suppression judged by nature (issue 25, item 3): steps, ringing, the split by nature and the reserve, each against
a known answer, then on the twin."""

import json
import math

import numpy as np
import pytest
import xarray as xr

from tractionosc.studies import suppression_nature as sn
from tractionosc.studies.torque_steps import torque_steps

FS = 200.0


def _dataset(t, torque, pedal, brake=None, slip=None):
    n = t.size
    wheels = np.zeros((n, 4))
    wheels[:, 2] = torque
    wheels[:, 3] = torque
    sl = np.zeros((n, 4)) if slip is None else slip
    return xr.Dataset({"wheel_torque": (("time", "wheel"), wheels), "pedal": ("time", pedal),
                       "brake_pedal": ("time", np.zeros(n) if brake is None else brake),
                       "slip": (("time", "wheel"), sl)}, coords={"time": t})


def second_order_step(t, t0, initial, delta, zeta, f_n):
    """The unit step response of ω_n²/(s² + 2ζω_n s + ω_n²) from ``t0``, scaled: the textbook overshoot
    exp(−πζ/√(1−ζ²)) and envelope e^{−ζω_n t}/√(1−ζ²)."""
    wn = 2 * math.pi * f_n
    wd = wn * math.sqrt(1 - zeta**2)
    tau = np.maximum(t - t0, 0.0)
    y = 1 - np.exp(-zeta * wn * tau) * (np.cos(wd * tau) + zeta / math.sqrt(1 - zeta**2) * np.sin(wd * tau))
    return initial + delta * np.where(t >= t0, y, 0.0)


@pytest.mark.parametrize("zeta", [0.05, 0.1, 0.2, 0.4])
def test_a_second_order_ring_has_the_textbook_overshoot_and_settling_time(zeta):
    t = np.arange(0, 6, 1 / FS)
    f_n = 7.0
    pedal = np.where(t < 2.0, 0.2, 0.8)
    torque = second_order_step(t, 2.0, 1000.0, 4000.0, zeta, f_n)
    ds = _dataset(t, torque, pedal)
    steps = torque_steps(ds, [2, 3])
    assert [(s.kind, s.end) for s in steps] == [("tip-in", pytest.approx(2.0, abs=1 / FS))]
    (ring,) = sn.ringing(ds, steps, 2, (3.0, 15.0))
    assert ring["step_Nm"] == pytest.approx(4000.0, rel=1e-2)  # the final value: the mean of the window's second half
    assert ring["overshoot"] == pytest.approx(math.exp(-math.pi * zeta / math.sqrt(1 - zeta**2)), abs=0.01)
    # 10 % settling: the envelope reaches 0.1 at t_env; the last excursion lies within half a period before it
    wn = 2 * math.pi * f_n
    t_env = math.log(1 / (0.1 * math.sqrt(1 - zeta**2))) / (zeta * wn)
    if t_env < 0.75 * sn.RING_WINDOW:
        assert t_env - 0.5 / (f_n * math.sqrt(1 - zeta**2)) - 2 / FS <= ring["settling_s"] <= t_env + 2 / FS
    else:  # rings on past the window: not settled, said so
        assert ring["settling_s"] is None


def test_more_damping_less_ringing_peak_to_peak():
    t = np.arange(0, 6, 1 / FS)
    pedal = np.where(t < 2.0, 0.2, 0.8)
    p2p = [sn.ringing(_dataset(t, second_order_step(t, 2.0, 0.0, 4000.0, z, 7.0), pedal),
                      torque_steps(_dataset(t, t * 0, pedal), [2]), 2, (3.0, 15.0))[0]["peak_to_peak_Nm"]
           for z in (0.05, 0.2, 0.7)]
    assert p2p[0] > p2p[1] > p2p[2]


def test_steps_are_pedal_ramps_and_re_grips():
    t = np.arange(0, 10, 1 / FS)
    pedal = np.interp(t, [0, 1, 1.1, 4, 4.5, 10], [0, 0, 1.0, 1.0, 0.0, 0.0])
    brake = np.interp(t, [0, 6, 6.3, 8, 8.05, 10], [0, 0, 0.35, 0.35, 0.25, 0.25])  # a 0.1 release is no step
    slip = np.zeros((t.size, 4))
    slip[(t > 1.5) & (t < 2.5), 3] = 0.4  # spins for 1 s, grips at 2.5 s
    slip[(t > 3.0) & (t < 3.1), 2] = 0.4  # 0.1 s of spin: no re-grip
    steps = torque_steps(_dataset(t, t * 0, pedal, brake, slip), [2, 3])
    assert [(s.kind, round(s.end, 2), s.wheel) for s in steps] == [
        ("tip-in", 1.1, None), ("re-grip", 2.5, 3), ("tip-out", 4.5, None), ("brake applied", 6.3, None)]


def test_the_split_by_nature_gives_each_nature_its_zones_amplitude():
    t = np.arange(0, 10, 1 / FS)
    x = np.zeros((t.size, 4))
    x[:, 2] = np.where((t >= 2) & (t < 4), 500.0, np.where((t >= 6) & (t < 7), 200.0, 50.0)) * np.sin(2 * np.pi * 7 * t)
    zones = [{"wheel": "RL", "start_s": 2.0, "end_s": 4.0, "nature": "forced"},
             {"wheel": "RL", "start_s": 6.0, "end_s": 7.0, "nature": "transient"},
             {"wheel": "RR", "start_s": 0.0, "end_s": 10.0, "nature": "self-excited"}]
    split = sn.nature_split(zones, x, t, 2, 1.0)
    assert split["amplitude_forced"] == pytest.approx(500.0, rel=0.01)
    assert split["amplitude_transient"] == pytest.approx(200.0, rel=0.02)
    assert split["amplitude_self_excited"] == 0.0 and split["zones_self_excited"] == 0
    assert split["amplitude_outside_zones"] == pytest.approx(50.0, rel=0.02)
    assert split["zones_forced"] == 1 and split["zone_seconds_forced"] == pytest.approx(2.0)


def test_the_tip_in_on_the_twin_reports_by_nature():
    """tip-in-out-dry (a flat road, so the run is its own counterfactual): the ringing after both steps, the
    damper's ring reduction, no reserve taken without a strategy, the headroom of pedal 0.8, strict JSON."""
    from tractionosc.studies.suppression import compare

    rows = compare("tip-in-out-dry", "active_damping", linearise=False)
    assert len(rows) == 2
    for row in rows:
        json.dumps(row, allow_nan=False)
        assert [r["kind"] for r in row["rings_off"]] == ["tip-in", "tip-out"]
        assert row["ring_peak_to_peak_on"] < row["ring_peak_to_peak_off"]
        assert 0.0 < row["ring_reduction_min"] < 1.0
        assert row["record_nature_off"] == "transient"  # a flat road forces nothing
        assert row["amplitude_forced_off"] == 0.0
        assert row["reserve_peak_share_off"] < 0.01
        assert 0.0 < row["headroom_least_share_off"] < 0.25
        assert row["least_drive_line_damping_off"] > 0.0 and row["least_axle_damping_off"] > 0.0


def test_a_ring_is_counted_from_the_re_grip_that_rang_it():
    """max-accel-slip with active damping: the rear wheels re-grip at about 7 s after 6.5 s of spin; the zone
    around it survives a flat road and its envelope looks like a limit cycle, but it lasts fewer periods after
    the re-grip than a ring of the damped mode (zeta 0.19) — transient, not self-excited."""
    from tractionosc.runs.twin_run import run_one
    from tractionosc.studies.zone_nature import zone_natures

    run = run_one("max-accel-slip", {"active_damping.enabled": True})
    zones = zone_natures("max-accel-slip", run, overrides={"active_damping.enabled": True})
    assert zones and {z["nature"] for z in zones} == {"transient"}
    for z in zones:
        assert z["start_s"] < z["nature_evidence"]["counted_from_s"] < z["end_s"]  # the re-grip, inside the zone


@pytest.mark.parametrize("sid", ["straight-part-pedal", "turn-part-pedal-dry"])
def test_the_inertia_decoupling_cuts_the_forced_response_where_the_drive_has_headroom(sid):
    """Issue 25's part-pedal target (>= 80 % less 3-15 Hz wheel torque, <= 1 % final-speed loss), measured:
    straight-part-pedal 86 / 87 %, turn-part-pedal-dry 86 / 78 % (the outer wheel short of it), -0.0 / -0.1 %;
    active damping alone 57-59 % and 52-60 %."""
    from tractionosc.studies.suppression import compare

    rows = compare(sid, "inertia_decoupling", linearise=False, natures=False)
    damper = compare(sid, "active_damping", linearise=False, natures=False)
    assert min(r["reduction"] for r in rows) > max(r["reduction"] for r in damper)
    assert max(r["reduction"] for r in rows) >= 0.80
    if sid == "straight-part-pedal":
        assert min(r["reduction"] for r in rows) >= 0.80
    assert rows[0]["final_speed_on"] >= 0.99 * rows[0]["final_speed_off"]


def test_the_decoupling_stands_down_where_the_tyre_does_not_hold_the_wheel():
    """tcs-slip, 5 s in, the PI slip controller regulating on snow: with the decoupling in full whatever the slip
    the closed loop's drive-line mode is undamped; the slip gate keeps it damped."""
    from tractionosc.bus.modes import drive_damping, modes
    from tractionosc.bus.twin import BusTwin

    on = {"active_damping.enabled": True, "active_damping.inertia_compensation": True}
    gated = BusTwin.from_scenario("tcs-slip", overrides=on)
    ungated = BusTwin.from_scenario("tcs-slip", overrides={**on, "active_damping.feedforward_slip": 0.5})
    assert drive_damping(modes(ungated, 5.0, closed_loop=True, top=8)) < 0.0
    assert drive_damping(modes(gated, 5.0, closed_loop=True, top=8)) > 0.1


def test_a_step_onto_a_falling_plateau_settles_as_on_a_flat_one():
    """Above the power corner the torque after a tip-in falls with the speed it gives: the final value is a line,
    so a ring on a falling plateau settles when the same ring on a flat one does."""
    t = np.arange(0, 6, 1 / FS)
    pedal = np.where(t < 2.0, 0.2, 0.8)
    ring = second_order_step(t, 2.0, 1000.0, 4000.0, 0.3, 7.0)
    drift = np.where(t >= 2.0, -900.0 * (t - 2.0), 0.0)  # -900 N*m/s: 9 % of the step in 0.4 s
    flat = sn.ringing(_dataset(t, ring, pedal), torque_steps(_dataset(t, ring, pedal), [2]), 2, (3.0, 15.0))[0]
    falling = sn.ringing(_dataset(t, ring + drift, pedal), torque_steps(_dataset(t, ring, pedal), [2]), 2,
                         (3.0, 15.0))[0]
    assert falling["settling_s"] == pytest.approx(flat["settling_s"], abs=2 / FS)
    # the line is fitted to the low-passed torque, which the step's own kink reaches into: 5 % of the step here
    assert falling["overshoot"] == pytest.approx(flat["overshoot"], abs=0.06)


def test_the_combined_strategy_damps_the_tip_in_and_tip_out():
    """Issue 25's transient target on tip-in-out-dry (>= 85 % less 3-15 Hz peak-to-peak after the step, settling
    to 10 % in <= 0.3 s), measured 90 / 92 %, 0.22 / 0.22 s; the damper alone 68 / 73 %."""
    from tractionosc.studies.suppression import compare

    (row, _) = compare("tip-in-out-dry", "combined", linearise=False)
    for off, on in zip(row["rings_off"], row["rings_on"]):
        assert on["kind"] == off["kind"] and off["kind"] in ("tip-in", "tip-out")
        assert on["peak_to_peak_Nm"] <= 0.15 * off["peak_to_peak_Nm"]
        assert on["settling_s"] is not None and on["settling_s"] <= 0.3
    assert row["time_to_30_on"] < row["time_to_30_off"] + 0.25  # the filter's cost in response
