"""Calibrate the twin to a road test (issue 12): fit its uncertain parameters to a recording's spectra, or
(:func:`calibrate_targets`) to the features a report states (:mod:`tractionosc.studies.targets`).

The road under a test drive is never the twin's road, so the fit does not compare histories sample by sample.
It compares, channel by channel (the channel map's roles ``wheel_torque.W``, ``wheel_speed.W``,
``rotor_speed.M``), the **shape of the power spectrum in the drive's band**: the Welch PSD (Hann, 50 %
overlap, Δf 0.25 Hz, after the first ``settle`` s) on a fixed grid of the band, as ``log10`` with its mean over
the band removed. The shape holds the drive line's modal frequencies and damping (where its peaks are, how
wide); removing the mean takes out the level, which depends on the road's roughness and on the sensor's
scale and unit (a wheel speed logged in km/h as a circumferential speed has the shape of the twin's rad/s).
The residual vector is the difference of the shapes, each channel's divided by the square root of its bins.

Free parameters (``KEY[=LOW:HIGH]``, any float ``--set`` key, units allowed; default range ½× to 2× the
starting value) are fitted in ``ln`` of their value with SciPy's ``least_squares`` (trust-region reflective,
bounds in the parameters' units, finite-difference Jacobian with a 2 % step: an adaptive integration's
output is smooth only to its tolerance, so the step is well above it).

Identifiability, from the Jacobian J at the optimum (``ln`` parameters). The misfit has two parts: noise, with
the residual variance ``s² = 2 cost / (m − n)``, and the road — the recording's road and the twin's are two
different draws, so their spectral shapes differ even at the true values, and that difference is correlated
across bins and channels. It is measured, not assumed: the fitted twin is run on six other road profiles
(:data:`ROAD_SEEDS`), the scatter of its residuals gives their covariance Σ_road, and the parameters'
covariance is ``s² (JᵀJ)⁺ + (JᵀJ)⁺ Jᵀ (2 Σ_road) J (JᵀJ)⁺`` (sandwich form). Without the road term the standard
errors were 2.5–3× smaller than the errors of recoveries on four roads (docs/validation-bus.md). Standard error
``value · σ_ln`` (delta method), and the correlations. A parameter is reported ``identifiable: false`` with the reason when its column of J is below
1e-3 of the largest (the objective does not see it), when it is correlated with another beyond 0.95 (only
their combination is determined), or when its standard error exceeds half its value.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Mapping, Sequence

import numpy as np

from .. import checks
from ..errors import UserInputError

#: Default band of the drive's modes (Hz): the metric band of the preset, 3.0–14.8 Hz, widened a little.
BAND = (2.0, 20.0)
SETTLE = 1.0
DF = 0.25
#: A column of the Jacobian below this fraction of the largest: the objective does not see the parameter.
NO_INFLUENCE = 1e-3
MAX_CORRELATION = 0.95
MAX_RELATIVE_ERROR = 0.5
#: The roles a recording may give and where the twin's dataset holds them.
ROLE_VARIABLES = {"wheel_torque": ("wheel_torque", "wheel"), "wheel_speed": ("wheel_speed", "wheel"),
                  "rotor_speed": ("rotor_speed", "motor")}


@dataclass(frozen=True)
class FreeParameter:
    """A parameter the fit may move: its key, starting value and bounds (SI) and unit label."""

    key: str
    initial: float
    low: float
    high: float
    unit: str = ""


def _field_kind(key: str, params) -> tuple[str, Any]:
    from ..params.fields import kind_of

    section, _, name = key.partition(".")
    model = getattr(params.values, section, None)
    if model is None or "." in name or name not in type(model).model_fields:
        raise UserInputError(f"unknown parameter {key!r}", field="--free",
                             allowed="a key of `tractionosc params show` (section.name)")
    info = type(model).model_fields[name]
    value = getattr(model, name)
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise UserInputError(f"{key} is not a number", field="--free", allowed="a numeric parameter")
    return kind_of(info) or "dimensionless", value


def parse_free(items: Sequence[str], params) -> list[FreeParameter]:
    """``KEY`` or ``KEY=LOW:HIGH`` (units allowed) → free parameters, checked against the parameter set."""
    from ..units import to_si, unit_label

    out, seen = [], set()
    if not items:
        raise UserInputError("no parameter to fit", field="--free", allowed="one or more KEY[=LOW:HIGH]")
    for item in items:
        key, _, rng = item.partition("=")
        key = key.strip()
        if key in seen:
            raise UserInputError(f"{key} given twice", field="--free")
        seen.add(key)
        kind, value = _field_kind(key, params)
        initial = float(value)
        if rng:
            lo_text, sep, hi_text = rng.partition(":")
            if not sep:
                raise UserInputError(f"{item!r}: expected KEY=LOW:HIGH", field="--free")
            low = to_si(lo_text.strip(), kind, field=f"--free {key}")
            high = to_si(hi_text.strip(), kind, field=f"--free {key}")
        else:
            low, high = initial / 2.0, initial * 2.0
        if not (math.isfinite(low) and math.isfinite(high) and 0 < low < high):
            raise UserInputError(f"range {low:g}…{high:g}", field=f"--free {key}",
                                 allowed="0 < LOW < HIGH (the fit works in the logarithm of the value)")
        if not low <= initial <= high:
            initial = min(high, max(low, initial))
        out.append(FreeParameter(key, initial, low, high, unit_label(kind) if kind != "dimensionless" else ""))
    return out


def shape(x: np.ndarray, fs: float, grid: np.ndarray) -> np.ndarray:
    """The spectral shape of ``x`` on ``grid``: log10 of its Welch PSD there, its mean over the grid removed."""
    from ..signals.spectra import welch

    psd = welch(np.asarray(x, float) - np.mean(x), fs, df=DF)
    p = np.interp(grid, psd.f, psd.p)
    lp = np.log10(np.maximum(p, 1e-300))
    return lp - lp.mean()


def twin_series(ds, channel: str) -> tuple[np.ndarray, float]:
    """The twin's series of a recording's channel name (``role.WHEEL`` / ``role.MOTOR``) and its rate."""
    role, _, where = channel.partition(".")
    if role not in ROLE_VARIABLES:
        raise UserInputError(f"channel {channel!r}: the twin has no such role", field="--map",
                             allowed=", ".join(f"{r}.<wheel>" for r in ROLE_VARIABLES))
    variable, dim = ROLE_VARIABLES[role]
    names = [str(v) for v in ds[dim].values]
    if where not in names:
        raise UserInputError(f"channel {channel!r}: the twin has no {dim} {where!r}", field="--map",
                             allowed=", ".join(names))
    t = ds["time"].values
    return ds[variable].sel({dim: where}).values, 1.0 / float(np.median(np.diff(t)))


@dataclass
class Target:
    """What the fit reproduces: each channel's spectral shape on the band's grid."""

    channels: list[str]
    grid: np.ndarray
    shapes: dict[str, np.ndarray]
    band: tuple[float, float]
    settle: float
    source: str = ""


def target_from_recording(path, *, channel_map=None, dbc=None, band=BAND, settle=SETTLE) -> Target:
    """The spectral shapes of a recording's mapped channels (those the twin has)."""
    from ..signals.api import load, uniform

    rec = load(path, dbc=dbc, channel_map=channel_map)
    names = [c for c in rec.names if c.partition(".")[0] in ROLE_VARIABLES]
    if not names:
        raise UserInputError("the recording holds no channel the twin has", source=str(path),
                             allowed="channels mapped to " + ", ".join(f"{r}.<wheel>" for r in ROLE_VARIABLES)
                             + " (--map)")
    grid = np.arange(band[0], band[1] + 1e-9, DF)
    shapes = {}
    for name in names:
        t, x, fs = uniform(rec, name)
        keep = t >= t[0] + settle
        if band[1] >= fs / 2:
            raise UserInputError(f"channel {name}: band up to {band[1]:g} Hz at {fs:g} Hz sampling",
                                 source=str(path), allowed="a band below the Nyquist frequency")
        shapes[name] = shape(x[keep], fs, grid)
    return Target(names, grid, shapes, band, settle, str(path))


