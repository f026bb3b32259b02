"""Suppression strategies measured (issue 11, SPEC §8): each scenario run with a strategy off and on.

A *strategy* is a set of parameter overrides that switches it off and on (``STRATEGIES``):

* ``active_damping`` — off: as shipped; on: ``active_damping.enabled = true``;
* ``regen_limiter`` — off: as shipped; on: ``regen_limiter.enabled = true``;
* ``inertia_decoupling`` — off: as shipped; on: active damping with its rotor-inertia decoupling
  (``active_damping.inertia_compensation = true``, issue 25): the damper and the rotor following the wheel;
* ``drivability_filter`` — off: as shipped; on: the accelerator pedal shaped by a critically damped
  second-order filter (``drivability_filter.enabled = true``);
* ``combined`` — the damper, the inertia decoupling and the drivability filter together;
* ``traction_control`` — the slip controller against the paper-era controller it replaces: off:
  ``traction_control.method = "threshold"`` (the static cut above the slip threshold), on: ``"pi"``; both with
  the traction control as the scenario has it (only ``tcs-slip`` and the scenarios the preset's ``enabled`` reaches).

Per scenario, strategy and driven wheel (:func:`compare`), from the off and on runs:

* ``band_amplitude`` — √2 σ of the wheel torque band-passed to 3–15 Hz (4th-order Butterworth, zero phase,
  :func:`.metrics.band_pass`) after the first second: the amplitude of a sinusoid of that power (N·m);
  ``reduction = 1 − on/off``; ``slow_amplitude`` the same in 0.3–15 Hz after 2 s (the traction control's
  limit cycle is at ~1 Hz);
* ``zones`` — the §6.2 zones of the wheel (:func:`.metrics.oscillation_metric`; the band from the modal table
  of the *off* run at t = 0, the same band for both runs);
* costs: ``final_speed`` (km/h), ``time_to_30`` (s from the start to 30 km/h, acceleration), ``stopping_distance``
  (m from the first brake-pedal sample to the end of the run) and ``mean_deceleration`` (m/s² over the same span:
  braking; None where the bus did not come to rest), ``battery_energy`` (kJ: the air-gap power of every motor
  integrated, motor and inverter losses not modelled; negative: recovered), ``peak_motor_torque`` (N·m at the
  rotor) and ``peak_torque_rate`` (N·m/s, the largest |dT/dt| of the motor's air-gap torque over the samples);
* linearised (:func:`linearised`): the smallest damping ratio of the drive-line modes off and on, and the gain
  margin of the strategy's controller, at 5 s into the run (``linearised_at``);
* ``max_sideslip`` (degrees) off and on: a bus that spun (above ~15°) stops sooner by scrubbing sideways, so a
  shorter stop there is no gain;
* regeneration limiter only: ``first_confirmation`` (s, the limiter's detector's first zone) and
  ``regen_zones_after_off`` / ``_on`` (oscillation zones of the motor's regenerative torque at the wheel after
  it, :func:`regen_zones_after`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Callable, Iterable, Mapping

import numpy as np

from ..errors import UserInputError
from ..bus.layout import WHEELS

#: strategy → (overrides that switch it off, overrides that switch it on)
STRATEGIES: dict[str, tuple[dict[str, Any], dict[str, Any]]] = {
    "active_damping": ({}, {"active_damping.enabled": True}),
    "regen_limiter": ({}, {"regen_limiter.enabled": True}),
    "traction_control": ({"traction_control.method": "threshold"}, {"traction_control.method": "pi"}),
    "inertia_decoupling": ({}, {"active_damping.enabled": True, "active_damping.inertia_compensation": True}),
    "drivability_filter": ({}, {"drivability_filter.enabled": True}),
    "combined": ({}, {"active_damping.enabled": True, "active_damping.inertia_compensation": True,
                      "drivability_filter.enabled": True}),
}
BAND = (3.0, 15.0)
SLOW_BAND = (0.3, 15.0)
SETTLE = 1.0
SLOW_SETTLE = 2.0
#: A regenerative-torque zone is an oscillation of at least this amplitude at the wheel (the §6.2 threshold).
REGEN_ZONE_AMPLITUDE = 300.0
#: The linearised comparison's operating point (s into the run; half of a shorter run).
LINEARISE_AT = 5.0



def band_amplitude(ds, band: tuple[float, float], after: float) -> np.ndarray:
    """√2 σ of each wheel's torque in ``band`` after ``after`` s (N·m, one per wheel)."""
    from ..runs.metrics import band_pass

    t = ds["time"].values
    fs = 1.0 / float(np.median(np.diff(t)))
    x = band_pass(ds["wheel_torque"].values, band, fs)
    keep = t >= t[0] + after
    return math.sqrt(2.0) * x[keep].std(axis=0)


