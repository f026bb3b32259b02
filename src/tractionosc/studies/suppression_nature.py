"""What a suppression strategy removes, judged by the nature of the oscillation (issue 25, item 3).

A strategy can remove a self-excited oscillation, shorten the ringing after a torque step, and cut part of the
road's forced response within the torque it may take from the driver; it cannot be judged on one number. This
module measures each of these on one run of a comparison (:func:`.suppression.comparison`), per driven wheel:

* **by nature** (:func:`nature_split`): the §6.2 zones of the run, each with its nature
  (:func:`.zone_nature.zone_natures`: self-excited, forced or transient), and per nature the band amplitude over
  that nature's zones — √2 × the RMS of the metric's band-passed wheel torque over their union (N·m, 0 without
  such a zone) — with their count and length; ``outside`` is the same over the time in no zone. The whole record
  after the first second also gets a verdict (:func:`record_nature`), by the same rule as a zone: most runs
  oscillate below the zone threshold, and the verdict says what that content is.
* **damping along the run** (:func:`least_damping`): the least damping ratio of the closed loop's drive-line and
  axle modes (:func:`.modes.damping_along`, plant and control unit linearised at the run's state) at
  ``points`` times spread over the run.
* **ringing after torque steps** (:func:`.torque_steps.torque_steps`, :func:`ringing`): after each step (a pedal
  ramp's end, a re-grip), over :data:`RING_WINDOW` s (cut at the next step and the run's end): the
  peak-to-peak of the 3–15 Hz band-passed wheel torque (the band of :data:`.suppression.BAND`, zero-phase as
  everywhere); the final value, a line fitted to the window's second half of the torque low-passed at
  :data:`FINAL_CUTOFF` (above the motor's power corner the
  torque after a tip-in falls with the speed it gives); the step ``ΔT`` (that line at the middle of the second
  half against the mean over :data:`BEFORE` s before the ramp began); the overshoot beyond the final value in the
  step's direction, as a share of ``|ΔT|``; and the settling time, from the ramp's end until the wheel torque
  stays within :data:`SETTLE_SHARE` × ``|ΔT|`` of the final value (the control engineer's 10 % settling time; None when it
  does not settle inside the window — on a rough road the forced response can keep it outside). The band-passed
  measure holds the step's own spectrum as well as the drive line's ringing: a strategy lowers that part only by
  shaping the step (a slower torque rise), which the settling time and the acceleration show.
* **torque reserve** (:func:`torque_reserve`): how far the delivered air-gap torque stays below the driver's
  motoring demand ``pedal · T_max(ω_m)`` (:func:`..bus.drive.traction_limit`, the powertrain's own rule),
  low-passed below the drive line's modes (:data:`RESERVE_CUTOFF`), while the pedal is pressed, counted from
  :data:`RESERVE_AFTER_RAMP` s after the start and after each pedal ramp (the current loop's lag behind a moving
  pedal is no reserve): mean and peak (N·m at the rotor) and the peak as a share of the motor's peak torque. Run off and on, the difference is what the
  strategy takes (a traction controller's cut is counted too: it is torque the driver asked for and did not get).
  Beside it the **headroom**, ``T_max(ω_m) − T_m`` over the same time, as a share of the peak torque (its
  least and its median): what is left for a correction's positive half before the envelope clips it — the
  part-pedal scenarios are there for it (pedal 0.65 leaves 35 % of the envelope).
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np

from ..bus.layout import WHEELS
from .torque_steps import Step, ramps

NATURES = ("self-excited", "forced", "transient")
#: Seconds after a step over which its ringing is measured, and before its ramp over which the torque before it is.
RING_WINDOW, BEFORE = 1.0, 0.3
#: The final value's line is fitted to the torque low-passed at this cut-off (Hz), below the drive line's modes.
FINAL_CUTOFF = 2.0
#: The settling band, as a share of the step.
SETTLE_SHARE = 0.1
#: The reserve's low-pass cut-off (Hz), below the drive line's modes.
RESERVE_CUTOFF = 1.5
#: Seconds after a pedal ramp (and after the start) that the reserve leaves out: the current loop's lag behind the
#: pedal, smeared by the low-pass (its memory is about 1/RESERVE_CUTOFF).
RESERVE_AFTER_RAMP = 1.0
#: How many times along a run the closed loop is linearised.
DAMPING_POINTS = 6


def _fs(t: np.ndarray) -> float:
    return 1.0 / float(np.median(np.diff(t)))


def _amplitude(x: np.ndarray) -> float:
    return float(math.sqrt(2.0 * np.mean(x**2))) if x.size else 0.0


def nature_split(zones: list[dict], x: np.ndarray, t: np.ndarray, w: int, settle: float) -> dict[str, Any]:
    """Per nature, over wheel ``w``'s zones of that nature (``zones``: rows of :func:`.zone_nature.zone_natures`),
    the band amplitude of ``x`` (the band-passed torque, time × wheel), the zones' count and total length;
    ``outside`` the amplitude after ``settle`` s in no zone."""
    out: dict[str, Any] = {}
    in_any = np.zeros(t.size, bool)
    for nature in NATURES:
        mask = np.zeros(t.size, bool)
        mine = [z for z in zones if z["wheel"] == WHEELS[w] and z["nature"] == nature]
        for z in mine:
            mask |= (t >= z["start_s"]) & (t <= z["end_s"])
        in_any |= mask
        key = nature.replace("-", "_")
        out[f"amplitude_{key}"] = _amplitude(x[mask, w])
        out[f"zones_{key}"] = len(mine)
        out[f"zone_seconds_{key}"] = float(sum(z["end_s"] - z["start_s"] for z in mine))
    out["amplitude_outside_zones"] = _amplitude(x[~in_any & (t >= t[0] + settle), w])
    return out


def record_nature(ds, smooth_ds, band, w: int, settle: float, damping: float | None, steps=None) -> dict[str, Any]:
    """The verdict on wheel ``w``'s whole record after ``settle`` s (:func:`.zone_nature.interval_nature`; ``steps``
    the run's torque steps when the caller has them)."""
    from .zone_nature import interval_nature

    t = ds["time"].values
    return interval_nature(ds, smooth_ds, band, w, float(t[0] + settle), float(t[-1]), damping, steps=steps)


