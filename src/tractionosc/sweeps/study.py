"""A study: one target varied over a list of cases, and what one case's run reports.

Targets: a bus scenario (a shipped id or a scenario file; cases vary any ``--set`` key of the twin, the
suppression strategies' gains included) or an oscillator run file (belt, traction, braking, … cases vary
``model.*``, ``friction.*``, ``brake.*``, ``initial.*``, ``run.*``; the sweep files of
:mod:`.sweep_file` are read as such a study).

A bus case reports, per driven wheel ``W``: ``band_amplitude_W`` (the largest 1 s band RMS of the wheel torque
after the first second, N·m, in the band of the metric of :mod:`tractionosc.runs.metrics`) and ``zones_W`` (its
zones above 300 N·m for 0.5 s); ``damage_per_km_reducer_W`` and ``damage_per_km_shaft_W`` (Miner's damage per km
of the run's ``[fatigue]`` components, :func:`tractionosc.fatigue.api.run_damage`; NaN on an undriven wheel);
``final_speed_kmh``; ``power_balance_residual``; and from the linearisation at
the operating point of ``at`` seconds (``modes SCENARIO --at T`` gives the same numbers, ``--closed-loop`` as
there): ``drive_damping`` (the smallest damping ratio of the drive-line modes) and ``drive_frequency_hz``
(that mode's frequency). A run-file case reports the statistics of each state over the settled part (mean,
peak to peak, min, max) and the solver's counts, as ``sweep`` always has.

Every row carries ``case``, ``status`` (``ok`` or ``failed``) and ``error`` (the one-line message of a case
whose values the model refuses or whose run fails; the sweep goes on). Rows depend only on the study and the
case number, never on the worker or the executor.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from ..errors import TractionoscError, UserInputError

SETTLE_S = 1.0


@dataclass(frozen=True)
class Study:
    """What is varied and how each case is run (picklable: it travels to every worker)."""

    kind: str
    target: str
    keys: tuple[str, ...]
    cases: tuple[dict, ...]
    sets: dict = field(default_factory=dict)
    t_end: float | None = None
    at: float = 0.0
    closed_loop: bool = False
    params_file: str | None = None
    settle: float = 0.5
    base: dict | None = None
    #: content hashes of everything the rows depend on beyond the manifest's settings (:func:`study_inputs`)
    inputs: dict = field(default_factory=dict)
    #: a run-file study: where every case's run is also written (``case-NNNN.nc``), or None; not part of the
    #: manifest (a side output, not what the rows depend on)
    runs_dir: str | None = None

    def manifest(self) -> dict[str, Any]:
        """What identifies the study in its store (``--resume`` continues only the same study)."""
        return {"kind": self.kind, "target": self.target, "keys": list(self.keys), "cases": list(self.cases),
                "sets": self.sets, "t_end": self.t_end, "at": self.at, "closed_loop": self.closed_loop,
                "params_file": self.params_file, "settle": self.settle, "inputs": self.inputs}


def content_hash(data: bytes | str) -> str:
    """SHA-256 of ``data`` (text as UTF-8), hexadecimal."""
    import hashlib

    return hashlib.sha256(data.encode("utf-8") if isinstance(data, str) else data).hexdigest()


def study_inputs(kind: str, target: str, params_file: str | None = None) -> dict[str, str]:
    """What a study's rows depend on besides its settings, by content: the package version; for a bus study the
    scenario file, the parameters it resolves to (preset, ``--params`` file and its ``base =`` chain) and the
    tyre file; for a run file its text. ``--resume`` refuses a store whose inputs differ, naming them."""
    from .. import __version__

    out = {"tractionosc version": __version__}
    if kind == "bus":
        from ..bus.scenario import load_scenario
        from ..data import tire_path
        from ..params.loader import load_parameters

        scenario = load_scenario(target)
        params = load_parameters(scenario.preset, scenario.overrides, layer=params_file)
        out["scenario file"] = content_hash(scenario.text)
        out["parameters"] = content_hash(params.to_toml())
        out["tyre file"] = content_hash(tire_path(params.values.tire.tir_file).read_bytes())
    else:
        from ..io_utils import read_input

        out["run file"] = content_hash(read_input(target, "toml"))
    return out


def bus_study(target: str, keys: list[str], cases: list[dict], *, sets: Mapping[str, Any] | None = None,
              t_end: float | None = None, at: float = 0.0, closed_loop: bool = False,
              params_file: str | None = None) -> Study:
    """A study of a bus scenario; its keys are checked (a name the parameters lack is an error before any run)."""
    from ..bus.scenario import T_END_MAX, load_scenario
    from ..params.loader import load_parameters

    scenario = load_scenario(target)
    if not math.isfinite(at) or at < 0:
        raise UserInputError(f"--at {at}", field="--at", allowed=">= 0 s")
    if t_end is not None and not (math.isfinite(t_end) and 0 < t_end <= T_END_MAX):  # before any case fails on it
        raise UserInputError(f"--t-end {t_end:g}", field="--t-end", allowed=f"0 < t_end <= {T_END_MAX:g} s")
    end = t_end if t_end is not None else scenario.t_end
    if at > end:
        raise UserInputError(f"--at {at} s is after the run's end ({end:g} s)", field="--at")
    first = {**dict(sets or {}), **(cases[0] if cases else {})}
    load_parameters(scenario.preset, {**scenario.overrides, **first}, layer=params_file)  # names and first values
    if str(target).endswith(".toml"):
        target = str(Path(target).resolve())
    return Study("bus", str(target), tuple(keys), tuple(cases), dict(sets or {}), t_end, float(at), closed_loop,
                 str(Path(params_file).resolve()) if params_file else None,
                 inputs=study_inputs("bus", str(target), params_file))


def run_file_study(path: str | Path, keys: list[str], cases: list[dict], *, settle: float = 0.5,
                   t_end: float | None = None) -> Study:
    """A study of an oscillator run file; every case is built (validated) before any run, as ``sweep`` does."""
    from ..params.loader import read_toml

    base = read_toml(path)
    if t_end is not None:
        base = dict(base, run={**base.get("run", {}), "t_end": t_end})
    study = Study("run-file", str(Path(path).resolve()), tuple(keys), tuple(cases), {}, t_end, 0.0, False, None,
                  float(settle), base, inputs=study_inputs("run-file", str(Path(path).resolve())))
    for i in range(len(cases)):
        _run_file_config(study, i)
    return study


def sweep_file_study(plan, t_end: float | None = None) -> Study:
    """The study of a sweep file's plan (:func:`.sweep_file.load_sweep`): its base run, its cases, its settling
    fraction; ``t_end`` replaces the base run's end. A file's plan is hashed by its base file's text, as
    :func:`run_file_study` does, a plan built in memory by the base's canonical JSON."""
    import json

    keys = tuple(dict.fromkeys(k for c in plan.cases for k in c))
    base = plan.base if t_end is None else dict(plan.base, run={**plan.base.get("run", {}), "t_end": t_end})
    if Path(plan.base_path).is_file():
        target = str(Path(plan.base_path).resolve())
        inputs = study_inputs("run-file", target)
    else:
        from .. import __version__

        target = plan.base_path
        inputs = {"tractionosc version": __version__,
                  "run": content_hash(json.dumps(plan.base, sort_keys=True, default=str))}
    return Study("run-file", target, keys, tuple(dict(c) for c in plan.cases), {}, t_end, 0.0, False, None,
                 float(plan.settle), base, inputs=inputs)