def _time_to(ds, speed: float) -> float | None:
    """When the bus first reaches ``speed`` from below (s), or None (it starts above, or never gets there)."""
    vx = ds["vx"].values
    above = np.flatnonzero(vx >= speed)
    return float(ds["time"].values[above[0]]) if above.size and vx[0] < speed else None


def braking(ds) -> dict[str, float | None]:
    """Stopping distance (m) and mean deceleration (m/s²) from the first brake-pedal sample to rest, or None."""
    pedal = ds["brake_pedal"].values
    on = np.flatnonzero(pedal > 0.0)
    if not on.size or ds.attrs.get("terminated_by") != "standstill":
        return {"stopping_distance": None, "mean_deceleration": None}
    k = int(on[0])
    t, dist, vx = ds["time"].values, ds["dist"].values if "dist" in ds else None, ds["vx"].values
    if dist is None:
        dist = np.concatenate([[0.0], np.cumsum(0.5 * (vx[1:] + vx[:-1]) * np.diff(t))])
    span = float(t[-1] - t[k])
    return {"stopping_distance": float(dist[-1] - dist[k]),
            "mean_deceleration": float((vx[k] - vx[-1]) / span) if span > 0 else None}


def motor_costs(ds, j: int) -> dict[str, float]:
    """Peak air-gap torque (N·m) and torque rate (N·m/s) of motor ``j``."""
    t = ds["time"].values
    torque = ds["motor_torque"].values[:, j]
    rate = np.abs(np.diff(torque)) / np.diff(t) if t.size > 1 else np.zeros(1)
    return {"peak_motor_torque": float(np.abs(torque).max()), "peak_torque_rate": float(rate.max())}


def battery_energy_kj(ds) -> float:
    """∫ Σ T_m ω_m dt over the run (kJ; air-gap power, losses not modelled)."""
    power = (ds["motor_torque"].values * ds["rotor_speed"].values).sum(axis=1)
    return float(np.trapezoid(power, ds["time"].values) / 1e3)


def first_limiter_zone(ds, j: int) -> float | None:
    """When the regeneration limiter's detector first confirmed a zone on motor ``j`` (s), or None."""
    if "regen_limit_zone" not in ds:
        return None
    flag = np.flatnonzero(ds["regen_limit_zone"].values[:, j] > 0.5)
    return float(ds["time"].values[flag[0]]) if flag.size else None