def twin_shapes(ds, target: Target) -> dict[str, np.ndarray]:
    """The twin run's spectral shapes of the target's channels, on its grid."""
    t = ds["time"].values
    keep = t >= t[0] + target.settle
    out = {}
    for name in target.channels:
        x, fs = twin_series(ds, name)
        out[name] = shape(x[keep], fs, target.grid)
    return out


def residuals(ds, target: Target) -> np.ndarray:
    """Twin minus recording, shape by shape, each divided by √(bins)."""
    shapes = twin_shapes(ds, target)
    return np.concatenate([(shapes[n] - target.shapes[n]) / math.sqrt(target.grid.size) for n in target.channels])


@dataclass
class Fit:
    """The result of :func:`calibrate`."""

    parameters: list[dict[str, Any]]
    cost_initial: float
    cost_final: float
    evaluations: int
    objective: str
    channels: list[str]
    correlations: list[list[float]] = field(default_factory=list)
    sensitivity: list[dict[str, Any]] = field(default_factory=list)
    #: targets fits only: each target's residual (in tolerances) at the initial and the fitted values
    targets: list[dict[str, Any]] = field(default_factory=list)

    def as_dict(self) -> dict[str, Any]:
        """The JSON of ``tractionosc calibrate``."""
        out = {"parameters": self.parameters, "cost_initial": self.cost_initial, "cost_final": self.cost_final,
               "evaluations": self.evaluations, "objective": self.objective, "channels": self.channels,
               "correlations": self.correlations}
        if self.sensitivity:
            out["sensitivity"] = self.sensitivity
        if self.targets:
            out["targets"] = self.targets
        return out


