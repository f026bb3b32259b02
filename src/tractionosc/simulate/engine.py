"""Running a model: solver choice, the exact stick-slip switch, outputs, result as xarray.

:func:`simulate` integrates a :class:`~tractionosc.models.SymbolicModel` from given initial states
with the settings of a :class:`RunSettings` and returns an ``xarray.Dataset`` (see
:mod:`.results`). For models whose friction law has stiction and ``stick_slip="exact"`` the run is
a sequence of compiled segments in the *slip* variant (kinetic force, slip direction fixed) and the
*stuck* variant (the contact moves with its counterpart, F = F_req), switched at located events:

* slipping → ``w`` reaches 0: stick if ``|F_req| <= R1``, else keep slipping the other way;
* stuck → ``|F_req|`` reaches ``R1``: slip in the direction the kinetic force then takes.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Mapping

import numpy as np
import sympy as sp

from ..errors import UserInputError
from ..integrators import METHODS
from ..models.base import T, SymbolicModel
from .solvers import SolverError, check_solver, failure_message, fixed_step, run_segment

STICK_SLIP_MODES = ("exact", "regularised")


@dataclass(frozen=True)
class RunSettings:
    t_end: float
    sample_rate: float = 1000.0
    rtol: float = 1e-8
    atol: float = 1e-10
    solver: str = "auto"
    max_step: float = math.inf
    step: float | None = None  # fixed step of rk4 (default: a quarter of the sample interval)
    stick_slip: str = "exact"
    max_steps: int = 50_000_000

    def __post_init__(self) -> None:
        checks = [("t_end", self.t_end > 0, "> 0"), ("sample_rate", self.sample_rate > 0, "> 0"),
                  ("rtol", 1e-14 <= self.rtol < 1, "1e-14 <= rtol < 1"), ("atol", self.atol > 0, "> 0"),
                  ("max_step", self.max_step > 0, "> 0"), ("max_steps", self.max_steps > 0, "> 0")]
        for name, ok, allowed in checks:
            if not ok:
                raise UserInputError(f"{name} = {getattr(self, name)!r} is out of range", field=f"run.{name}",
                                     allowed=allowed)
        if self.step is not None and not self.step > 0:
            raise UserInputError(f"step = {self.step!r} is out of range", field="run.step", allowed="> 0")
        check_solver(self.solver)
        if self.stick_slip not in STICK_SLIP_MODES:
            raise UserInputError(f"unknown stick_slip {self.stick_slip!r}", field="run.stick_slip",
                                 allowed=", ".join(STICK_SLIP_MODES))
        if self.t_end * self.sample_rate > 5e7:
            raise UserInputError(f"{self.t_end * self.sample_rate:.3g} samples requested", field="run.sample_rate",
                                 allowed="t_end * sample_rate <= 5e7")


@dataclass
class RunRecord:
    """What the engine did, for the result's metadata."""

    solver: str
    variants: list[str] = field(default_factory=list)
    segments: list[tuple[int, int, str, float]] = field(default_factory=list)  # (k0, k1, variant, slip dir)
    switches: list[tuple[float, str]] = field(default_factory=list)  # (t, "stick"/"slip+"/"slip-")
    events: list[tuple[float, str]] = field(default_factory=list)
    stats: np.ndarray = field(default_factory=lambda: np.zeros(4, dtype=np.int64))
    wall_seconds: float = 0.0
    t_final: float = 0.0
    y_final: np.ndarray | None = None
    terminated_by: str | None = None


def choose_solver(model: SymbolicModel, settings: RunSettings) -> str:
    """The solver for ``auto``: the table's stiff method (Rosenbrock) for models whose law says they are stiff
    (LuGre) and for regularised stiction, Dormand–Prince otherwise."""
    if settings.solver != "auto":
        return settings.solver
    stiff = model.stiff or (model.has_stiction and settings.stick_slip == "regularised")
    return next(m.name for m in METHODS if m.stiff) if stiff else "dopri5"


