"""The paper's §6.2 statements, each measured on the twin's run of its scenario.

Every :class:`Claim` says what Klimov et al. (2023) report, what the twin shows, the metric value
behind it and a verdict (``reproduced`` / ``partly`` / ``differs``) computed from thresholds stated
in the code, never typed in. Runs are shared: :func:`run_all` simulates each §6.1 scenario once.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from ..signals.spectra import coherence, dominant_frequency, welch
from ..runs.metrics import SPEED_THRESHOLD
from ..bus.layout import WHEELS
from ..bus.modes import modes
from ..runs.columns import driven_columns, motor_of
from ..runs.twin_run import Run, run_one
from ..bus.scenario import paper_scenario_ids

#: The paper's inner and outer rear wheels of its left turns (columns of the per-wheel arrays)
RL, RR = WHEELS.index("RL"), WHEELS.index("RR")
REAR = [RL, RR]


@dataclass(frozen=True)
class Claim:
    scenario: str
    paper: str
    twin: str
    metric: str
    verdict: str
    numbers: dict = field(default_factory=dict)


def run_all(ids=None, progress: Callable[[str], None] | None = None, overrides=None, *,
            preset: str | None = None) -> dict[str, Run]:
    """Run every scenario of the paper (or ``ids``) with ``overrides`` (``--set``), on ``preset`` instead of each scenario's if
    given; ``progress(id)`` is called after each."""
    runs = {}
    for sid in ids or paper_scenario_ids():
        runs[sid] = run_one(sid, overrides, preset=preset)
        if progress:
            progress(sid)
    return runs


def seed_study(seeds=range(1, 9), ids=None, *, natures: bool = True, preset: str | None = None) -> list[dict]:
    """Every §6.2 claim of :data:`CHECKS` (or of ``ids``) over road profiles: each row one scenario, with the
    verdicts' counts, each numeric measure's ``(min, median, max)`` over ``seeds``, each peak frequency's
    ``(median, standard deviation)`` as ``uncertainty_<name>``, and — with ``natures`` — the nature of every
    zone of every road (:func:`.zone_nature.zone_natures`: the signal, the closed-loop damping at the zone, the
    same run on a flat road, which is the same for every seed and made once). ``preset`` replaces the scenarios'
    preset (``ebus-18t-calibrated``: the same table for the calibrated bus).

    The runs depend on the road under the wheels (the turns run near the bus's limits, a peak frequency of one
    road is noisy), so a statement is judged by what survives other roads."""
    import dataclasses

    from ..bus.scenario import load_scenario
    from .zone_nature import zone_natures

    rows = []
    for sid in ids or CHECKS:
        check = CHECKS[sid]
        runs = [run_one(sid, {"road.seed": int(seed)}, preset=preset) for seed in seeds]
        claims_ = [check(r) for r in runs]
        row: dict = {"scenario": sid, "seeds": len(claims_),
                     "verdicts": {v: sum(c.verdict == v for c in claims_) for v in ("reproduced", "partly", "differs")}}
        keys = [k for k, v in claims_[0].numbers.items() if isinstance(v, (int, float)) and not isinstance(v, bool)]
        for key in keys:
            vals = np.array([c.numbers[key] for c in claims_], float)
            finite = vals[np.isfinite(vals)]
            row[key] = ((float(finite.min()), float(np.median(finite)), float(finite.max())) if finite.size
                        else (float("nan"),) * 3)
            if key.startswith("f_") and finite.size:
                row[f"uncertainty_{key}"] = (float(np.median(finite)), float(finite.std(ddof=1)) if finite.size > 1
                                             else float("nan"))
        if sid == "turn-regen-ice":
            row["inner_first"] = sum(c.numbers["lock_RL"] < c.numbers["lock_RR"] for c in claims_)
        if natures:
            counts = {"self-excited": 0, "forced": 0, "transient": 0}
            smooth = None
            for run in runs:
                if run.metric.zones and smooth is None:
                    smooth = run_one(dataclasses.replace(load_scenario(sid), road_profile="flat"), preset=preset)
                for z in zone_natures(sid, run, preset=preset, smooth=smooth):
                    counts[z["nature"]] += 1
            row["natures"] = counts
        rows.append(row)
    return rows


def _zones(metric, wheel):
    return [z for z in metric.zones if z.wheel == wheel]


def _lock_time(ds, w, threshold=-0.8):
    slip = ds["slip"].values[:, w]
    idx = np.flatnonzero(slip < threshold)
    return float(ds["time"].values[idx[0]]) if idx.size else float("inf")


def in_turn(run: Run, steer: float = 0.05) -> np.ndarray:
    """Samples in the turn (road-wheel angle above ``steer`` rad), after the launch transient."""
    ds = run.ds
    return (np.abs(ds["steer_angle"].values) > steer) & (ds["time"].values > 1.5)


def turn_accel_dry(run: Run) -> Claim:
    """The §6.2 claim of the dry turn: the unloaded (inner) rear wheel oscillates, the loaded one hardly."""
    m = run.metric
    turn = in_turn(run)
    rms = m.torque_rms[turn].max(axis=0)
    p2p = m.torque_p2p[turn].max(axis=0)
    inner, outer = _zones(m, "RL"), _zones(m, "RR")
    ok = bool(inner) and not outer and rms[RL] >= 3 * rms[RR]
    level = 250.0 <= rms[RL] <= 1000.0  # the paper's "of the order of 500 N·m", within a factor of two
    return Claim("turn-accel-dry",
                 "inner (left) rear wheel, unloaded by the turn, oscillates in torque and speed; the outer does "
                 "not; torque oscillation ~500 N·m, peaks of several kN·m",
                 f"inner RL: {len(inner)} zone(s) from {inner[0].start:.1f} s" if inner else "inner RL: no zone",
                 f"in the turn: band RMS max RL {rms[RL]:.0f} / RR {rms[RR]:.0f} N·m; peak-to-peak RL {p2p[RL]:.0f} / RR "
                 f"{p2p[RR]:.0f} N·m; min F_z RL {run.ds['fz'].values[turn, RL].min() / 1e3:.1f} kN, RR "
                 f"{run.ds['fz'].values[turn, RR].min() / 1e3:.1f} kN",
                 ("reproduced" if level else "partly") if ok else "differs",
                 {"rms_RL": float(rms[RL]), "rms_RR": float(rms[RR]), "p2p_RL": float(p2p[RL]), "p2p_RR": float(p2p[RR])})


def turn_accel_ice(run: Run) -> Claim:
    """The §6.2 claim of the turn on ice: both rear wheels oscillate at kN·m levels."""
    m = run.metric
    turn = in_turn(run)
    p2p = m.torque_p2p[turn].max(axis=0)
    both = bool(_zones(m, "RL")) and bool(_zones(m, "RR"))
    big = min(p2p[RL], p2p[RR]) >= 4000
    front = [WHEELS.index("FL"), WHEELS.index("FR")]
    alpha_f = np.abs(run.ds["slip_angle"].values[turn][:, front]).max()
    alpha_r = np.abs(run.ds["slip_angle"].values[turn][:, REAR]).max()
    rear_slip = np.abs(run.ds["slip"].values[turn][:, REAR]).max(axis=0)
    verdict = "reproduced" if both and big else ("partly" if _zones(m, "RL") or _zones(m, "RR") else "differs")
    return Claim("turn-accel-ice", "rear axle skids; intense oscillations of both rear wheels, torque amplitudes "
                 "4,000–6,000 N·m",
                 f"zones RL {len(_zones(m, 'RL'))}, RR {len(_zones(m, 'RR'))}; max slip angle front "
                 f"{alpha_f:.2f} rad, rear {alpha_r:.2f} rad; max rear slip RL {rear_slip[0]:.2f}, RR {rear_slip[1]:.2f}",
                 f"peak-to-peak RL {p2p[RL]:.0f} / RR {p2p[RR]:.0f} N·m", verdict,
                 {"p2p_RL": float(p2p[RL]), "p2p_RR": float(p2p[RR]), "alpha_front": float(alpha_f),
                  "alpha_rear": float(alpha_r)})


def turn_regen_ice(run: Run) -> Claim:
    """The §6.2 claim of regenerative braking in a turn on ice: oscillation, the inner wheel locking first."""
    m = run.metric
    t_rl, t_rr = _lock_time(run.ds, RL), _lock_time(run.ds, RR)
    torque_zones = len(m.zones)
    speed_rms = m.speed_rms.max(axis=0)[REAR].max()
    first = t_rl < t_rr
    ok = first and torque_zones > 0
    return Claim("turn-regen-ice", "rear axle skids; the inner rear wheel locks before the outer; wheel speeds show "
                 "no auto-oscillation, regenerative torques show zones of it",
                 f"RL locks (κ < −0.8) at {t_rl:.2f} s, RR at {t_rr:.2f} s; {torque_zones} torque zone(s)",
                 f"max band RMS of rear wheel speed {speed_rms:.3f} rad/s (metric threshold {SPEED_THRESHOLD:g})",
                 "reproduced" if ok and speed_rms < SPEED_THRESHOLD else ("partly" if first else "differs"),
                 {"lock_RL": t_rl, "lock_RR": t_rr, "speed_rms": float(speed_rms), "torque_zones": torque_zones})


def straight_accel_dry(run: Run) -> Claim:
    """The §6.2 claim of straight acceleration: motor torque, wheel speed and tyre deflection share 6–7 Hz
    peaks."""
    ds = run.ds
    t = ds["time"].values
    fs = 1.0 / float(np.median(np.diff(t)))
    keep = t > 2.0
    band = (2.0, 25.0)
    torque = ds["motor_torque"].values[keep, motor_of(ds, "RL")]
    speed = ds["wheel_speed"].values[keep, RL]
    defl = ds["tire_deflection"].values[keep, RL]
    peaks = {name: dominant_frequency(x, fs, band, df=0.25).frequency
             for name, x in (("torque", torque), ("speed", speed), ("deflection", defl))}
    f, c, *_ = coherence(defl, torque, fs, df=0.5)
    k = int(np.argmin(np.abs(f - peaks["torque"])))
    spread = max(peaks.values()) - min(peaks.values())
    hop = [md.frequency_hz for md in run.modal if md.dominant_states[0] in ("zu_r", "wu_r")]
    drive = [md.frequency_hz for md in run.modal if md.frequency_hz > 0 and md.dominant_states[0].startswith("rotor")]
    # how much of the axle's vertical motion is in the drive-line modes (participation factors)
    full = modes(run.twin, 0.0, top=len(run.twin.y0), closed_loop=True)
    vertical = ("zu_r", "wu_r", "phi_r", "phi_r_rate")
    shares = [sum(p for s_, p in zip(md.dominant_states, md.participation) if s_ in vertical)
              for md in full if md.frequency_hz > 0 and md.dominant_states[0].startswith("rotor")]
    return Claim("straight-accel-dry", "PSDs of motor torque, wheel speed and tyre radial deflection peak at the same "
                 "frequency, 6–7 Hz; the tyre's vertical oscillation drives the torque oscillation",
                 f"PSD peaks: torque {peaks['torque']:.2f} Hz, wheel speed {peaks['speed']:.2f} Hz, deflection "
                 f"{peaks['deflection']:.2f} Hz; modes: drive line {', '.join(f'{x:.2f}' for x in drive)} Hz, rear axle "
                 f"hop {', '.join(f'{x:.2f}' for x in hop)} Hz",
                 f"coherence deflection→torque at the torque peak {c[k]:.2f}; share of the axle's vertical "
                 f"states in the drive-line modes {max(shares) if shares else float('nan'):.1e}",
                 "reproduced" if spread < 0.5 and c[k] > 0.8 else ("partly" if spread < 0.5 or c[k] > 0.8 else "differs"),
                 {"f_torque": peaks["torque"], "f_speed": peaks["speed"], "f_deflection": peaks["deflection"],
                  "coherence": float(c[k]), "vertical_share": float(max(shares)) if shares else float("nan")})


def constant_pedal(run: Run) -> Claim:
    """The road test at constant pedal (Figs. 25–27): torque and rotor speed oscillate at 6–7 Hz."""
    ds = run.ds
    t = ds["time"].values
    fs = 1.0 / float(np.median(np.diff(t)))
    keep = t > 2.0
    j = motor_of(ds, "RL")
    peaks = {name: dominant_frequency(x - x.mean(), fs, (2.0, 25.0), df=0.25).frequency
             for name, x in (("torque", ds["motor_torque"].values[keep, j]),
                             ("rotor", ds["rotor_speed"].values[keep, j]))}
    inside = [name for name, f in peaks.items() if 6.0 <= f <= 7.0]
    drive = [md.frequency_hz for md in run.modal if md.frequency_hz > 0 and md.dominant_states[0].startswith("rotor")]
    return Claim("constant-pedal", "road test at constant pedal: PSDs of the wheel's motor torque and of its rotor "
                 "speed peak at 6–7 Hz",
                 f"PSD peaks: torque {peaks['torque']:.2f} Hz, rotor speed {peaks['rotor']:.2f} Hz",
                 f"drive-line modes {', '.join(f'{x:.2f}' for x in drive) or '—'} Hz",
                 "reproduced" if len(inside) == 2 else ("partly" if inside else "differs"),
                 {"f_torque": peaks["torque"], "f_rotor": peaks["rotor"]})


def accel_complex_brake(run: Run) -> Claim:
    """The §6.2 claim of acceleration then blended braking: the transition's oscillation."""
    ds = run.ds
    t = ds["time"].values
    regen = ds["motor_torque"].values.min(axis=1) < -50.0
    t_regen = float(t[np.argmax(regen)]) if regen.any() else float("inf")
    starts = [z.start for z in run.metric.zones]
    first = min(starts) if starts else float("inf")
    ok = abs(first - t_regen) <= 0.6
    return Claim("accel-complex-brake", "oscillations start when the regenerative torque appears",
                 f"regenerative torque from {t_regen:.2f} s; first oscillation zone from {first:.2f} s",
                 f"zones: {', '.join(f'{z.wheel} {z.start:.1f}–{z.end:.1f} s ({z.peak_rms:.0f} N·m)' for z in run.metric.zones)}",
                 "reproduced" if ok else "differs", {"t_regen": t_regen, "t_zone": first})