def identifiability(J: np.ndarray, cost: float, free: list[FreeParameter], values: np.ndarray,
                    road_deviations: np.ndarray | None = None, *, sigma_known: bool = False):
    """Standard errors, correlations and the identifiable flag with its reason (see the module docstring);
    ``road_deviations`` (rows: the fitted twin's residuals on other road profiles, their mean removed) adds the
    road-to-road scatter of the shapes to the covariance (sandwich form). ``sigma_known``: the residuals are
    already in units of their standard deviation (targets with tolerances), so ``s² = 1``."""
    m, n = J.shape
    s2 = 1.0 if sigma_known or m <= n else 2.0 * cost / (m - n)
    norms = np.linalg.norm(J, axis=0)
    inverse = np.linalg.pinv(J.T @ J, rcond=1e-12)
    cov = s2 * inverse
    if road_deviations is not None and len(road_deviations) > 1:
        # the recording's road and the twin's are two draws: the residual's road part has twice the scatter
        sigma_road = 2.0 * road_deviations.T @ road_deviations / (len(road_deviations) - 1)
        cov = cov + inverse @ J.T @ sigma_road @ J @ inverse
    sigma = np.sqrt(np.maximum(np.diag(cov), 0.0))
    with np.errstate(invalid="ignore", divide="ignore"):
        corr = cov / np.outer(sigma, sigma)
    corr = np.where(np.isfinite(corr), corr, 0.0)
    rows = []
    top = norms.max() if norms.size else 0.0
    for i, p in enumerate(free):
        reason = ""
        if top == 0 or norms[i] < NO_INFLUENCE * top:
            seen_by = "targets do" if sigma_known else "recording's spectra do"
            reason = (f"the {seen_by} not change with it (|∂r/∂ln p| = {norms[i]:.2g}, "
                      f"{norms[i] / top if top else 0:.1e} of the largest)")
        else:
            others = [(abs(corr[i, j]), j) for j in range(n) if j != i and norms[j] >= NO_INFLUENCE * top]
            worst, j = max(others) if others else (0.0, -1)
            if worst > MAX_CORRELATION:
                reason = (f"correlated with {free[j].key} (r = {corr[i, j]:+.3f}): only their combination is "
                          "determined")
            elif sigma[i] > MAX_RELATIVE_ERROR:
                reason = f"standard error {100 * sigma[i]:.0f} % of the value"
        stderr = float(values[i] * sigma[i]) if "not change with it" not in reason else None
        rows.append({"stderr": stderr, "identifiable": not reason, "reason": reason})
    return rows, corr.tolist()


