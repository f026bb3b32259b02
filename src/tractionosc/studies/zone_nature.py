"""The nature of the twin's oscillation zones (SPEC §7, issue 24 item 3): the signal's verdict, and what only a
model knows.

For every §6.2 zone of a run (:func:`.metrics.oscillation_metric`) three pieces of evidence:

* ``signal`` — :func:`tractionosc.signals.nature.classify` on the wheel torque over the zone, at the zone's
  frequency (zero crossings of the metric's band-passed torque, :func:`crossing_frequency`): what a recording
  would say;
* ``closed_loop_damping`` — the least damping ratio of the drive-line modes of the closed loop (plant and
  control unit, :func:`.modes.modes` with ``closed_loop=True``) at the zone's middle, the vehicle's state
  frozen there: ζ ≤ 0 is a mode that has lost its damping, the linear mark of self-excitation;
* ``smooth_road_ratio`` — the same run on a flat road (the scenario with ``road_profile = "flat"``, all else
  equal): the zone's band amplitude there over its amplitude on the scenario's road. A forced response goes
  with its excitation; a self-excited oscillation needs none.

The verdict: ``self-excited`` when a drive-line mode is undamped at the zone (ζ ≤ 0), or when the
oscillation survives the smooth road (ratio ≥ :data:`SURVIVES`), the signal says self-excited and it lasts
longer than a ring of the damped mode could (:data:`RING_PERIODS` / ζ periods: a ring falls by e every
1/(2πζ) periods, so from its peak to the zone's level in about 0.4/ζ; the periods are counted from the last torque
step inside the zone, :mod:`.torque_steps`, a re-grip or a pedal ramp's end) — a limit cycle of a mode that is
damped in the small, hard excitation; ``transient`` when it survives the smooth road but is no longer than that (the
manoeuvre's own step, e.g. the torque reversal of a regenerative brake, rings the damped drive line), or when
the signal decays; else ``forced`` (it goes with the road). The evidence holds every number.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from ..signals.nature import classify
from ..bus.layout import WHEELS
from ..runs.metrics import band_pass
from ..bus.modes import drive_damping, modes
from ..bus.scenario import load_scenario

#: Share of the zone's amplitude that must remain on a smooth road for the oscillation to count as its own.
SURVIVES = 0.5
#: A zone longer than this many periods over ζ is no ring of a mode of damping ratio ζ (module docstring).
RING_PERIODS = 1.2


def _band_amplitude(x: np.ndarray, t: np.ndarray, start: float, end: float) -> float:
    """√2 × the RMS of the band-passed torque ``x`` over [start, end] (a sinusoid's amplitude, N·m)."""
    sel = (t >= start) & (t <= end)
    return float(math.sqrt(2.0 * np.mean(x[sel] ** 2))) if sel.any() else math.nan


def crossing_frequency(x: np.ndarray, t: np.ndarray, band, start: float, end: float) -> float:
    """Zero crossings of the band-passed torque ``x`` over the zone, as a frequency (Hz); the band's centre when
    they give none inside it. (The §6.2 frequency claim takes the periodogram peak instead,
    :func:`.paper.zone_frequency`: on broadband content crossings drift to the band's centre — here they only
    set the analysis band of the envelope, which is a third of an octave wide.)"""
    seg = x[(t >= start) & (t <= end)]
    crossings = np.count_nonzero(np.diff(np.signbit(seg)))
    f = crossings / (2.0 * (end - start)) if end > start else math.nan
    return f if band[0] / 2 <= f <= band[1] * 2 else math.sqrt(band[0] * band[1])


def _band_passed(ds, band) -> tuple[np.ndarray, np.ndarray, float]:
    """``(t, wheel torque band-passed with the metric's filter (time × wheel), fs)`` of a run."""
    t = ds["time"].values
    fs = 1.0 / float(np.median(np.diff(t)))
    return t, band_pass(ds["wheel_torque"].values, band, fs), fs


def verdict(signal_nature: str, damping: float | None, ratio: float, periods: float = math.inf) -> str:
    """The twin's verdict from the evidence (module docstring); ``periods`` is the zone's length in periods."""
    if damping is not None and damping <= 0.0:
        return "self-excited"
    if ratio >= SURVIVES:
        ring = RING_PERIODS / damping if damping else math.inf
        return "self-excited" if signal_nature == "self-excited" and periods > ring else "transient"
    if signal_nature == "transient":
        return "transient"
    return "forced"


def interval_nature(ds, smooth_ds, band, w: int, start: float, end: float, damping: float | None,
                    *, bands=None, steps=None) -> dict:
    """The verdict on wheel ``w``'s torque over ``[start, end]`` of run ``ds`` (module docstring): the signal's
    nature at the interval's crossing frequency, ``damping`` (the least closed-loop drive-line damping ratio
    there, found by the caller), and the same interval of ``smooth_ds``, the run on a flat road. ``bands`` are
    the two runs' band-passed torques ``(t, x, fs, t_flat, x_flat)`` when the caller has them; ``steps`` the
    run's torque steps (:func:`.torque_steps.torque_steps`, found here when not given): a ring is counted from
    the last step that ended inside the interval (a re-grip rings the drive line for as long as a ring lasts
    after it, however long the slip before it). Returns ``{frequency_hz, nature, nature_evidence}``."""
    if bands is None:
        t, rough_x, fs = _band_passed(ds, band)
        t_flat, flat_x, _ = _band_passed(smooth_ds, band)
    else:
        t, rough_x, fs, t_flat, flat_x = bands
    f = crossing_frequency(rough_x[:, w], t, band, start, end)
    a = int(np.searchsorted(t, start))
    b = int(np.searchsorted(t, end, side="right"))
    signal = classify(ds["wheel_torque"].values[:, w], fs, f, start=a, end=max(b, a + 1))
    rough = _band_amplitude(rough_x[:, w], t, start, end)
    flat_amp = _band_amplitude(flat_x[:, w], t_flat, start, end)
    ratio = flat_amp / rough if rough > 0 else math.nan
    evidence = {"signal": signal.nature, "signal_evidence": signal.evidence, "closed_loop_damping": damping,
                "rough_road_amplitude_Nm": rough, "smooth_road_amplitude_Nm": flat_amp, "smooth_road_ratio": ratio,
                "rule": "self-excited if a drive-line mode is undamped (zeta <= 0), or the signal's limit "
                        f"cycle keeps >= {SURVIVES:g} of its amplitude on a flat road and outlasts a ring "
                        f"({RING_PERIODS:g}/zeta periods); transient if it keeps its amplitude but is no longer, "
                        "or the signal decays; else forced"}
    if steps is None:
        from .torque_steps import torque_steps

        steps = torque_steps(ds, [w])
    since = max([start] + [s.end for s in steps if s.wheel in (None, w) and start < s.end < end])
    periods = (end - since) * f
    evidence["periods"] = periods
    evidence["counted_from_s"] = since
    return {"frequency_hz": f, "nature": verdict(signal.nature, damping, ratio, periods), "nature_evidence": evidence}


def zone_natures(sid, run, *, overrides=None, preset: str | None = None, params_file=None, smooth=None) -> list[dict]:
    """Rows ``{wheel, start_s, end_s, frequency_hz, nature, nature_evidence}`` for the zones of ``run`` (a
    :class:`.runs.Run` of scenario ``sid`` — an id or a file — with ``overrides``, ``preset`` and
    ``params_file``); ``smooth`` is the same run on a flat road (anything with its dataset as ``ds``), made here
    when not given."""
    from ..runs.twin_run import run_one

    if not run.metric.zones:
        return []
    if smooth is None:
        smooth = run_one(dataclasses.replace(load_scenario(sid), road_profile="flat"), overrides, preset=preset,
                         params_file=params_file)
    band = run.metric.band
    bands = (*_band_passed(run.ds, band), *_band_passed(smooth.ds, band)[:2])
    from .torque_steps import torque_steps

    steps = torque_steps(run.ds, sorted(set(run.twin.layout.motor_wheels)))
    rows = []
    for z in run.metric.zones:
        damping = drive_damping(modes(run.twin, 0.5 * (z.start + z.end), closed_loop=True))
        found = interval_nature(run.ds, smooth.ds, band, WHEELS.index(z.wheel), z.start, z.end, damping,
                                bands=bands, steps=steps)
        rows.append({"wheel": z.wheel, "start_s": z.start, "end_s": z.end, **found})
    return rows
