"""Calibration targets: what a paper or a test report states about a drive, as features of the twin's runs.

A recording is not always what an engineer has. Often it is a report: "the torque spectrum peaks at 6–7 Hz",
"about 500 N·m on the unloaded wheel". A targets file (TOML) writes each such statement as a *target*: a
scenario, a quantity of one channel of the twin's run, the range the report gives and a tolerance::

    [[target]]
    id = "straight-torque-peak"
    scenario = "straight-accel-dry"
    quantity = "peak_frequency"        # or band_rms_max, band_p2p_max
    channel = "motor_torque.RL"        # VARIABLE.COLUMN of the run (wheel or motor column)
    band = ["2 Hz", "25 Hz"]           # peak_frequency: where the peak is looked for
    after = "2 s"                      # samples before are left out (launch transient); before = "6 s" ends the
                                       # window (an event of the scenario)
    range = ["6 Hz", "7 Hz"]
    tolerance = "0.5 Hz"               # or: factor = 2 (a logarithmic tolerance, for amplitudes)
    source = "Klimov 2023, Figs. 17a and 21"

Quantities (the same numbers :mod:`tractionosc.studies.paper` computes for its §6.2 verdicts):

* ``peak_frequency`` — the dominant frequency (Hz) of the channel's Welch PSD (Δf 0.25 Hz) in ``band``;
* ``band_rms_max`` / ``band_p2p_max`` — the largest 1 s band RMS / peak-to-peak of ``wheel_torque`` or
  ``wheel_speed`` in the oscillation metric's band (:mod:`tractionosc.runs.metrics`); ``during = "turn"``
  keeps the samples with the road wheels steered beyond 0.05 rad (as the paper's turn claims do).

Residual of a target: 0 inside its range; outside, the distance to the nearer end over ``tolerance`` (or
``ln(value/end)/ln(factor)``), signed, then saturated, ``3 tanh(d/3)``: a statement no parameter in the box can
reach (the fit reports it) then weighs like a 3σ miss instead of drowning the others. Tolerances play the part of
the reported values' standard deviations (residuals in units of σ), so the fit's covariance needs no noise
estimate from the residual.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from ..errors import UserInputError

QUANTITIES = ("peak_frequency", "band_rms_max", "band_p2p_max")
#: Variables of a run whose band RMS the oscillation metric holds (``metric`` attribute prefix).
METRIC_VARIABLES = {"wheel_torque": "torque", "wheel_speed": "speed"}
#: Unit kind of a run's variables, for the ranges and tolerances of amplitude targets.
VARIABLE_KINDS = {"wheel_torque": "torque", "motor_torque": "torque", "wheel_speed": "angular_speed",
                  "rotor_speed": "angular_speed", "tire_deflection": "length", "fz": "force", "fx": "force",
                  # the channels as the loggers saw them (tractionosc.bus.sensors)
                  "abs_wheel_speed": "angular_speed", "rotor_wheel_speed": "angular_speed", "torque_estimate": "torque"}
DURING = ("all", "turn")
SATURATION = 3.0
TARGET_KEYS = {"id", "scenario", "quantity", "channel", "band", "after", "before", "during", "range", "tolerance",
               "factor", "source"}
FREE_KEYS = {"range", "source"}
SHIPPED_PACKAGE = "tractionosc.data.targets"


@dataclass(frozen=True)
class FeatureTarget:
    """One reported statement: a quantity of a channel of a scenario's run and the range it should lie in."""

    id: str
    scenario: str
    quantity: str
    channel: str
    low: float
    high: float
    tolerance: float | None = None
    factor: float | None = None
    band: tuple[float, float] = (2.0, 25.0)
    after: float = 0.0
    during: str = "all"
    source: str = ""
    before: float = math.inf

    def residual(self, value: float) -> float:
        """Signed, saturated distance of ``value`` from the range in tolerances (module docstring)."""
        if not math.isfinite(value):
            return SATURATION
        if self.low <= value <= self.high:
            return 0.0
        end = self.low if value < self.low else self.high
        if self.factor is not None:
            d = math.log(max(value, 1e-12) / end) / math.log(self.factor)
        else:
            d = (value - end) / self.tolerance
        return SATURATION * math.tanh(d / SATURATION)

    def unit(self) -> str:
        """The SI unit label of the quantity."""
        from ..units import unit_label

        return "Hz" if self.quantity == "peak_frequency" else unit_label(VARIABLE_KINDS[self.channel.split(".")[0]])


@dataclass(frozen=True)
class Targets:
    """A targets file: its statements and, optionally, the parameters to fit with their defensible ranges."""

    name: str
    source: str
    targets: tuple[FeatureTarget, ...]
    free: tuple[tuple[str, str, str, str], ...] = ()  # (key, low text, high text, source of the range)

    def scenarios(self) -> list[str]:
        """The scenarios the targets need, each once, in the file's order."""
        return list(dict.fromkeys(t.scenario for t in self.targets))

    def free_items(self) -> list[str]:
        """The file's free parameters as ``--free KEY=LOW:HIGH`` items."""
        return [f"{key}={lo}:{hi}" for key, lo, hi, _ in self.free]