def calibrate(recording, scenario: str, free_items: Sequence[str], *, channel_map=None, dbc=None,
              overrides: Mapping[str, Any] | None = None, params_file: str | None = None, t_end: float | None = None,
              band=BAND, max_evaluations: int = 60, explain: bool = False,
              progress: Callable[[int, float], None] | None = None) -> Fit:
    """Fit ``free_items`` of the twin of ``scenario`` to the recording's spectral shapes (module docstring)."""
    from scipy.optimize import least_squares

    from ..params import load_parameters
    from ..bus.scenario import load_scenario
    from ..bus.twin import BusTwin

    sc = load_scenario(scenario)
    params = load_parameters(sc.preset, {**sc.overrides, **dict(overrides or {})}, layer=params_file)
    free = parse_free(free_items, params)
    target = target_from_recording(recording, channel_map=channel_map, dbc=dbc, band=band)
    count = [0]

    def run(z):
        values = np.exp(z)
        twin = BusTwin.from_scenario(sc, overrides={**dict(overrides or {}),
                                                    **{p.key: float(v) for p, v in zip(free, values)}}, t_end=t_end,
                                     params_file=params_file)
        return twin.run()

    def fun(z):
        count[0] += 1
        r = residuals(run(z), target)
        if progress:
            progress(count[0], 0.5 * float(r @ r))
        return r

    z0 = np.log([p.initial for p in free])
    lo, hi = np.log([p.low for p in free]), np.log([p.high for p in free])
    r0 = fun(z0)
    sol = least_squares(fun, z0, bounds=(lo, hi), diff_step=0.02, x_scale=1.0, max_nfev=max_evaluations,
                        method="trf")
    values = np.exp(sol.x)
    deviations = road_scatter(sc, free, values, target, overrides, t_end, params_file)
    flags, corr = identifiability(sol.jac, float(sol.cost), free, values, deviations)
    parameters = []
    for p, v, f in zip(free, values, flags):
        parameters.append({"key": p.key, "value": float(v), "unit": p.unit, "initial": p.initial, "low": p.low,
                           "high": p.high, **f})
    fit = Fit(parameters, 0.5 * float(r0 @ r0), float(sol.cost), count[0],
              f"spectral shape (log10 PSD, mean removed) in {band[0]:g}–{band[1]:g} Hz after {target.settle:g} s",
              target.channels, corr)
    if explain:
        fit.sensitivity = sensitivity(run, sol.x, free, target)
    return fit


def calibrate_targets(targets_file, free_items: Sequence[str] | None = None, *,
                      overrides: Mapping[str, Any] | None = None, params_file: str | None = None,
                      preset: str | None = None, max_evaluations: int = 120, workers: int = 2,
                      progress: Callable[[int, float], None] | None = None) -> Fit:
    """Fit ``free_items`` (default: the targets file's ``[free]`` table) so that the twin's runs meet a targets
    file's reported features (:mod:`tractionosc.studies.targets`).

    Features such as a PSD's dominant frequency jump from one peak to another as parameters move, so a
    gradient method started from the prior stalls on a plateau. The search is SciPy's DIRECT (``direct``,
    locally biased: deterministic, bound-constrained, derivative-free, it divides the box in ``ln`` of the
    parameters and samples the most promising parts) on the sum of squared residuals, within
    ``max_evaluations`` evaluations; each evaluation runs the targets' scenarios, spread over ``workers``
    processes. The Jacobian for the standard errors is then a forward difference (5 % steps) at the optimum;
    residuals are in tolerances, so the covariance is ``(JᵀJ)⁺`` (``sigma_known``). A target that sits on a
    plateau of its feature has a zero row: it does not inform the errors."""
    from scipy.optimize import direct

    from ..params import load_parameters
    from ..bus.scenario import load_scenario
    from .targets import load_targets, scenario_features

    tg = load_targets(targets_file)
    items = list(free_items or tg.free_items())
    if not items:
        raise UserInputError("no parameter to fit", field="--free",
                             allowed="one or more KEY[=LOW:HIGH], or a [free] table in the targets file")
    first = load_scenario(tg.scenarios()[0])
    params = load_parameters(preset or first.preset, {**first.overrides, **dict(overrides or {})}, layer=params_file)
    free = parse_free(items, params)
    by_scenario = {sid: [t for t in tg.targets if t.scenario == sid] for sid in tg.scenarios()}
    count = [0]
    best = [math.inf]
    pool = None
    if workers > 1 and len(by_scenario) > 1:
        from concurrent.futures import ProcessPoolExecutor

        pool = ProcessPoolExecutor(min(workers, len(by_scenario)))

    def fun(z):
        count[0] += 1
        ov = {**dict(overrides or {}), **{p.key: float(v) for p, v in zip(free, np.exp(z))}}
        tasks = [(sid, ts, ov, params_file, preset) for sid, ts in by_scenario.items()]
        values = list(pool.map(scenario_features, tasks)) if pool else [scenario_features(a) for a in tasks]
        # residuals in the file's order of targets (fit.targets and the JSON's channels name them in that order)
        found = {t.id: v for ts, vals in zip(by_scenario.values(), values) for t, v in zip(ts, vals)}
        r = np.array([t.residual(found[t.id]) for t in tg.targets])
        best[0] = min(best[0], 0.5 * float(r @ r))
        if progress:
            progress(count[0], best[0])
        return r

    try:
        z0 = np.log([p.initial for p in free])
        lo, hi = np.log([p.low for p in free]), np.log([p.high for p in free])
        cache: dict[bytes, np.ndarray] = {}

        def cost(z):
            key = np.asarray(z, float).tobytes()
            if key not in cache:
                cache[key] = fun(np.asarray(z, float))
            r = cache[key]
            return 0.5 * float(r @ r)

        cost(z0)
        r0 = cache[z0.tobytes()]
        sol = direct(cost, list(zip(lo, hi)), maxfun=max_evaluations, locally_biased=True)
        z = np.asarray(sol.x, float)
        if cost(z0) < cost(z):  # DIRECT never samples the prior itself: keep it if nothing beat it
            z = z0
        r_opt = cache[z.tobytes()]
        step = 0.05
        J = np.empty((r_opt.size, len(free)))
        for i in range(len(free)):
            zz = z.copy()
            zz[i] = zz[i] + step if zz[i] + step <= hi[i] else zz[i] - step
            J[:, i] = (fun(zz) - r_opt) / (zz[i] - z[i])
    finally:
        if pool is not None:
            pool.shutdown()
    values = np.exp(z)
    final = 0.5 * float(r_opt @ r_opt)
    flags, corr = identifiability(J, final, free, values, sigma_known=True)
    parameters = [{"key": p.key, "value": float(v), "unit": p.unit, "initial": p.initial, "low": p.low,
                   "high": p.high, **f} for p, v, f in zip(free, values, flags)]
    fit = Fit(parameters, 0.5 * float(r0 @ r0), final, count[0],
              f"reported features of {tg.name} ({len(tg.targets)} targets in {len(by_scenario)} scenarios; "
              "residuals in tolerances)", [t.id for t in tg.targets], corr)
    fit.targets = [{"id": t.id, "residual_initial": float(a), "residual_final": float(b)}
                   for t, a, b in zip(tg.targets, r0, r_opt)]
    return fit