def regen_zones_after(ds, settings, j: int, after: float, *, window: float = 1.0,
                      min_duration: float = 0.5) -> int:
    """Oscillation zones of motor ``j``'s regenerative torque at the wheel after ``after`` s: the §6.2 metric's
    zone rule (:func:`.metrics.oscillation_metric`: 1-s RMS of the band-passed torque above
    :data:`REGEN_ZONE_AMPLITUDE` for at least 0.5 s) on the motor's torque while the brake pedal is pressed
    (regeneration asked; a locked wheel's rotor creeps either way, so the sign of its speed does not say), in the
    limiter's band; a zone counts when it is still open one window (1 s: the RMS's memory) after ``after``."""
    from scipy.ndimage import uniform_filter1d

    from ..runs.metrics import band_pass

    t = ds["time"].values
    fs = 1.0 / float(np.median(np.diff(t)))
    braking = ds["brake_pedal"].values > 0.0
    torque = np.where(braking, ds["motor_torque_at_wheel"].values[:, j], 0.0)
    x = band_pass(torque, (settings.band_low, min(settings.band_high, 0.45 * fs)), fs)
    rms = np.sqrt(np.maximum(uniform_filter1d(x**2, max(3, int(round(window * fs))), mode="nearest"), 0.0))
    above = (rms > REGEN_ZONE_AMPLITUDE) & braking & (t >= after + window)
    edges = np.flatnonzero(np.diff(np.r_[0, above.astype(int), 0]))
    return sum(1 for a, b in zip(edges[::2], edges[1::2]) if t[b - 1] - t[a] >= min_duration)


def max_sideslip_deg(ds) -> float:
    """The largest |sideslip| of the run (degrees): above ~15° the bus spun, and its stop is no comparison."""
    return float(np.degrees(np.abs(ds["sideslip"].values).max()))


@dataclass(frozen=True)
class Run:
    """One run of a comparison: the twin, its dataset."""

    twin: Any
    ds: Any


def _run(sid: str, overrides: Mapping[str, Any], params_file: str | None, t_end: float | None) -> Run:
    from ..bus.twin import BusTwin

    twin = BusTwin.from_scenario(sid, overrides=dict(overrides), params_file=params_file, t_end=t_end)
    return Run(twin, twin.run())


def check_strategies(names: Iterable[str]) -> list[str]:
    """``names`` if each is a strategy, else a clear error."""
    names = list(names)
    for n in names:
        if n not in STRATEGIES:
            raise UserInputError(f"unknown strategy {n!r}", field="--strategy", allowed=", ".join(STRATEGIES))
    return names


def compare(sid: str, strategy: str, *, overrides: Mapping[str, Any] | None = None, params_file: str | None = None,
            t_end: float | None = None, baseline: Run | None = None, linearise: bool = True,
            natures: bool = True) -> list[dict[str, Any]]:
    """The rows of ``strategy`` in scenario ``sid`` (one per driven wheel); ``overrides`` (``--set``) apply to both
    runs, the strategy's own on top; ``baseline`` reuses an off run made with the same overrides; ``linearise``
    adds the linearised loop's figures (:func:`linearised`), ``natures`` the figures by nature
    (:func:`by_nature`)."""
    return comparison(sid, strategy, overrides=overrides, params_file=params_file, t_end=t_end, baseline=baseline,
                      linearise=linearise, natures=natures)[0]