def shipped_targets() -> list[str]:
    """Names of the targets files shipped with the package (``--targets NAME``)."""
    return sorted(p.name[:-5] for p in resources.files(SHIPPED_PACKAGE).iterdir() if p.name.endswith(".toml"))


def check_measurable(band, after: float, sample_rate: float, t_end: float, *, source: str, where: str) -> None:
    """Refuse a target its run cannot measure: a band past the run's Nyquist frequency, a window after its end."""
    if band[1] >= sample_rate / 2:
        raise UserInputError(f"band up to {band[1]:g} Hz on a run sampled at {sample_rate:g} Hz", source=source,
                             field=f"{where}.band", allowed=f"HIGH < {sample_rate / 2:g} Hz (the run's Nyquist frequency)")
    if after >= t_end:
        raise UserInputError(f"after = {after:g} s on a run that ends at {t_end:g} s", source=source,
                             field=f"{where}.after", allowed=f"after < {t_end:g} s")


def load_targets(name_or_path: str | Path) -> Targets:
    """Read and check a targets file (a shipped name such as ``klimov-2023``, or a path)."""
    from ..io_utils import path_exists
    from ..params.loader import read_toml
    from ..toml_input import parse_toml
    from ..units import to_si
    from ..bus.scenario import load_scenario

    text = str(name_or_path)
    if text in shipped_targets() and not path_exists(text):
        src = f"targets {text}"
        raw = parse_toml((resources.files(SHIPPED_PACKAGE) / f"{text}.toml").read_text("utf-8"), f"targets {text}")
    else:
        src = text
        raw = read_toml(text)
    unknown = set(raw) - {"name", "source", "target", "free"}
    if unknown:
        raise UserInputError(f"unknown key {sorted(unknown)[0]!r}", source=src, allowed="name, source, [[target]], "
                                                                                         "[free]")
    items = raw.get("target")
    if not isinstance(items, list) or not items or not all(isinstance(i, dict) for i in items):
        raise UserInputError("no [[target]] table", source=src, allowed="one or more [[target]] tables")
    out, seen = [], set()
    for k, item in enumerate(items):
        where = f"target[{k}]"
        bad = set(item) - TARGET_KEYS
        if bad:
            raise UserInputError(f"unknown key {sorted(bad)[0]!r}", source=src, field=where,
                                 allowed=", ".join(sorted(TARGET_KEYS)))
        for key in ("id", "scenario", "quantity", "channel", "range"):
            if key not in item:
                raise UserInputError(f"missing {key!r}", source=src, field=where)
        tid = str(item["id"])
        if tid in seen:
            raise UserInputError(f"id {tid!r} given twice", source=src, field=where)
        seen.add(tid)
        quantity = item["quantity"]
        if quantity not in QUANTITIES:
            raise UserInputError(f"unknown quantity {quantity!r}", source=src, field=f"{where}.quantity",
                                 allowed=", ".join(QUANTITIES))
        channel = str(item["channel"])
        variable, dot, column = channel.partition(".")
        allowed_vars = METRIC_VARIABLES if quantity != "peak_frequency" else VARIABLE_KINDS
        if not dot or variable not in allowed_vars or not column:
            raise UserInputError(f"channel {channel!r}", source=src, field=f"{where}.channel",
                                 allowed=f"VARIABLE.COLUMN with VARIABLE one of {', '.join(allowed_vars)}")
        try:
            scenario = load_scenario(str(item["scenario"]))
        except UserInputError as exc:
            raise UserInputError(exc.message, source=src, field=f"{where}.scenario", allowed=exc.allowed) from None
        kind = "frequency" if quantity == "peak_frequency" else VARIABLE_KINDS[variable]
        rng = item["range"]
        if not isinstance(rng, list) or len(rng) != 2:
            raise UserInputError("expected [LOW, HIGH]", source=src, field=f"{where}.range")
        low, high = (to_si(v, kind, field=f"{where}.range", source=src) for v in rng)
        if not low <= high:
            raise UserInputError(f"LOW {low:g} > HIGH {high:g}", source=src, field=f"{where}.range")
        tolerance = factor = None
        if ("tolerance" in item) == ("factor" in item):
            raise UserInputError("give one of 'tolerance' (a quantity) or 'factor' (> 1)", source=src, field=where)
        if "tolerance" in item:
            tolerance = to_si(item["tolerance"], kind, field=f"{where}.tolerance", source=src)
            if not tolerance > 0:
                raise UserInputError("must be > 0", source=src, field=f"{where}.tolerance")
        else:
            factor = item["factor"]
            if isinstance(factor, bool) or not isinstance(factor, (int, float)) or not factor > 1:
                raise UserInputError(f"got {factor!r}", source=src, field=f"{where}.factor", allowed="a number > 1")
            factor = float(factor)
            if not low > 0:
                raise UserInputError("a factor tolerance needs LOW > 0", source=src, field=f"{where}.range")
        band = item.get("band", ["2 Hz", "25 Hz"])
        if not isinstance(band, list) or len(band) != 2:
            raise UserInputError("expected [LOW, HIGH]", source=src, field=f"{where}.band")
        band = tuple(to_si(v, "frequency", field=f"{where}.band", source=src) for v in band)
        if not 0 < band[0] < band[1]:
            raise UserInputError(f"{band}", source=src, field=f"{where}.band", allowed="0 < LOW < HIGH")
        after = to_si(item.get("after", 0.0), "time", field=f"{where}.after", source=src)
        before = to_si(item["before"], "time", field=f"{where}.before", source=src) if "before" in item else math.inf
        if not before > after:
            raise UserInputError(f"before {before:g} s is not after {after:g} s", source=src, field=f"{where}.before")
        check_measurable(band, after, scenario.sample_rate, scenario.t_end, source=src, where=where)
        during = item.get("during", "all")
        if during not in DURING:
            raise UserInputError(f"got {during!r}", source=src, field=f"{where}.during", allowed=", ".join(DURING))
        out.append(FeatureTarget(tid, str(item["scenario"]), quantity, channel, low, high, tolerance, factor, band,
                                 after, during, str(item.get("source", "")), before))
    free = []
    for key, entry in (raw.get("free") or {}).items():
        # TOML reads a dotted key (drive.shaft_stiffness) as nested tables: one level per section
        entries = entry.items() if isinstance(entry, dict) and "range" not in entry else [(None, entry)]
        for name, spec in entries:
            full = f"{key}.{name}" if name else key
            if not isinstance(spec, dict) or set(spec) - FREE_KEYS or not isinstance(spec.get("range"), list) \
                    or len(spec["range"]) != 2:
                raise UserInputError("expected { range = [LOW, HIGH], source = \"…\" }", source=src,
                                     field=f"free.{full}")
            free.append((full, str(spec["range"][0]), str(spec["range"][1]), str(spec.get("source", ""))))
    return Targets(str(raw.get("name", Path(text).stem)), str(raw.get("source", "")), tuple(out), tuple(free))


