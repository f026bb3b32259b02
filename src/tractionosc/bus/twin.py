"""The bus digital twin as one object: parameters + scenario → compiled run → §9.1 dataset.

>>> twin = BusTwin.from_scenario("straight-accel-dry", overrides={"road.mu": 0.7})
>>> ds = twin.run()            # xarray.Dataset, schema of SPEC §9.1
"""

from __future__ import annotations

import dataclasses
import math
import time
from functools import cached_property
from dataclasses import dataclass
from typing import Any, Callable, Mapping

import numpy as np

from ..errors import UserInputError
from ..integrators import INDEX, method
from ..params import load_parameters
from ..params.loader import ParameterSet
from ..simulate.results import SCHEMA_VERSION
from ..simulate.solvers import SolverError, failure_message, fixed_step, run_segment
from . import road as road_mod
from .build import Tables, initial_state, parameter_vector, tire_data
from .layout import WHEELS, Layout, P, S
from .scenario import PATH_DS, Scenario, check_result_size, load_scenario, path_polyline


#: A speed no bus reaches (216 km/h): a run beyond it comes from parameters the twin cannot represent.
V_PLAUSIBLE = 60.0
#: Body roll past which the bus has rolled over (20°; the shipped scenarios reach at most 0.18 rad, 10°).
ROLL_LIMIT = 0.35
#: Steps per simulated second the twin may take: the shipped scenarios take 200–600, so this is ~100×;
#: a parameter set that needs more (a damper 10⁶ × the preset's) would run for minutes per second.
STEP_BUDGET = 50_000
#: The largest power-balance residual a run may have and still be written (shipped scenarios: ≤ 2.2e-6).
POWER_BALANCE_LIMIT = 1e-4