def _run_file_config(study: Study, index: int):
    from ..simulate.config import build_simulation
    from .sweep_file import apply_case

    data = apply_case(study.base, study.cases[index], study.target, index)
    try:
        return build_simulation(data, source=study.target)
    except UserInputError as exc:
        label = ", ".join(f"{k} = {v}" for k, v in study.cases[index].items())
        raise UserInputError(f"case {index} ({label}): {exc.message}", source=study.target, field=exc.field,
                             allowed=exc.allowed) from None


def evaluate_case(study: Study, index: int) -> dict[str, Any]:
    """The row of case ``index`` (see the module docstring); a refused value or failed run is a failed row."""
    from threadpoolctl import threadpool_limits

    case = study.cases[index]
    row: dict[str, Any] = {"case": index, "status": "ok", "error": ""}
    row.update(case)
    try:
        # one BLAS thread: the linearisation's LAPACK calls leave OpenBLAS threads spinning, which took the core
        # from the other worker's compiled run (0.14 -> 0.19 s a bus case with two workers; 0.144 s with this)
        with threadpool_limits(limits=1):
            row.update(_bus_row(study, case) if study.kind == "bus" else _run_file_row(study, index))
    except (TractionoscError, ArithmeticError, ValueError, np.linalg.LinAlgError) as exc:
        # a bad combination of values, or a run the solver cannot finish: recorded, and the sweep goes on
        message = exc.one_line() if isinstance(exc, UserInputError) else f"{type(exc).__name__}: {exc}"
        row.update(status="failed", error=" ".join(str(message).split()))
    return row