def zone_frequency(x: np.ndarray, fs: float, band: tuple[float, float]) -> float:
    """Peak of the Hann-windowed, 16× zero-padded periodogram of a zone's (detrended) torque in ``band``.

    A zone lasts 1–3 s, too short for Welch averaging; the zero padding only interpolates the
    peak (resolution stays ~1/duration). Zero-crossing counts of the band-passed signal were tried
    and rejected: on broadband content they return the band's centre, not the oscillation."""
    from scipy.signal import detrend

    x = detrend(np.asarray(x, float))
    n = x.size
    spec = np.abs(np.fft.rfft(x * np.hanning(n), 16 * n))
    f = np.fft.rfftfreq(16 * n, 1.0 / fs)
    sel = (f >= band[0]) & (f <= band[1])
    return float(f[sel][np.argmax(spec[sel])])


def slip_and_frequency(runs: dict[str, Run]) -> list[Claim]:
    """'Amplitudes grow with slip; frequency varies with sliding', over every run: binned statistics."""
    bins = np.array([0.0, 0.03, 0.08, 0.2, 0.5, 10.0])
    rms_by_bin = [[] for _ in range(len(bins) - 1)]
    freq_slide = []
    for run in runs.values():
        driven = driven_columns(run.ds)
        slip = np.abs(run.ds["slip"].values[:, driven])
        rms = run.metric.torque_rms[:, driven]
        idx = np.digitize(slip, bins) - 1
        for b in range(len(bins) - 1):
            rms_by_bin[b].extend(rms[idx == b].tolist())
        t = run.ds["time"].values
        fs = 1.0 / float(np.median(np.diff(t)))
        for z in run.metric.zones:
            w = WHEELS.index(z.wheel)
            sel = (t >= z.start) & (t <= z.end)
            if z.end - z.start < 0.8:
                continue
            f0 = zone_frequency(run.ds["wheel_torque"].values[sel, w], fs, run.metric.band)
            slide = float(np.median(np.abs(run.ds["sliding_velocity"].values[sel, w])))
            freq_slide.append((slide, f0))
    medians = [float(np.median(v)) if v else float("nan") for v in rms_by_bin]
    labels = [f"{bins[i]:g}–{bins[i + 1]:g}" for i in range(len(bins) - 1)]
    grows = all(np.diff([m for m in medians[:3] if np.isfinite(m)]) > 0)
    full = medians[-1] < max(medians[:-1]) if np.isfinite(medians[-1]) else False
    claims = [Claim("all", "oscillation amplitudes grow with slip",
                    "median band RMS of rear wheel torque by bin of abs(κ): "
                    + ", ".join(f"{lab}: {m:.0f} N·m" for lab, m in zip(labels, medians)),
                    "all §6.1 runs, rear wheels, every sample",
                    "partly" if grows and full else ("reproduced" if grows else "differs"),
                    {"bins": labels, "median_rms": medians})]
    if len(freq_slide) >= 2:
        slides, freqs = np.array(freq_slide).T
        med = float(np.median(freqs))
        inside = int(np.count_nonzero((freqs >= 6.0) & (freqs <= 7.0)))
        claims.append(Claim("all", "the auto-oscillation frequency is 6–7 Hz (simulation and road tests)",
                            f"median zone frequency {med:.2f} Hz, range {freqs.min():.2f}–{freqs.max():.2f} Hz; "
                            f"{inside} of {freqs.size} zones inside 6–7 Hz",
                            "periodogram peak of the wheel torque, zones ≥ 0.8 s, all runs",
                            "reproduced" if 6.0 <= med <= 7.0 else ("partly" if 5.0 <= med <= 8.0 else "differs"),
                            {"median": med, "inside": inside, "n": int(freqs.size)}))
        r = float(np.corrcoef(slides, freqs)[0, 1])
        text = ", ".join(f"{f:.2f} Hz at {s:.2f} m/s" for s, f in sorted(freq_slide))
        claims.append(Claim("all", "oscillation frequency varies with sliding",
                            f"periodogram peak of the wheel torque in zones ≥ 0.8 s: {text}",
                            f"correlation(sliding velocity, frequency) = {r:+.2f}",
                            "reproduced" if np.ptp(freqs) > 0.5 and abs(r) >= 0.5 else
                            ("partly" if np.ptp(freqs) > 0.5 else "differs"), {"pairs": freq_slide, "r": r}))
    return claims


CHECKS = {"turn-accel-dry": turn_accel_dry, "turn-accel-ice": turn_accel_ice, "turn-regen-ice": turn_regen_ice,
          "straight-accel-dry": straight_accel_dry, "constant-pedal": constant_pedal,
          "accel-complex-brake": accel_complex_brake}


def claims(runs: dict[str, Run]) -> list[Claim]:
    """Every §6.2 claim measured on ``runs`` with its computed verdict."""
    out = [CHECKS[sid](runs[sid]) for sid in CHECKS if sid in runs]
    return out + slip_and_frequency(runs)


def welch_curves(run: Run, keep_after: float = 2.0):
    """PSDs of motor torque, rear-left wheel speed and tyre deflection (Fig. 17 of the paper)."""
    ds = run.ds
    t = ds["time"].values
    fs = 1.0 / float(np.median(np.diff(t)))
    keep = t > keep_after
    return [(name, welch(x, fs, df=0.25, name=name)) for name, x in
            (("motor torque RL", ds["motor_torque"].values[keep, motor_of(ds, "RL")]),
             ("wheel speed RL", ds["wheel_speed"].values[keep, RL]),
             ("tyre deflection RL", ds["tire_deflection"].values[keep, RL]))]
