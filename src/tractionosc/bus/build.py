"""Parameters → the twin's parameter vector and initial state (the only place geometry is derived).

From :class:`~tractionosc.params.schema.BusParameters` (SI) and a scenario: wheel positions from
the total CG (``a = L m_r/m``), suspension points from the sprung CG (sprung axle shares = axle
loads minus unsprung masses), static spring preloads and tyre loads (so the static tyre loads are
the Table 2 axle loads), the Magic Formula coefficients scaled to the road μ, the road profile,
the driver table and the path; the axles, the motor table and the motors' state layout from the
vehicle's ``[axles]`` and ``[motors]`` (:class:`.layout.Layout`). Model constants that are numerical rather
than physical are parameters of their own, ``[numerics]`` (:class:`~tractionosc.params.schema.Numerics`:
the Coulomb holding band, the relaxation-length floor, the transient-slip windup limits, the slip
definition's speed floor, the low-speed damping window, the reducer's power switch width, the standstill speed).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..laws.pacejka.formulas import coefficient_set
from ..laws.pacejka.kernel import COEFFICIENT_ORDER, coefficient_vector
from ..laws.pacejka.kernel6 import lane_coefficient_vector
from ..laws.pacejka.steady_state import coefficient_set as ss_coefficient_set
from ..laws.pacejka.tir import read_tir
from ..data import tire_path
from ..errors import UserInputError
from ..params.schema import BusParameters
from . import brakes, chassis, drive, road_kernel, suspension, tire
from . import road as road_mod
from .tire_law import LawTable
from .layout import CONTROLLER_COLS, MOTOR_COLS, PROFILE_COLS, Layout, P, S

@dataclass(frozen=True)
class Geometry:
    a: float  # CG → front axle (m)
    b: float  # CG → rear axle
    a_s: float  # sprung CG → front axle
    b_s: float
    sprung_mass: float
    h_sprung: float
    sprung_front: float  # sprung mass carried by the front axle (kg)
    sprung_rear: float


def geometry(bp: BusParameters) -> Geometry:
    """Wheel, suspension and axle positions from the CG (m) derived from the vehicle's dimensions and axle
    loads."""
    v, s, t = bp.vehicle, bp.suspension, bp.tire
    L = v.wheelbase
    a = v.front_axle_distance
    uf = 2 * s.front_unsprung_mass
    ms_f = v.front_axle_load - uf
    ms_r = v.rear_axle_load - s.rear_axle_mass
    if ms_f <= 0 or ms_r <= 0:
        axle, load, unsprung = (("front", v.front_axle_load, uf) if ms_f <= 0 else
                                ("rear", v.rear_axle_load, s.rear_axle_mass))
        raise UserInputError(f"the {axle} unsprung mass {unsprung:g} kg is not below the {axle} axle load {load:g} kg",
                             field="vehicle.mass / suspension unsprung masses",
                             allowed="unsprung masses smaller than the axle loads")
    ms = ms_f + ms_r
    a_s = L * ms_r / ms
    # sprung CG height from the total: unsprung masses sit at the wheel centres
    h_s = (v.mass * v.cg_height - (uf + s.rear_axle_mass) * t.unloaded_radius) / ms
    if h_s <= 0:
        raise UserInputError(f"the sprung mass's CG would be {h_s:.3f} m high (CG {v.cg_height:g} m with the unsprung "
                             f"masses at the wheel centres)", field="vehicle.cg_height",
                             allowed="a CG above the unsprung masses' wheel-centre height")
    return Geometry(a, L - a, a_s, L - a_s, ms, h_s, ms_f, ms_r)


@dataclass(frozen=True)
class Tables:
    road: road_mod.RoadProfile
    path_xy: np.ndarray  # (n, 2), uniform arc length spacing path_ds, rear axle starts at (0, 0)
    path_ds: float
    profile: np.ndarray  # (n, 4): t, pedal, brake, target speed
    mf: np.ndarray
    law: "LawTable | None" = None
    brake_law: Any = None  # a laws.BrakeTorque (eq. 20), or None for the Coulomb brake


@dataclass(frozen=True)
class TireData:
    """What the twin takes from the ``.tir`` file: the MF 5.2 kernel's coefficient vector (``coefficients``, of
    :mod:`~tractionosc.laws.pacejka.formulas`) and the steady-state lane kernels' (``lanes``, of
    :mod:`~tractionosc.laws.pacejka.steady_state`), both scaled to the road μ; whether the file asks for combined
    slip (USE_MODE), the side its coefficients are for, its generation (FITTYP) and the inflation pressure."""

    coefficients: np.ndarray
    combined: bool
    side: str
    radius: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)  # BREFF, DREFF, FREFF, FNOMIN of [VERTICAL]
    lanes: np.ndarray | None = None
    fittyp: int = 21
    pressure: float = 0.0  # Pa (MF 6.x; the MF 5.2 equations have no pressure)

    @property
    def mf6(self) -> bool:
        return self.fittyp in (61, 62)


def tire_data(bp: BusParameters, mu: float) -> TireData:
    """The Magic Formula coefficients of the preset's .tir file, adapted to the tyre size and road friction ``mu``.

    The road μ is the peak friction coefficient at the nominal load and, for an MF 6.x file, at its nominal
    pressure NOMPRES: ``tire.inflation_pressure`` away from it moves the peak by the file's PPX3/PPX4 and PPY3/PPY4,
    as the tyre's own grip changes with pressure."""
    tir = read_tir(tire_path(bp.tire.tir_file))
    flat = dict(tir.coefficients())
    flat["UNLOADED_RADIUS"] = bp.tire.unloaded_radius
    fittyp = int(tir.fittyp)
    combined = int(abs(tir.get("MODEL", "USE_MODE", 4.0))) % 10 >= 4
    side = str(tir.get("MODEL", "TYRESIDE", "LEFT")).strip("'\" ").upper()
    vertical = tuple(float(tir.get("VERTICAL", key, default)) for key, default in
                     (("BREFF", 0.0), ("DREFF", 0.0), ("FREFF", 0.0), ("FNOMIN", flat.get("FNOMIN", 0.0))))
    c6 = ss_coefficient_set(flat, fittyp)
    mf6 = fittyp in (61, 62)
    pressure = bp.tire.inflation_pressure
    if mf6:
        for key in ("LONGITUDINAL_STIFFNESS", "LATERAL_STIFFNESS"):
            if not c6[key] > 0:  # the MF 6.x relaxation lengths are K/C
                raise UserInputError(f"{key} = {c6[key]:g}: the twin's MF 6.x relaxation lengths divide by it",
                                     source=tir.path, field=key, allowed="a positive carcass stiffness (N/m)")
        pressure = c6["INFLPRES"] if pressure is None else pressure
        lo, hi = float(flat.get("PRESMIN", 0.0)), float(flat.get("PRESMAX", float("inf")))
        if not lo <= pressure <= hi:  # the file's fit holds inside its pressure range; `tire eval` clamps to it
            raise UserInputError(f"tire.inflation_pressure = {pressure:g} Pa is outside the file's range",
                                 source=tir.path, field="tire.inflation_pressure",
                                 allowed=f"PRESMIN {lo:g} Pa <= p <= PRESMAX {hi:g} Pa")
    elif pressure is not None:
        raise UserInputError(f"tire.inflation_pressure = {pressure:g} Pa, but {tir.version_label} files have no "
                             "pressure model: it would change nothing", field="tire.inflation_pressure",
                             allowed="omitted, or an MF 6.1 / 6.2 .tir file")
    else:
        pressure = c6["INFLPRES"]  # the MF 5.2 lane kernels read it only as dp_i = 0
    for lam, peak in (("LMUX", "PDX1"), ("LMUY", "PDY1")):
        if c6[peak] * c6[lam] == 0:
            raise UserInputError(f"the file's peak friction {peak}*{lam} is zero: the road's mu cannot scale it",
                                 source=tir.path, field=peak, allowed="a tyre with grip (PDX1, PDY1 non-zero)")
    legacy_set = coefficient_set(flat, mu_road=mu)
    # the road's μ as MagicFormulaTire applies it (formulas.coefficient_set): LMUX, LMUY rescaled, the rest the file's
    c6["LMUX"], c6["LMUY"] = legacy_set["LMUX"], legacy_set["LMUY"]
    legacy = coefficient_vector(legacy_set) if not mf6 else np.zeros(len(COEFFICIENT_ORDER))
    return TireData(legacy, combined, side, vertical, lane_coefficient_vector(c6, pressure), fittyp,
                    float(pressure))