def _bus_row(study: Study, case: Mapping[str, Any]) -> dict[str, Any]:
    from ..bus.layout import WHEELS
    from ..runs.metrics import drive_band, oscillation_metric
    from ..bus.modes import drive_line_modes, modes
    from ..runs.columns import driven_columns
    from ..bus.twin import BusTwin
    from ..fatigue.api import RUN_COMPONENTS, run_damage

    start = time.perf_counter()
    overrides = {**study.sets, **case}
    twin = BusTwin.from_scenario(study.target, overrides=overrides, t_end=study.t_end, params_file=study.params_file)
    band_modes = modes(twin, 0.0, closed_loop=True)  # the metric's band, as the report's runs take it
    # the operating point of the scenario as `modes` builds it: a shorter run has a shorter road, another profile
    linear = twin if study.t_end is None else BusTwin.from_scenario(study.target, overrides=overrides,
                                                                    params_file=study.params_file)
    stated = modes(linear, study.at, closed_loop=study.closed_loop)
    ds = twin.run()
    metric = oscillation_metric(ds, drive_band(band_modes, twin.p))
    live = metric.time >= metric.time[0] + SETTLE_S
    driven = set(driven_columns(ds))
    out: dict[str, Any] = {}
    for w, name in enumerate(WHEELS):
        amplitude = float(metric.torque_rms[live, w].max()) if w in driven and live.any() else math.nan
        out[f"band_amplitude_{name}"] = amplitude
        out[f"zones_{name}"] = sum(z.wheel == name for z in metric.zones) if w in driven else 0
    damage = run_damage(ds, dict(twin.params.values.fatigue))
    for name in WHEELS:
        for component in RUN_COMPONENTS:
            out[f"damage_per_km_{component}_{name}"] = damage.get(name, {}).get(component, math.nan)
    line = drive_line_modes(stated)
    weakest = min(line, key=lambda m: m.damping_ratio) if line else None
    out.update(final_speed_kmh=float(ds["vx"].values[-1] * 3.6),
               power_balance_residual=float(ds.attrs["power_balance_residual"]),
               drive_damping=weakest.damping_ratio if weakest else math.nan,
               drive_frequency_hz=weakest.frequency_hz if weakest else math.nan,
               wall_seconds=time.perf_counter() - start)
    return out


def _run_file_row(study: Study, index: int) -> dict[str, Any]:
    from ..simulate.statistics import settled_statistics

    cfg = _run_file_config(study, index)
    runs = Path(study.runs_dir) if study.runs_dir else None
    return settled_statistics(cfg, study.settle, runs, f"case-{index:04d}", f"{study.target} case {index}")


def warm_up(study: Study) -> None:
    """Compile here what every case of ``study`` runs, before workers are forked from this process (they then
    inherit it instead of each compiling it): a run-file study's model, its stuck and slipping variants for an
    exact stick-slip run. A bus study's twin is compiled by its first case (nothing here)."""
    if study.kind != "run-file" or not study.cases:
        return
    from ..simulate.statistics import shared_model

    cfg = _run_file_config(study, 0)
    model = shared_model(cfg)
    model.compile("smooth")
    if model.has_stiction and cfg.settings.stick_slip == "exact":
        model.compile("slip")
        model.compile("stuck")