def comparison(sid: str, strategy: str, *, overrides: Mapping[str, Any] | None = None,
               params_file: str | None = None, t_end: float | None = None, baseline: Run | None = None,
               linearise: bool = True, natures: bool = False) -> tuple[list[dict[str, Any]], Run, Run]:
    """:func:`compare`'s rows and its two runs ``(rows, off, on)`` (the report draws them)."""
    from ..runs.metrics import drive_band, oscillation_metric
    from ..bus.modes import modes

    check_strategies([strategy])
    off_set, on_set = STRATEGIES[strategy]
    user = dict(overrides or {})
    off = baseline if baseline is not None and not off_set else _run(sid, {**user, **off_set}, params_file, t_end)
    on = _run(sid, {**user, **on_set}, params_file, t_end)
    band = drive_band(modes(off.twin, 0.0, closed_loop=True, sampled=False), off.twin.p)
    metric = {k: oscillation_metric(r.ds, band) for k, r in (("off", off), ("on", on))}
    amp = {k: band_amplitude(r.ds, BAND, SETTLE) for k, r in (("off", off), ("on", on))}
    slow = {k: band_amplitude(r.ds, SLOW_BAND, SLOW_SETTLE) for k, r in (("off", off), ("on", on))}
    costs = {}
    for k, r in (("off", off), ("on", on)):
        costs[k] = {"final_speed": float(r.ds["vx"].values[-1] * 3.6), "time_to_30": _time_to(r.ds, 30 / 3.6),
                    "battery_energy": battery_energy_kj(r.ds), **braking(r.ds)}
    linear = linearised(off, on, strategy) if linearise else {}
    nature = {k: by_nature(sid, r, metric[k], {**user, **sets}, params_file, t_end)
              for k, r, sets in (("off", off, off_set), ("on", on, on_set))} if natures else {}
    from ..fatigue.api import run_damage

    damage = {k: run_damage(r.ds, dict(r.twin.params.values.fatigue)) for k, r in (("off", off), ("on", on))}
    lay = off.twin.layout
    rows = []
    for j, w in enumerate(lay.motor_wheels):
        wheel = WHEELS[w]
        row: dict[str, Any] = {"scenario": sid, "strategy": strategy, "wheel": wheel, "motor": lay.motors[j]}
        row["band_amplitude_off"], row["band_amplitude_on"] = float(amp["off"][w]), float(amp["on"][w])
        row["reduction"] = 1.0 - row["band_amplitude_on"] / row["band_amplitude_off"] if row["band_amplitude_off"] > 0 else 0.0
        row["slow_amplitude_off"], row["slow_amplitude_on"] = float(slow["off"][w]), float(slow["on"][w])
        for k in ("off", "on"):
            row[f"zones_{k}"] = sum(1 for z in metric[k].zones if z.wheel == wheel)
        for key in ("final_speed", "time_to_30", "stopping_distance", "mean_deceleration", "battery_energy"):
            row[f"{key}_off"], row[f"{key}_on"] = costs["off"][key], costs["on"][key]
        for k, r in (("off", off), ("on", on)):
            for key, value in motor_costs(r.ds, j).items():
                row[f"{key}_{k}"] = value
        row["max_sideslip_off"], row["max_sideslip_on"] = max_sideslip_deg(off.ds), max_sideslip_deg(on.ds)
        for component in damage["off"].get(wheel, {}):
            d_off, d_on = damage["off"][wheel][component], damage["on"].get(wheel, {}).get(component, math.nan)
            finite = math.isfinite(d_off) and math.isfinite(d_on)
            row[f"damage_per_km_{component}_off"] = d_off if math.isfinite(d_off) else None
            row[f"damage_per_km_{component}_on"] = d_on if math.isfinite(d_on) else None
            # the life gained: damage off / on (> 1: the strategy lengthens the component's life)
            row[f"life_factor_{component}"] = d_off / d_on if finite and d_on > 0 else None
        if strategy == "regen_limiter":
            first = row["first_confirmation"] = first_limiter_zone(on.ds, j)
            settings = on.twin.params.values.regen_limiter
            for k, r in (("off", off), ("on", on)):
                row[f"regen_zones_after_{k}"] = regen_zones_after(r.ds, settings, j, first) if first is not None else 0
        row.update(linear)
        for k in nature:
            row.update({f"{key}_{k}": value for key, value in nature[k]["run"].items()})
            row.update({f"{key}_{k}": value for key, value in nature[k]["wheels"][w].items()})
            row.update({f"{key}_{k}": value for key, value in nature[k]["motors"][j].items()})
        if nature:
            row.update(ringing_summary(row))
        rows.append(row)
    return rows, off, on