def parameter_vector(bp: BusParameters, tables: Tables, *, scenario, controllers, tyre: TireData) -> np.ndarray:
    """The compiled twin's parameter vector (layout ``P``) from validated parameters, tables, the scenario, its
    chain of ``controllers`` (:func:`.controllers.chain`), whose parameter blocks and slots it holds, and the
    tyre (:func:`tire_data`; its MF 5.2 coefficients are ``tables.mf``)."""
    from .controllers import BuildContext, kinds, memories, parameter_blocks

    geo = geometry(bp)
    lay = Layout.of(bp, [c.module for c in controllers])
    p = np.zeros(P.SIZE)
    # each subsystem its own entries, in this order (the tyres' static loads read the springs' preloads and the
    # corners' masses packed before them)
    chassis.pack_parameters(p, bp, geo)
    suspension.pack_parameters(p, bp, geo, lay)
    tire.pack_parameters(p, bp, tyre)
    brakes.pack_parameters(p, bp, tables.brake_law)
    road_kernel.pack_parameters(p, bp)
    # the layout's: which wheels steer, how many motors drive each, the vectors' sizes
    steered = (bp.axles.front.steered, bp.axles.rear.steered)
    p[P.STEERED:P.STEERED + 4] = [1.0 if steered[w // 2] else 0.0 for w in range(4)]
    p[P.DRIVEN:P.DRIVEN + 4] = [lay.motor_wheels.count(w) for w in range(4)]
    p[P.N_MOTORS] = lay.n_motors
    p[P.N_OUTPUTS] = lay.n_outputs
    p[P.V_STOP], p[P.STOP_ON] = bp.numerics.standstill_speed, 1.0 if scenario.stop_at_standstill else 0.0
    blocks = []
    offset = P.SIZE
    rd = tables.road
    p[P.ROAD_OFF], p[P.ROAD_N], p[P.ROAD_S0], p[P.ROAD_DX] = offset, rd.z.shape[1], rd.s0, rd.dx
    for track in range(2):
        blocks += [rd.z[track], rd.dz[track]]
    offset += 4 * rd.z.shape[1]
    placed = {"path": (offset, tables.path_xy.shape[0])}
    blocks.append(tables.path_xy.ravel())
    offset += tables.path_xy.size
    if tables.profile.shape[1] != PROFILE_COLS:
        raise ValueError("driver table needs 4 columns")
    placed["profile"] = (offset, tables.profile.shape[0])
    blocks.append(tables.profile.ravel())
    offset += tables.profile.size
    p[P.MOTOR_OFF] = offset
    blocks.append(drive.motor_table(bp))
    offset += lay.n_motors * MOTOR_COLS
    if tables.law is not None:
        law = tables.law
        p[P.LAW_ON], p[P.LAW_KIND], p[P.LAW_OFF], p[P.LAW_N] = 1.0, law.kind, offset, law.force.size
        p[P.LAW_X0], p[P.LAW_DX], p[P.LAW_PEAK] = law.x0, law.dx, law.peak
        # without a stated reference load the law is the driven wheel's at its static load (the first motor's)
        p[P.LAW_FZREF] = law.reference_load if law.reference_load else p[P.FZ0 + lay.motor_wheels[0]]
        blocks.append(law.as_vector())
        offset += 2 * law.force.size
    # the controllers: a table of (parameter block offset, first state, first output, first memory, kind) rows,
    # then their blocks; the kind tells the one compiled chain which controller each row is
    ctx = BuildContext(bp, scenario, lay, placed, tables.path_ds)
    ctrl_blocks = parameter_blocks(list(controllers), ctx)
    memory_sizes = [m.size for m in memories(list(controllers), ctx)]
    p[P.N_CONTROLLERS], p[P.CTRL_OFF] = len(ctrl_blocks), offset
    p[P.ECU_DT], p[P.ECU_DELAY] = 1.0 / bp.ecu.sample_rate, bp.ecu.delay_samples
    slots = np.zeros(CONTROLLER_COLS * len(ctrl_blocks))
    offset += slots.size
    first_memory = 0
    for k, (block, (first_state, first_output)) in enumerate(zip(ctrl_blocks, lay.controller_offsets)):
        slots[CONTROLLER_COLS * k:CONTROLLER_COLS * (k + 1)] = (offset, first_state, first_output, first_memory,
                                                                 kinds().index(controllers[k].name))
        offset += block.size
        first_memory += memory_sizes[k]
    blocks += [slots] + ctrl_blocks
    p[P.MF_OFF] = offset
    blocks.append(tables.mf)
    offset += tables.mf.size
    p[P.LANES_OFF] = offset
    blocks.append(tyre.lanes if tyre.lanes is not None else np.zeros(0))
    return np.concatenate([p] + [np.asarray(b, float) for b in blocks])


def initial_state(bp: BusParameters, speed: float, yaw: float = 0.0, controllers=(), p: np.ndarray | None = None
                  ) -> np.ndarray:
    """Rest in static equilibrium (or rolling freely at ``speed``), rear axle at the path start; the controllers'
    states at zero. The wheels roll on their effective radius at the static load (:func:`.tire.radii` of the
    parameter vector ``p``; ``rolling_radius`` without it)."""
    geo = geometry(bp)
    lay = Layout.of(bp, [c.module for c in controllers])
    y = np.zeros(lay.n_states)
    y[S.X] = geo.b * np.cos(yaw)
    y[S.Y] = geo.b * np.sin(yaw)
    y[S.YAW] = yaw
    y[S.VX] = speed
    if p is None:
        radii = np.full(4, bp.tire.rolling_radius)
    else:
        from .tire import radii as tire_radii

        # the Python function of the compiled helper: four calls do not pay the 0.4 s its compilation costs
        # in every process (it is inlined in the plant, so not cached on its own); the function itself where
        # NUMBA_DISABLE_JIT leaves it uncompiled
        radii_of = getattr(tire_radii, "py_func", tire_radii)
        radii = np.array([radii_of(p, w, p[P.FZ0 + w] / p[P.KT + w])[0] for w in range(4)])
    omega = speed / radii
    y[S.OMEGA:S.OMEGA + 4] = omega
    for j, spec in enumerate(bp.motor_specs()):
        y[lay.state_index("ROTOR", j)] = omega[lay.motor_wheels[j]] * spec.drive.gear_ratio
    return y