def simulate(model: SymbolicModel, initial: Mapping[str, float] | np.ndarray, settings: RunSettings,
             parameters: Mapping[str, float] | None = None):
    """Integrate ``model`` and return the results ``xarray.Dataset`` (states, outputs, ``stuck``)."""
    from .results import to_dataset

    y0 = initial if isinstance(initial, np.ndarray) else model.initial_vector(initial)
    p = model.parameter_vector(parameters)
    samples, t_out, y_out, record, stuck = run(model, y0, p, settings)
    return to_dataset(model, p, t_out[:samples], y_out[:samples], stuck[:samples] if stuck is not None else None,
                      record, settings)


#: A run of more output samples than this integrates span by span, so that Ctrl-C and SIGTERM, held while
#: compiled code runs, act within a second. Shorter runs are one span, exactly as before.
SPAN_SAMPLES = 2_000_000
#: The span of a longer run: 2,000,000 samples took 0.25 s of the belt oscillator on one machine and 0.9–1.4 s on
#: a slow or loaded one, too long to answer a signal within two seconds; a fixed count (not a wall time) keeps
#: a run's result the same on every machine.
LONG_RUN_SPAN_SAMPLES = 250_000
#: The most values a run's result may hold (samples × (states + time)), as for the bus twin: 2 GB of doubles.
MAX_RESULT_VALUES = 250_000_000


def run(model: SymbolicModel, y0: np.ndarray, p: np.ndarray, settings: RunSettings):
    """The raw run: ``(n_samples, t, y, record, stuck_flags or None)``."""
    start = time.perf_counter()
    n_samples = int(math.floor(settings.t_end * settings.sample_rate + 1e-9)) + 1
    values = n_samples * (len(model.state_names) + 1)
    if values > MAX_RESULT_VALUES:  # before any allocation (a 50-state system at 4.9e7 samples asked for 18 GiB)
        raise UserInputError(f"{n_samples:.3g} samples × {len(model.state_names) + 1} values = {values:.3g} values "
                             f"({values * 8 / 2**30:.0f} GiB)", field="run.sample_rate",
                             allowed=f"at most {MAX_RESULT_VALUES:.3g} values: a lower sample_rate or a shorter t_end")
    method = choose_solver(model, settings)
    dt = 1.0 / settings.sample_rate
    out_t = np.empty(n_samples)
    out_y = np.empty((n_samples, len(model.state_names)))
    step = settings.step if settings.step is not None else dt / 4.0
    fixed = fixed_step(method, step)
    record = RunRecord(solver=method)
    exact = model.has_stiction and settings.stick_slip == "exact"
    kwargs = dict(rtol=settings.rtol, atol=settings.atol, max_step=settings.max_step, fixed_step=fixed,
                  out_t=out_t, out_y=out_y, sample_dt=dt, max_steps=settings.max_steps)
    # see SPAN_SAMPLES: a run longer than one span integrates span by span
    span = (LONG_RUN_SPAN_SAMPLES if n_samples > SPAN_SAMPLES else SPAN_SAMPLES) * dt
    if not exact:
        compiled = model.compile("smooth")
        t, y, k, events, stats = 0.0, y0, 0, [], None
        while True:
            seg = run_segment(compiled, method, t, min(settings.t_end, t + span), y, p, k0=k, **kwargs)
            _check(seg, model, method)
            events += [(float(te), compiled.event_names[i]) for te, i in zip(seg.event_times, seg.event_index)]
            stats = seg.stats if stats is None else stats + seg.stats
            t, y, k = seg.t, seg.y.copy(), seg.k
            if seg.status != 0 or t >= settings.t_end * (1 - 1e-12):
                break
        record.variants.append("smooth")
        record.segments.append((0, seg.k, "smooth", 0.0))
        record.events = events
        record.stats = stats
        record.t_final = seg.t
        record.y_final = seg.y.copy()
        if seg.status == 1:
            record.terminated_by = record.events[-1][1] if record.events else "event"
        record.wall_seconds = time.perf_counter() - start
        return seg.k, out_t, out_y, record, None
    stuck_flags = np.zeros(n_samples, dtype=np.int8)
    helper = StickSlipHelper(model, p)
    slip_c = model.compile("slip")
    stuck_c = model.compile("stuck")
    record.variants += ["slip", "stuck"]
    t, y, k = 0.0, y0.astype(float).copy(), 0
    mode, direction = helper.initial_mode(y)
    stalled = 0
    while t < settings.t_end:
        if mode == "stuck":
            compiled, pv = stuck_c, p
        else:
            compiled, pv = slip_c, np.append(p, direction)
        seg = run_segment(compiled, method, t, min(settings.t_end, t + span), y, pv, k0=k, **kwargs)
        _check(seg, model, method)
        if mode == "stuck":
            stuck_flags[k:seg.k] = 1
        record.segments.append((k, seg.k, mode, direction))
        record.stats = record.stats + seg.stats
        stalled = stalled + 1 if seg.t - t <= 1e-12 * max(1.0, abs(t)) else 0
        if stalled > 20:
            raise SolverError(f"stick-slip switching does not advance at t = {t:.9g} s (chattering)")
        t, y, k = seg.t, seg.y.copy(), seg.k
        if seg.status == 0 and t < settings.t_end * (1 - 1e-12):
            continue  # the end of a span, not an event: the same mode goes on
        if seg.status != 1:
            break
        if mode == "slip":
            f_req = helper.required_force(t, y)
            if abs(f_req) <= helper.static_limit(y):
                mode = "stuck"
                record.switches.append((t, "stick"))
            else:
                direction = helper.slip_direction(t, y, f_req)
                record.switches.append((t, f"slip{'+' if direction > 0 else '-'}"))
        else:
            direction = helper.slip_direction(t, y, helper.required_force(t, y))
            mode = "slip"
            record.switches.append((t, f"slip{'+' if direction > 0 else '-'}"))
    record.t_final = t
    record.y_final = y.copy()
    record.wall_seconds = time.perf_counter() - start
    return k, out_t, out_y, record, stuck_flags