def least_damping(twin, t_final: float, points: int = DAMPING_POINTS) -> dict[str, Any]:
    """The least drive-line and axle damping ratios of the closed loop over ``points`` times from 0.5 s to the
    run's end (:func:`.modes.damping_along`), each with when and at what frequency."""
    from ..bus.modes import damping_along

    times = np.linspace(min(0.5, t_final), t_final, max(1, points)) if t_final > 0 else [0.0]
    rows = damping_along(twin, times, end=t_final)
    out: dict[str, Any] = {}
    for kind in ("drive_line", "axle"):
        found = [(r[kind]["damping_ratio"], r[kind]["frequency_hz"], r["t"]) for r in rows if r[kind] is not None]
        zeta, freq, at = min(found) if found else (None, None, None)
        out[f"least_{kind}_damping"], out[f"least_{kind}_frequency"], out[f"least_{kind}_at"] = zeta, freq, at
    return out


def ringing(ds, steps: list[Step], w: int, band) -> list[dict[str, Any]]:
    """The ringing of wheel ``w``'s torque after each of ``steps`` that concerns it (module docstring)."""
    from scipy.signal import butter, sosfiltfilt

    from ..runs.metrics import band_pass

    t = ds["time"].values
    fs = _fs(t)
    torque = ds["wheel_torque"].values[:, w]
    x = band_pass(torque, band, fs)
    slow = sosfiltfilt(butter(2, FINAL_CUTOFF, fs=fs, output="sos"), torque) if t.size > 15 else torque
    rows = []
    mine = [s for s in steps if s.wheel in (None, w)]
    for k, step in enumerate(mine):
        stop = min(step.end + RING_WINDOW, float(t[-1]))
        if k + 1 < len(mine):
            stop = min(stop, mine[k + 1].start)
        window = (t >= step.end) & (t <= stop)
        before = (t >= step.start - BEFORE) & (t < step.start)
        if stop - step.end < 0.25 * RING_WINDOW or not before.any():
            continue
        late = window & (t >= step.end + 0.5 * (stop - step.end))
        # the value the torque settles to is a line, not a constant: above the power corner the motor's torque
        # falls as the bus gathers speed (7 % in 0.4 s after the tip-in), as much as the 10 % band of the step
        # (fitted to the torque low-passed below the drive line's modes, or a ring still alive biases it)
        slope, level = np.polyfit(t[late] - step.end, slow[late], 1) if late.sum() > 2 else (0.0, slow[late].mean())
        tw = t[window]
        final = level + slope * (tw - step.end)
        initial = float(torque[before].mean())
        delta = float(level + slope * 0.5 * (stop - step.end)) - initial
        sign = 1.0 if delta >= 0 else -1.0
        overshoot = max(0.0, float((sign * (torque[window] - final)).max())) / abs(delta) if delta else math.nan
        outside = np.flatnonzero(np.abs(torque[window] - final) > SETTLE_SHARE * abs(delta))
        if not outside.size:
            settling = 0.0
        elif outside[-1] + 1 < tw.size and tw[-1] - tw[outside[-1]] >= 0.2 * (stop - step.end):
            settling = float(tw[outside[-1] + 1] - step.end)
        else:
            settling = None  # still outside the band near the window's end
        rows.append({"kind": step.kind, "t": step.end, "step_Nm": delta, "peak_to_peak_Nm": float(np.ptp(x[window])),
                     "overshoot": overshoot, "settling_s": settling})
    return rows