def by_nature(sid: str, run: Run, metric, overrides: Mapping[str, Any], params_file: str | None,
              t_end: float | None) -> dict[str, Any]:
    """One run's figures by nature (:mod:`.suppression_nature`): ``run`` (the least damping along it),
    ``wheels`` (per driven wheel: the amplitude split by the nature of its zones, the record's verdict, the
    ringing after each torque step) and ``motors`` (each motor's torque reserve)."""
    from ..runs.metrics import band_pass
    from ..runs.twin_run import Run as TwinRun
    from . import suppression_nature as sn
    from .torque_steps import torque_steps
    from .zone_nature import zone_natures

    ds = run.ds
    flat = run.twin.scenario.road_profile == "flat"
    smooth = run if flat else _run(sn.flat_scenario(sid), overrides, params_file, t_end)
    zones = zone_natures(sid, TwinRun(run.twin, ds, metric, []), smooth=smooth)
    damping = sn.least_damping(run.twin, float(ds.attrs["t_final"]))
    t = ds["time"].values
    x = band_pass(ds["wheel_torque"].values, metric.band, 1.0 / float(np.median(np.diff(t))))
    driven = sorted(set(run.twin.layout.motor_wheels))
    steps = torque_steps(ds, driven)
    wheels = {}
    for w in driven:
        record = sn.record_nature(ds, smooth.ds, metric.band, w, SETTLE, damping["least_drive_line_damping"],
                                  steps=steps)
        wheels[w] = {**sn.nature_split(zones, x, t, w, SETTLE), "record_nature": record["nature"],
                     "record_frequency": record["frequency_hz"], "rings": sn.ringing(ds, steps, w, BAND)}
    motors = {j: sn.torque_reserve(run.twin, ds, j) for j in range(len(run.twin.layout.motor_wheels))}
    return {"run": damping, "wheels": wheels, "motors": motors}


def ringing_summary(row: dict[str, Any]) -> dict[str, Any]:
    """The largest ringing of a row's steps off and on (peak-to-peak, settling time) and, step by step in
    order, the share of the peak-to-peak the strategy removes (the off and on runs have the same driver's
    steps; a re-grip is matched with the nearest of its kind)."""
    out: dict[str, Any] = {}
    for k in ("off", "on"):
        rings = row.get(f"rings_{k}") or []
        out[f"ring_peak_to_peak_{k}"] = max((r["peak_to_peak_Nm"] for r in rings), default=None)
        settled = [r["settling_s"] for r in rings]
        out[f"ring_settling_{k}"] = (None if any(s is None for s in settled) else max(settled, default=None))
    reductions = []
    for r in row.get("rings_off") or []:
        same = [q for q in row.get("rings_on") or [] if q["kind"] == r["kind"]]
        if same and r["peak_to_peak_Nm"] > 0:
            q = min(same, key=lambda q: abs(q["t"] - r["t"]))
            reductions.append(1.0 - q["peak_to_peak_Nm"] / r["peak_to_peak_Nm"])
    out["ring_reduction_min"] = min(reductions, default=None)
    return out


def linearisation_time(*datasets) -> float:
    """The operating point of the linearised comparison: 5 s into the runs, or half of the shortest."""
    return float(min([LINEARISE_AT] + [0.5 * ds.attrs["t_final"] for ds in datasets]))


def linearised(off: Run, on: Run, strategy: str) -> dict[str, Any]:
    """The smallest drive-line damping ratio of the linearised closed loop off and on (each at its own state at
    :func:`linearisation_time` of the two runs; the sampled-data loop where the unit runs), and the gain margin of
    the strategy's controller on (:func:`.modes.gain_margin`; None for a controller without gains)."""
    from ..bus.modes import drive_damping, gain_margin, modes

    at = linearisation_time(off.ds, on.ds)
    out: dict[str, Any] = {"linearised_at": at}
    for k, r in (("off", off), ("on", on)):
        out[f"drive_damping_{k}"] = drive_damping(modes(r.twin, at, closed_loop=True, top=6))
    margin = {"upper_db": None, "lower_db": None}
    modules = {c.name: c.module for c in on.twin.controllers}  # a strategy is the controller of its name
    if strategy in modules and hasattr(modules[strategy], "GAINS"):
        margin = gain_margin(on.twin, strategy, at)
    out["gain_margin_db"], out["gain_margin_lower_db"] = margin["upper_db"], margin["lower_db"]
    return out