def series(ds, channel: str) -> np.ndarray:
    """The run's samples of ``VARIABLE.COLUMN`` (a wheel or a motor column)."""
    variable, _, column = channel.partition(".")
    if variable not in ds:
        raise UserInputError(f"channel {channel!r}: the run has no variable {variable!r}", field="target.channel")
    da = ds[variable]
    dim = [d for d in da.dims if d != "time"][0]
    names = [str(v) for v in ds[dim].values]
    if column not in names:
        raise UserInputError(f"channel {channel!r}: the run has no {dim} {column!r}", field="target.channel",
                             allowed=", ".join(names))
    return da.sel({dim: column}).values


def feature(run, target: FeatureTarget) -> float:
    """The value of ``target``'s quantity on ``run`` (a :class:`tractionosc.runs.twin_run.Run`)."""
    from ..signals.spectra import dominant_frequency
    from ..bus.layout import WHEELS
    from .paper import in_turn

    ds = run.ds
    t = ds["time"].values
    keep = (t >= t[0] + target.after) & (t <= t[0] + target.before)
    if target.during == "turn":
        keep &= in_turn(run)
    if not keep.any():
        return float("nan")
    if target.quantity == "peak_frequency":
        fs = 1.0 / float(np.median(np.diff(t)))
        x = series(ds, target.channel)[keep]
        return float(dominant_frequency(x - x.mean(), fs, target.band, df=0.25).frequency)
    variable, _, wheel = target.channel.partition(".")
    if wheel not in WHEELS:
        raise UserInputError(f"channel {target.channel!r}: no wheel {wheel!r}", field="target.channel",
                             allowed=", ".join(WHEELS))
    stat = "rms" if target.quantity == "band_rms_max" else "p2p"
    values = getattr(run.metric, f"{METRIC_VARIABLES[variable]}_{stat}")
    return float(values[keep, WHEELS.index(wheel)].max())


def evaluate(targets: Targets, runs: Mapping[str, Any]) -> list[dict[str, Any]]:
    """Each target's value and residual on ``runs`` (scenario id → run)."""
    rows = []
    for tg in targets.targets:
        value = feature(runs[tg.scenario], tg)
        rows.append({"id": tg.id, "scenario": tg.scenario, "quantity": tg.quantity, "channel": tg.channel,
                     "value": value, "low": tg.low, "high": tg.high, "unit": tg.unit(),
                     "residual": tg.residual(value), "source": tg.source})
    return rows


def scenario_features(args) -> list[float]:
    """One scenario's run and the values of the targets on it (a process-pool task: arguments in one tuple)."""
    sid, targets, overrides, params_file, preset = args
    from ..runs.twin_run import run_one

    run = run_one(sid, overrides, params_file=params_file, preset=preset)
    return [feature(run, tg) for tg in targets]