def fit(recording=None, *, targets=None, scenario: str | None = None, free: Sequence[str] = (), channel_map=None,
        dbc=None, overrides: Mapping[str, Any] | None = None, params_file: str | None = None,
        t_end: float | None = None, band=None, max_evaluations: int = 0, explain: bool = False,
        progress: Callable[[int, float], None] | None = None) -> Fit:
    """One entry for both fits, with every check of what goes with what (``tractionosc calibrate`` is this):
    a ``recording`` with its ``scenario`` and at least one ``free`` parameter (:func:`calibrate`), or ``targets``
    (:func:`calibrate_targets`; each target names its own scenario, so the recording's settings are refused).
    ``max_evaluations`` 0 takes the default budget (60 runs for a recording, 300 for targets); ``band`` None the
    default :data:`BAND`. Errors name the command line's options."""
    check_fit(recording, targets=targets, scenario=scenario, free=free, channel_map=channel_map, dbc=dbc,
              t_end=t_end, band=band, max_evaluations=max_evaluations, explain=explain)
    if targets is not None:
        return calibrate_targets(targets, list(free), overrides=overrides, params_file=params_file,
                                 max_evaluations=max_evaluations or 300, progress=progress)
    return calibrate(recording, scenario, list(free), channel_map=channel_map, dbc=dbc, overrides=overrides,
                     params_file=params_file, t_end=t_end, band=band or BAND, explain=explain,
                     max_evaluations=max_evaluations or 60, progress=progress)


def check_fit(recording=None, *, targets=None, scenario=None, free: Sequence[str] = (), channel_map=None, dbc=None,
              t_end=None, band=None, max_evaluations: int = 0, explain: bool = False, **_: Any) -> None:
    """:func:`fit`'s checks of its settings alone (before any file is read or run is made)."""
    if (recording is None) == (targets is None):
        raise UserInputError("give a RECORDING or --targets, not both" if recording is not None else "nothing to fit to",
                             field="RECORDING", allowed="a recording file, or --targets NAME_OR_FILE")
    if targets is not None:
        for given, name in ((scenario, "--scenario"), (channel_map, "--map"), (dbc, "--dbc"), (t_end, "--t-end"),
                            (band, "--band"), (explain or None, "--explain")):
            if given is not None:
                raise UserInputError("applies to a recording, not to --targets (each target names its scenario)",
                                     field=name)
    elif scenario is None or not free:
        raise UserInputError("a recording needs --scenario and at least one --free",
                             field="--scenario" if scenario is None else "--free")
    if isinstance(max_evaluations, bool) or not isinstance(max_evaluations, int) or max_evaluations < 0 \
            or max_evaluations == 1:
        raise UserInputError(f"got {max_evaluations}", field="--max-evaluations", allowed="an integer >= 2")
    checks.positive_time(t_end)
    checks.band(band)