def suppress(scenarios: Iterable[str], strategies: Iterable[str], *, overrides: Mapping[str, Any] | None = None,
             params_file: str | None = None, t_end: float | None = None, linearise: bool = True,
             natures: bool = True, progress: Callable[[str, str], None] | None = None) -> list[dict[str, Any]]:
    """Every scenario with every strategy off and on (:func:`compare`); ``progress(scenario, strategy)`` after each."""
    strategies = check_strategies(strategies)
    rows: list[dict[str, Any]] = []
    for sid in scenarios:
        baseline = None
        if any(not STRATEGIES[s][0] for s in strategies):
            baseline = _run(sid, dict(overrides or {}), params_file, t_end)
        for strategy in strategies:
            rows += compare(sid, strategy, overrides=overrides, params_file=params_file, t_end=t_end,
                            baseline=baseline, linearise=linearise, natures=natures)
            if progress:
                progress(sid, strategy)
    return rows


def format_optional(value, spec: str, none: str = "-") -> str:
    """``value`` formatted with ``spec``, or ``none`` where it is None (a stop that did not happen); a value that
    rounds to zero prints without a sign (a motor a hair above its envelope is no headroom of −0 %)."""
    if value is None:
        return none
    text = format(value, spec)
    return text[1:] if text.startswith("-") and not any(c in "123456789" for c in text) else text


def table(rows: list[dict[str, Any]]) -> list[str]:
    """The rows as text lines (``tractionosc suppress`` without ``--json``)."""
    lines = [f"{'scenario':<20} {'strategy':<16} {'wheel':<5} {'3-15 Hz amplitude N*m':>24} {'zones':>6} "
             f"{'final km/h':>14} {'to 30 km/h s':>13} {'stop m':>13} {'decel m/s2':>11} {'energy kJ':>15} "
             f"{'peak rate kN*m/s':>17} "
             f"{'drive zeta':>13} {'GM dB':>6} {'life x reducer/shaft':>21}"]
    for r in rows:
        lines.append(
            f"{r['scenario']:<20} {r['strategy']:<16} {r['wheel']:<5} "
            f"{r['band_amplitude_off']:7.0f} -> {r['band_amplitude_on']:5.0f} ({-100 * r['reduction']:+4.0f}%) "
            f"{r['zones_off']:>2}/{r['zones_on']:<2} "
            f"{r['final_speed_off']:6.1f}/{r['final_speed_on']:<6.1f} "
            f"{format_optional(r['time_to_30_off'], '5.2f'):>5}/{format_optional(r['time_to_30_on'], '<5.2f'):<6} "
            f"{format_optional(r['stopping_distance_off'], '6.1f'):>6}/{format_optional(r['stopping_distance_on'], '<6.1f'):<6} "
            f"{format_optional(r['mean_deceleration_off'], '5.2f'):>5}/{format_optional(r['mean_deceleration_on'], '<5.2f'):<5} "
            f"{r['battery_energy_off']:7.0f}/{r['battery_energy_on']:<7.0f} "
            f"{r['peak_torque_rate_off'] / 1e3:8.1f}/{r['peak_torque_rate_on'] / 1e3:<8.1f} "
            f"{format_optional(r.get('drive_damping_off'), '6.3f'):>6}/{format_optional(r.get('drive_damping_on'), '<6.3f'):<6} "
            f"{format_optional(r.get('gain_margin_db'), '6.1f'):>6} "
            f"{format_optional(r.get('life_factor_reducer'), '9.3g'):>9}/{format_optional(r.get('life_factor_shaft'), '<9.3g')}")
        if r["strategy"] == "regen_limiter":
            lines[-1] += (f"  first zone {format_optional(r.get('first_confirmation'), '.2f')} s, regenerative-torque zones "
                          f"after it {r['regen_zones_after_off']}/{r['regen_zones_after_on']}")
    if any("record_nature_off" in r for r in rows):
        lines += [""] + nature_table(rows)
    return lines