def torque_reserve(twin, ds, j: int) -> dict[str, float]:
    """Mean and peak of motor ``j``'s torque reserve (module docstring), N·m at the rotor, and the peak's share
    of the motor's peak torque."""
    from scipy.signal import butter, sosfiltfilt

    from ..bus import drive
    from ..bus.layout import M, motor_row

    p = twin.p
    m = motor_row(p, j)
    t = ds["time"].values
    pedal = ds["pedal"].values
    omega = ds["rotor_speed"].values[:, j]
    delivered = ds["motor_torque"].values[:, j]
    limit = drive.traction_limits(p, m, np.ascontiguousarray(omega, dtype=float))
    gap = pedal * limit - np.where(delivered * omega >= 0.0, delivered, 0.0)
    fs = _fs(t)
    pressed = (pedal > 0.0) & (t >= t[0] + RESERVE_AFTER_RAMP)
    for start, end, _ in ramps(pedal, t):
        pressed &= ~((t >= start) & (t <= end + RESERVE_AFTER_RAMP))
    # the lag behind a moving pedal is zeroed before the low-pass, which would carry a tip-in's gap a second on
    gap = np.where(pressed, gap, 0.0)
    smooth = sosfiltfilt(butter(2, RESERVE_CUTOFF, fs=fs, output="sos"), gap) if t.size > 15 else gap
    reserve = np.maximum(smooth[pressed], 0.0)
    if not reserve.size:
        return {"reserve_mean": 0.0, "reserve_peak": 0.0, "reserve_peak_share": 0.0, "headroom_least_share": None,
                "headroom_median_share": None}
    peak, t_peak = float(reserve.max()), float(p[m + M.T_PEAK])
    headroom = (limit - delivered)[pressed] / t_peak
    return {"reserve_mean": float(reserve.mean()), "reserve_peak": peak, "reserve_peak_share": peak / t_peak,
            "headroom_least_share": float(headroom.min()), "headroom_median_share": float(np.median(headroom))}


def flat_scenario(sid):
    """Scenario ``sid`` (an id or a file) on a flat road, all else equal: the counterfactual of a zone's nature."""
    from ..bus.scenario import load_scenario

    return dataclasses.replace(load_scenario(sid), road_profile="flat")