def _check(seg, model: SymbolicModel, method: str) -> None:
    if seg.status < 0:
        raise SolverError(failure_message(seg.status, seg.t, seg.y, model.state_names, method))


class StickSlipHelper:
    """Numeric w(y), F_req(y), R1 and dw/dt(y, F) of a model's contact, used at the switches only."""

    def __init__(self, model: SymbolicModel, p: np.ndarray) -> None:
        c = model.contact
        assert c is not None and c.static_limit is not None and c.kinetic_magnitude is not None
        ys = model.state_symbols()
        ps = model.parameter_symbols()
        subs = dict(zip(ps, p))
        rhs = sp.Matrix([model.rhs[n] for n in model.state_names]).xreplace(subs)
        w = c.sliding_velocity.xreplace(subs)
        dw = sum(sp.diff(w, s) * rhs[i] for i, s in enumerate(ys)) + sp.diff(w, T)
        self._w = sp.lambdify((T, ys), w, "math")
        self._freq = sp.lambdify((T, ys), model.required_stick_force().xreplace(subs), "math")
        self._dw = sp.lambdify((T, ys, c.force), dw, "math")
        self._static = sp.lambdify((ys,), c.static_limit.xreplace(subs), "math")
        # at a switch w is 0 (to the event tolerance), so this is the kinetic force at zero sliding
        self._kinetic0 = sp.lambdify((ys,), c.kinetic_magnitude.xreplace(subs), "math")

    def sliding_velocity(self, t: float, y: np.ndarray) -> float:
        return float(self._w(t, y))

    def required_force(self, t: float, y: np.ndarray) -> float:
        return float(self._freq(t, y))

    def static_limit(self, y: np.ndarray) -> float:
        return float(self._static(y))

    def slip_direction(self, t: float, y: np.ndarray, f_req: float) -> float:
        """The direction d = ±1 for which the kinetic force d·f(0) makes w move the way d says."""
        f0 = float(self._kinetic0(y))
        for d in (math.copysign(1.0, f_req), -math.copysign(1.0, f_req)):
            if math.copysign(1.0, float(self._dw(t, y, d * f0))) == d:
                return d
        return math.copysign(1.0, f_req)

    def initial_mode(self, y: np.ndarray) -> tuple[str, float]:
        w = self.sliding_velocity(0.0, y)
        if abs(w) > 1e-12:
            return "slip", math.copysign(1.0, w)
        f_req = self.required_force(0.0, y)
        if abs(f_req) < self.static_limit(y) * (1.0 - 1e-12):  # on the limit itself: breakaway
            return "stuck", 0.0
        return "slip", self.slip_direction(0.0, y, f_req)