def nature_table(rows: list[dict[str, Any]]) -> list[str]:
    """The figures by nature (:func:`by_nature`) as text lines, off/on: zone amplitude per nature and the rest,
    the record's verdict, the least drive-line and axle damping, the largest ringing after a step and its settling
    time, the torque reserve taken (peak share) and the headroom left (least share)."""
    short = {"self-excited": "self", "forced": "forced", "transient": "trans"}
    lines = [f"{'scenario':<20} {'strategy':<16} {'wheel':<5} {'self-excited N*m':>16} {'forced N*m':>13} "
             f"{'transient N*m':>13} {'outside N*m':>13} {'record':>13} {'drive zeta':>13} {'axle zeta':>13} "
             f"{'ring p-p N*m':>13} {'settle s':>11} {'reserve %':>11} {'headroom %':>11}"]
    for r in rows:
        if "record_nature_off" not in r:
            continue

        def pair(key, spec, scale=1.0):
            return "/".join(format_optional(None if v is None else v * scale, spec)
                            for v in (r.get(f"{key}_off"), r.get(f"{key}_on")))

        lines.append(
            f"{r['scenario']:<20} {r['strategy']:<16} {r['wheel']:<5} {pair('amplitude_self_excited', '.0f'):>16} "
            f"{pair('amplitude_forced', '.0f'):>13} {pair('amplitude_transient', '.0f'):>13} "
            f"{pair('amplitude_outside_zones', '.0f'):>13} "
            f"{short[r['record_nature_off']] + '/' + short[r['record_nature_on']]:>13} "
            f"{pair('least_drive_line_damping', '.3f'):>13} {pair('least_axle_damping', '.3f'):>13} "
            f"{pair('ring_peak_to_peak', '.0f'):>13} {pair('ring_settling', '.2f'):>11} "
            f"{pair('reserve_peak_share', '.1f', 100.0):>11} {pair('headroom_least_share', '.0f', 100.0):>11}")
    return lines


#: The model errors a strategy tuned on the preset must survive (issue 11, item 3): name → how to change the
#: preset's values (a factor on a key, or a value), applied to both runs of the comparison.
VARIATIONS: dict[str, dict[str, tuple[str, float]]] = {
    "c_m -50 %": {"drive.shaft_stiffness": ("x", 0.5)},
    "c_m +50 %": {"drive.shaft_stiffness": ("x", 1.5)},
    "mass 15 t": {"vehicle.mass": ("=", 15000.0)},
    "mass 19 t": {"vehicle.mass": ("=", 19000.0)},
    "mu 0.3": {"road.mu": ("=", 0.3)},
    "mu 0.9": {"road.mu": ("=", 0.9)},
    "tyre vertical -30 %": {"tire.vertical_stiffness": ("x", 0.7)},
    "tyre vertical +30 %": {"tire.vertical_stiffness": ("x", 1.3)},
    "tyre longitudinal -30 %": {"tire.longitudinal_stiffness": ("x", 0.7)},
    "tyre longitudinal +30 %": {"tire.longitudinal_stiffness": ("x", 1.3)},
    "current-loop lag x3": {"motor.current_loop_time_constant": ("x", 3.0)},
}
#: The scenarios the active damping's targets name (issue 11).
TARGET_SCENARIOS = ("turn-accel-dry", "turn-accel-ice", "turn-regen-ice", "max-accel-slip", "tcs-slip")
#: Where each strategy's targets are measured (and its robustness, :func:`robustness`).
STRATEGY_SCENARIOS = {"active_damping": TARGET_SCENARIOS, "traction_control": ("tcs-slip",),
                      "regen_limiter": ("turn-regen-ice", "accel-complex-brake")}


def variation_overrides(name: str, sid: str) -> dict[str, Any]:
    """The ``--set`` overrides of variation ``name`` for scenario ``sid`` (factors on the scenario's own values;
    a mass changes both axle loads in proportion, the bus's weight distribution kept)."""
    from ..params import load_parameters
    from ..bus.scenario import load_scenario

    if name not in VARIATIONS:
        raise UserInputError(f"unknown variation {name!r}", field="variation", allowed=", ".join(VARIATIONS))
    sc = load_scenario(sid)
    base = load_parameters(sc.preset, dict(sc.overrides)).values
    out: dict[str, Any] = {}
    for key, (how, value) in VARIATIONS[name].items():
        section, field = key.split(".")
        current = float(getattr(getattr(base, section), field))
        out[key] = current * value if how == "x" else value
        if key == "vehicle.mass":
            scale = out[key] / current
            out["vehicle.front_axle_load"] = base.vehicle.front_axle_load * scale
            out["vehicle.rear_axle_load"] = base.vehicle.rear_axle_load * scale
    return out