@dataclass
class BusTwin:
    params: ParameterSet
    scenario: Scenario
    p: np.ndarray
    y0: np.ndarray
    road: road_mod.RoadProfile
    controllers: tuple = ()  # the chain (controllers.Choice), driver first, powertrain last
    memory: np.ndarray = dataclasses.field(default_factory=lambda: np.zeros(0))  # the control unit's, at t = 0
    last_memory: np.ndarray | None = dataclasses.field(default=None, init=False, repr=False)  # where the last run left it

    @cached_property
    def layout(self) -> Layout:
        """The state, parameter and output layout of this twin's vehicle (its axles and motors) and controllers."""
        return Layout.of(self.params.values, [c.module for c in self.controllers])

    @property
    def ecu_dt(self) -> float:
        """The control unit's tick (s) when a sampled controller is in the chain, else 0 (no clock runs)."""
        from .controllers import is_sampled

        return float(self.p[P.ECU_DT]) if any(is_sampled(c.module, c.settings) for c in self.controllers) else 0.0

    @property
    def chain(self) -> tuple[str, ...]:
        """Names of the controllers in chain order."""
        return tuple(c.name for c in self.controllers)

    def compiled(self):
        """The compiled plant composed with this twin's controllers (:func:`.compiled.compiled`)."""
        from .compiled import compiled
        from .tire import kernel_name

        return compiled(kernel_name(self.p))

    @classmethod
    def from_scenario(cls, scenario: str | Scenario, *, overrides: Mapping[str, Any] | None = None,
                      preset: str | None = None, t_end: float | None = None,
                      params_file: str | None = None) -> "BusTwin":
        """The twin of a scenario: its preset (or ``preset``), the parameter file ``params_file`` laid over it
        (``--params``), the scenario's ``[parameters]``, then ``overrides`` (``--set``)."""
        sc = scenario if isinstance(scenario, Scenario) else load_scenario(scenario)
        if t_end is not None:
            from .scenario import T_END_MAX

            if not (np.isfinite(t_end) and 0 < t_end <= T_END_MAX):
                raise UserInputError(f"out of range: {t_end}", field="--t-end", allowed=f"0 < t_end <= {T_END_MAX:g} s")
            check_result_size(float(t_end), sc.sample_rate, field="--t-end")
            sc = dataclasses.replace(sc, t_end=float(t_end))
        merged = dict(sc.overrides)
        merged.update(overrides or {})
        params = load_parameters(preset or sc.preset, merged, layer=params_file)
        user = set(overrides or {})
        params = dataclasses.replace(params, sources={
            k: (f"scenario {sc.id}" if k in sc.overrides and k not in user else v) for k, v in params.sources.items()})
        bp = params.values
        from .controllers import chain

        controllers = tuple(chain(bp, sc))
        lay = Layout.of(bp, [c.module for c in controllers])
        check_result_size(sc.t_end, sc.sample_rate, source=sc.source, values_per_sample=lay.n_states + lay.n_outputs)
        if sc.steer and not bp.axles.front.steered:
            raise UserInputError(f"scenario {sc.id} follows a path but no axle steers", field="axles.front.steered",
                                 allowed="a steered front axle, or a scenario without [path]")
        v_cap = max(sc.initial_speed, float(sc.table[:, 3].max()), 25.0)
        length = v_cap * sc.t_end + 60.0
        road_class = bp.road.iso8608_class if sc.road_profile == "iso8608" else None
        separation = bp.road.track_separation or 0.5 * (bp.vehicle.front_track + bp.vehicle.rear_track)
        road = road_mod.generate(road_class, length, bp.road.seed, fade_in=(bp.vehicle.wheelbase + 1.0, 10.0),
                                 coherence=bp.road.coherence, separation=separation, decay=bp.road.coherence_decay)
        path = path_polyline(sc.segments, extra_straight=length)
        tyre = tire_data(bp, bp.road.mu)
        if (tyre.mf6 or bp.mechanisms.tyre_moments) and sc.tire_law is not None:
            # the law's lateral force is the MF 5.2 kernel's pure F_y (tire_law.py); the lane kernels of an MF 6.x
            # file or of the tyre's moments do not take a §2 law
            raise UserInputError(f"scenario {sc.id} has a [tire_law], which replaces the MF 5.2 kernel's F_x; it "
                                 f"does not combine with {'an MF 6.x file' if tyre.mf6 else 'mechanisms.tyre_moments'}",
                                 source=sc.source, field="tire_law",
                                 allowed="no [tire_law] with an MF 6.x file or mechanisms.tyre_moments = true")
        tables = Tables(road=road, path_xy=path, path_ds=PATH_DS, profile=sc.table, mf=tyre.coefficients, law=sc.tire_law,
                        brake_law=sc.brake_law)
        p = parameter_vector(bp, tables, scenario=sc, controllers=controllers, tyre=tyre)
        from .controllers import BuildContext, memories

        parts = memories(list(controllers), BuildContext(bp, sc, lay, {}, PATH_DS))
        memory = np.concatenate(parts) if parts else np.zeros(0)
        return cls(params, sc, p, initial_state(bp, sc.initial_speed, controllers=controllers, p=p), road, controllers,
                   memory)

    # ---- running ---------------------------------------------------------------------------
    def integrate(self, *, t_end: float | None = None, y0: np.ndarray | None = None, rtol: float | None = None,
                  max_step: float | None = None, sample_rate: float | None = None,
                  progress: Callable[[float], None] | None = None, memory: np.ndarray | None = None,
                  solver: str = "dopri5", step: float = 0.0):
        """Run the compiled twin; returns ``(t, y, stats, status, wall_seconds)`` (samples at the rate). The control
        unit starts from ``memory`` (default: its state at t = 0); where it ends is left in ``last_memory``.
        ``solver``: a compiled method of :data:`tractionosc.integrators.METHODS` (``ros2`` on the twin's
        finite-difference Jacobian); ``step``: the fixed step of a method without an error estimate (``rk4``)."""
        if solver not in INDEX:
            raise UserInputError(f"the twin has no solver {solver!r}", field="solver", allowed=", ".join(INDEX))
        fixed = fixed_step(solver, step)
        if not method(solver).adaptive and not fixed > 0.0:
            raise UserInputError(f"{solver} has no error estimate: it needs a fixed step", field="step",
                                 allowed="> 0 s")
        cm = self.compiled()
        t_end = self.scenario.t_end if t_end is None else t_end
        rate = sample_rate or self.scenario.sample_rate
        dt = 1.0 / rate
        n = int(np.floor(t_end * rate + 1e-9)) + 1
        out_t = np.zeros(n)
        out_y = np.zeros((n, self.layout.n_states))
        y = (self.y0 if y0 is None else y0).astype(float).copy()
        rtol = rtol or self.scenario.rtol
        max_step = max_step or self.scenario.max_step
        t = 0.0
        k = 0
        stats = np.zeros(4, dtype=np.int64)
        w = (self.memory if memory is None else memory).astype(float).copy()
        ecu_dt = self.ecu_dt
        start = time.perf_counter()
        status = 0
        chunk = max(1.0, t_end / 50.0)  # progress granularity; the loop itself is compiled
        while t < t_end - 1e-12:
            t_next = min(t_end, t + chunk)
            seg = run_segment(cm, solver, t, t_next, y, self.p, rtol=rtol, atol=rtol * 1e-2, max_step=max_step,
                              fixed_step=fixed, out_t=out_t, out_y=out_y, sample_dt=dt, k0=k, max_events=8,
                              max_steps=int(STEP_BUDGET * (t_next - t)) + 1000, ecu_memory=w, ecu_dt=ecu_dt)
            stats += seg.stats
            k0 = k
            k, t, y = seg.k, seg.t, seg.y
            status = seg.status
            self._check_upright(out_t[k0:k], out_y[k0:k, S.ROLL], y, t)
            if status == -2:
                raise UserInputError(
                    f"the twin needs more than {STEP_BUDGET:,} steps per simulated second near t = {t:.4g} s (a "
                    f"shipped scenario needs 200–600): the parameter set makes it extremely stiff{self._suspects()}",
                    field="--set" if self._suspects() else None,
                    allowed="masses, stiffnesses and dampings within a bus's ranges")
            if status < 0:
                raise SolverError(failure_message(status, t, y, self.layout.state_names(), solver) + self._suspects())
            if progress is not None:
                progress(t)
            if status == 1:
                break
        wall = time.perf_counter() - start
        self.last_memory = w
        return out_t[:k], out_y[:k], stats, status, wall

    def outputs(self, t: np.ndarray, y: np.ndarray) -> np.ndarray:
        """The outputs (plant and controllers) at the samples ``(t, y)``."""
        out = np.empty((len(t), self.layout.n_outputs))
        self.compiled().outputs_all(np.ascontiguousarray(t, float), np.ascontiguousarray(y, float), self.p, out)
        if not np.all(np.isfinite(out)):
            bad = int(np.argwhere(~np.isfinite(out))[0, 0])
            raise SolverError(f"non-finite output at t = {t[bad]:.6g} s")
        return out

    def energy(self, y: np.ndarray) -> np.ndarray:
        """Mechanical energy (J) of each state in ``y``."""
        return self.compiled().energy_all(np.ascontiguousarray(np.atleast_2d(y), float), self.p)

    def power_balance(self, y: np.ndarray) -> dict[str, float]:
        """Work in, dissipation and the change of mechanical energy over the samples ``y`` (J), and the
        largest residual ``|ΔE − (W − D)|`` relative to the energy throughput ``Σ|ΔW| + D``, or to the bus's
        kinetic energy at 1 m/s where less went through (a bus standing still settles with a few joules; its
        residual is not a fraction of nothing)."""
        e = self.energy(y)
        work = y[:, S.WORK] - y[0, S.WORK]
        diss = y[:, S.DISSIPATED] - y[0, S.DISSIPATED]
        steps = np.diff(y[:, S.DISSIPATED])
        throughput = float(np.abs(np.diff(y[:, S.WORK])).sum() + np.abs(steps).sum())
        scale = max(throughput, 0.5 * self.params.values.vehicle.mass * 1.0**2)
        residual = float(np.abs((e - e[0]) - (work - diss)).max() / scale)
        generated = float(np.clip(-steps, 0.0, None).sum()) / scale
        return {"work_J": float(work[-1]), "dissipated_J": float(diss[-1]),
                "mechanical_energy_change_J": float(e[-1] - e[0]), "power_balance_residual": residual,
                "negative_dissipation": generated}

    def run(self, *, t_end: float | None = None, progress: Callable[[float], None] | None = None):
        """Simulate the scenario and return the §9.1 dataset."""
        t, y, stats, status, wall = self.integrate(t_end=t_end, progress=progress)
        balance = self.power_balance(y)
        self._check_plausible(t, y, balance)
        return self.dataset(t, y, stats, status, wall, balance=balance)

    def _check_plausible(self, t: np.ndarray, y: np.ndarray, balance: Mapping[str, float]) -> None:
        """Refuse a run that no bus could make (an extreme parameter set integrates, but to nonsense), one whose
        own power balance does not close (the integration is not to be trusted), and one whose dissipation
        runs backwards (the model made energy: a tyre loaded far beyond its file, squashed to the rim, is
        outside what the transient-slip model represents; the shipped scenarios: at most 2e-6)."""
        residual = balance["power_balance_residual"]
        generated = balance["negative_dissipation"]
        if not generated <= POWER_BALANCE_LIMIT:
            raise UserInputError(
                f"the run's dissipation decreased by {generated:.2g} of its energy throughput (the shipped scenarios: "
                f"at most 2e-6): the model made energy, so the scenario is outside what the twin represents (tyre "
                f"loads or slips far beyond the tyre file){self._suspects()}",
                field="--set" if self._suspects() else None,
                allowed=f"a run whose dissipation decreases by at most {POWER_BALANCE_LIMIT:g} of its throughput")
        if not residual <= POWER_BALANCE_LIMIT:
            raise UserInputError(
                f"the run's power balance does not close (residual {residual:.2g} of the energy throughput; the "
                f"shipped scenarios close to 2e-6): the parameter set is outside the twin's accuracy{self._suspects()}",
                field="--set" if self._suspects() else None,
                allowed=f"a residual <= {POWER_BALANCE_LIMIT:g}: values within a bus's ranges, or a smaller scenario.rtol")
        speed = np.abs(y[:, S.VX])
        if speed.size and float(speed.max()) > V_PLAUSIBLE:
            k = int(np.argmax(speed > V_PLAUSIBLE))
            raise UserInputError(
                f"the run reached {speed[k]:.4g} m/s ({speed[k] * 3.6:.4g} km/h) at t = {t[k]:.4g} s, which no bus "
                f"does: the parameters are outside what the twin represents{self._suspects()}",
                field="--set" if self._suspects() else None,
                allowed=f"parameter sets that keep |vx| <= {V_PLAUSIBLE:g} m/s")

    def _check_upright(self, t: np.ndarray, roll: np.ndarray, y_end: np.ndarray, t_end: float) -> None:
        """Refuse a run in which the bus rolls over: its suspension and tyres are small-angle models, so past
        :data:`ROLL_LIMIT` the run is no longer a bus (a high centre of gravity in the full-pedal dry turn rolled
        through 85° and then failed the step-size control; the shipped scenarios stay below 0.18 rad)."""
        over = np.flatnonzero(~(np.abs(roll) <= ROLL_LIMIT))
        if over.size:
            at = float(t[over[0]])
        elif not abs(float(y_end[S.ROLL])) <= ROLL_LIMIT:
            at = t_end
        else:
            return
        raise UserInputError(
            f"the bus rolls over: its body roll passes {math.degrees(ROLL_LIMIT):.0f}° at t = {at:.4g} s, beyond "
            f"what the twin represents (its roll and tyre models are small-angle){self._suspects()}",
            field="--set" if self._suspects() else None,
            allowed=f"a run that stays upright: |roll| <= {math.degrees(ROLL_LIMIT):.0f}°")

    def _suspects(self) -> str:
        """The keys the user changed from the preset, said where a run fails because of its parameters."""
        changed = [key for key, src in self.params.sources.items() if src.startswith("override")]
        return f" (overridden: {', '.join(changed)})" if changed else ""

    # ---- results -------------------------------------------------------------------------------
    def dataset(self, t, y, stats, status, wall, balance: dict[str, float] | None = None):
        import xarray as xr

        from .. import __version__

        out = self.outputs(t, y)
        lay = self.layout
        states = {n: (i, u, d) for i, (n, u, d) in enumerate(lay.states())}
        data: dict[str, Any] = {}

        def scalar(name, values, unit, long):
            data[name] = ("time", np.asarray(values, float), {"units": unit, "long_name": long})

        planar = {"vx": "vx", "vy": "vy", "yaw_rate": "yaw_rate", "X": "x", "Y": "y", "yaw": "yaw"}
        for name, key in planar.items():
            i, unit, desc = states[key]
            scalar(name, y[:, i], unit, desc)
        oi = 0
        for name, dim, count, unit, desc in lay.output_blocks():
            block = out[:, oi:oi + count]
            oi += count
            if not dim:
                scalar(name, block[:, 0], unit, desc)
            else:
                data[name] = (("time", dim), block.copy(), {"units": unit, "long_name": desc})
        data["wheel_speed"] = (("time", "wheel"), y[:, S.OMEGA:S.OMEGA + 4].copy(),
                               {"units": "rad/s", "long_name": "wheel spin speed"})
        data["rotor_speed"] = (("time", "motor"), y[:, lay.motor_slice("ROTOR")].copy(),
                               {"units": "rad/s", "long_name": "rotor speed relative to its stator"})
        if lay.windup:
            data["axle_windup"] = ("time", y[:, lay.windup_index] - y[:, S.PITCH],
                                   {"units": "rad", "long_name": "rear housing's pitch relative to the body (wind-up)"})
        from .layout import M, motor_row
        from .sensors import logger_channels

        ratios = [self.p[motor_row(self.p, j) + M.RATIO] for j in range(len(lay.motors))]
        wheel_to_sensor = data["wheel_speed"][1].copy()
        if lay.windup:  # the rear tone rings turn relative to the housing, whose wind-up the sensors see
            wheel_to_sensor[:, 2:] -= y[:, lay.windup_index + 1:lay.windup_index + 2]
        seen = logger_channels(t, wheel_to_sensor, data["rotor_speed"][1], data["motor_torque"][1], ratios,
                               self.params.values.sensors)
        rate = f"held at the logger rate {self.params.values.sensors.logger_rate:g} Hz"
        data["abs_wheel_speed"] = (("time", "wheel"), seen["abs_wheel_speed"],
                                   {"units": "rad/s", "long_name": f"wheel speed as the ABS sensor gives it ({rate})"})
        data["rotor_wheel_speed"] = (("time", "motor"), seen["rotor_wheel_speed"],
                                     {"units": "rad/s", "long_name": f"rotor speed over the reducer ratio ({rate})"})
        data["torque_estimate"] = (("time", "motor"), seen["torque_estimate"],
                                   {"units": "N*m", "long_name": f"the inverter's air-gap torque estimate ({rate})"})
        coords = {"time": ("time", t.copy(), {"units": "s", "long_name": "time"}),
                  "wheel": ("wheel", list(WHEELS), {"long_name": "wheel position (SPEC §1 order)"}),
                  "motor": ("motor", list(lay.motors), {"long_name": "traction motor (by name, [motors])"}),
                  "motor_wheel": ("motor", [WHEELS[w] for w in lay.motor_wheels],
                                  {"long_name": "the wheel each motor drives"})}
        sc = self.scenario
        attrs = {
            "schema_version": SCHEMA_VERSION, "model": "ebus-twin", "scenario": sc.id, "scenario_title": sc.title,
            "scenario_file": sc.text, "parameters": self.params.to_toml(), "tractionosc_version": __version__,
            "solver": "dopri5", "rtol": sc.rtol, "atol": sc.rtol * 1e-2, "max_step": sc.max_step,
            "sample_rate": sc.sample_rate, "n_rhs_evaluations": int(stats[0]), "n_steps_accepted": int(stats[1]),
            "n_steps_rejected": int(stats[2]), "wall_seconds": float(wall), "t_final": float(t[-1]) if len(t) else 0.0,
            "terminated_by": "standstill" if status == 1 else "",
            "road_class": self.road.road_class,
        }
        attrs.update(balance if balance is not None else self.power_balance(y))
        return xr.Dataset(data, coords=coords, attrs=attrs)