#: The road profiles (``road.seed``) the fitted twin is run on to measure how much the spectral shapes scatter
#: from one road to another: the part of the misfit no parameter can remove.
ROAD_SEEDS = (101, 102, 103, 104, 105, 106)


def road_scatter(sc, free: list[FreeParameter], values: np.ndarray, target: Target, overrides, t_end,
                 params_file=None) -> np.ndarray:
    """The fitted twin's residuals on :data:`ROAD_SEEDS`, their mean removed (rows: seeds)."""
    from ..bus.twin import BusTwin

    rows = []
    for seed in ROAD_SEEDS:
        twin = BusTwin.from_scenario(sc, overrides={**dict(overrides or {}), "road.seed": seed,
                                                    **{p.key: float(v) for p, v in zip(free, values)}}, t_end=t_end,
                                     params_file=params_file)
        rows.append(residuals(twin.run(), target))
    rows = np.array(rows)
    return rows - rows.mean(axis=0)


def sensitivity(run, z: np.ndarray, free: list[FreeParameter], target: Target, step: float = 0.1):
    """Which parameter moves which spectral feature: the dominant frequency (Hz) and the RMS in the band
    (relative) of each channel for a 10 % increase of each parameter from the optimum."""
    from ..signals.spectra import dominant_frequency, welch

    def features(ds):
        t = ds["time"].values
        keep = t >= t[0] + target.settle
        out = {}
        for name in target.channels:
            x, fs = twin_series(ds, name)
            xs = x[keep] - x[keep].mean()
            psd = welch(xs, fs, df=DF)
            f, p = psd.band(*target.band)
            out[name] = (dominant_frequency(xs, fs, target.band, psd=psd).frequency,
                         float(np.sqrt(np.trapezoid(p, f))))
        return out

    base = features(run(z))
    rows = []
    for i, p in enumerate(free):
        zz = z.copy()
        zz[i] += math.log1p(step)
        moved = features(run(zz))
        for name in target.channels:
            rows.append({"parameter": p.key, "channel": name,
                         "peak_shift_hz": moved[name][0] - base[name][0],
                         "rms_change": moved[name][1] / base[name][1] - 1.0 if base[name][1] else float("nan")})
    return rows


def fitted_toml(fit: Fit, recording: str) -> str:
    """A parameter file (TOML, for ``--params``) of the identifiable fitted values, with units and their source;
    the others are listed in comments with the reason."""
    import json

    import tomlkit

    # every text a user chose (file names, keys, reasons quoting them) reaches the file through tomlkit's
    # escaping, or into a comment as it is only if it is printable on one line (else JSON-quoted): a name
    # holding a newline and "[road]" stays one comment
    def said(text: str) -> str:
        return text if text.isprintable() else json.dumps(text)

    doc = tomlkit.document()
    doc.add(tomlkit.comment(f"written by tractionosc calibrate from {said(Path(recording).name)}"))
    for p in fit.parameters:
        if not p["identifiable"]:
            doc.add(tomlkit.comment(f"{said(p['key'])} left out, not identifiable: {said(p['reason'])}"))
    for p in fit.parameters:
        if not p["identifiable"]:
            continue
        section, key = p["key"].split(".", 1)
        unit = p["unit"].replace("·", "*").replace("²", "**2").replace("³", "**3")
        value = f"{p['value']:.6g} {unit}" if unit else float(f"{p['value']:.6g}")
        source = (f"identified by calibrate from {Path(recording).name}: {fit.objective}, residual "
                  f"{fit.cost_final:.3g} (initial {fit.cost_initial:.3g}), standard error {p['stderr']:.3g}")
        if section not in doc:
            doc.add(section, tomlkit.table())
        entry = tomlkit.inline_table()
        entry.update({"value": value, "source": source})
        doc[section][key] = entry
    return tomlkit.dumps(doc)