def robustness(strategy: str = "active_damping", scenarios: Iterable[str] | None = None,
               variations: Iterable[str] = tuple(VARIATIONS), *, threshold: float = 300.0,
               progress: Callable[[str, str], None] | None = None) -> list[dict[str, Any]]:
    """``strategy`` tuned on the preset, unchanged, on twins that differ (:data:`VARIATIONS`), in ``scenarios``
    (default: where its targets are measured, :data:`STRATEGY_SCENARIOS`): per variation, scenario and driven
    wheel the rows of :func:`compare` without the linearisation, with ``variation`` and ``oscillates`` (the off
    amplitude at least ``threshold`` N·m); a case the twin refuses to run is a row with its ``error``."""
    from ..errors import TractionoscError

    check_strategies([strategy])
    scenarios = STRATEGY_SCENARIOS[strategy] if scenarios is None else tuple(scenarios)
    rows = []
    for name in variations:
        for sid in scenarios:
            try:
                found = compare(sid, strategy, overrides=variation_overrides(name, sid), linearise=False,
                                natures=False)
            except TractionoscError as exc:  # a run the twin refuses (too stiff, made energy): recorded, not lost
                rows.append({"variation": name, "scenario": sid, "strategy": strategy, "error": str(exc)})
            else:
                rows += [{"variation": name, **row, "oscillates": row["band_amplitude_off"] >= threshold}
                         for row in found]
            if progress:
                progress(name, sid)
    return rows


#: The trade-off front (issue 25, item 4): where the damper's gain is scanned, with and without the decoupling.
FRONT_SCENARIOS = ("straight-part-pedal", "straight-accel-dry")
FRONT_STRATEGIES = ("active_damping", "inertia_decoupling")
FRONT_GAINS = (2000.0, 5000.0, 8000.0, 12000.0, 20000.0)


def front(scenarios: Iterable[str] = FRONT_SCENARIOS, strategies: Iterable[str] = FRONT_STRATEGIES,
          gains: Iterable[float] = FRONT_GAINS, *, progress: Callable[[str, str], None] | None = None
          ) -> list[dict[str, Any]]:
    """Reduction against final-speed loss against torque reserve over the damper's gain (``active_damping.gain``,
    N·m·s/rad at the wheel): per scenario, strategy and gain, the least 3–15 Hz reduction over the driven wheels,
    the final speed's change (%, None for a run that ends at rest) and the largest torque held back with the
    strategy on (share of the motor's peak torque, :func:`.suppression_nature.torque_reserve`)."""
    from . import suppression_nature as sn

    strategies = check_strategies(strategies)
    points = []
    for sid in scenarios:
        baseline = _run(sid, {}, None, None)
        for strategy in strategies:
            for gain in gains:
                rows, off, on = comparison(sid, strategy, overrides={"active_damping.gain": float(gain)},
                                           baseline=baseline, linearise=False, natures=False)
                v_off, v_on = rows[0]["final_speed_off"], rows[0]["final_speed_on"]
                reserve = max(sn.torque_reserve(on.twin, on.ds, j)["reserve_peak_share"]
                              for j in range(len(on.twin.layout.motor_wheels)))
                points.append({"scenario": sid, "strategy": strategy, "gain": float(gain),
                               "reduction": min(r["reduction"] for r in rows),
                               "speed_change": 100.0 * (v_on / v_off - 1.0) if v_off > 1.0 else None,
                               "reserve_share": reserve})
            if progress:
                progress(sid, strategy)
    return points
