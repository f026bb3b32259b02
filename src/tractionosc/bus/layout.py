"""The twin's layout: the named indices of its state, parameter and output vectors, generated from the vehicle.

The vehicle has two axles and four wheels (order ``FL FR RL RR``, §1); which axle steers, how each is
suspended, and how many motors drive which wheels are data (``[axles]`` and ``[motors]`` of the parameter
file, :class:`Layout`). Model code reads ``y[S.VX]``, ``p[P.MASS]``, ``y[S.OMEGA + w]`` for the fixed
part, and reaches motor ``j`` only through :func:`motor_row`, :func:`twist`, :func:`rotor`, :func:`torque`:
never bare numbers, and no module outside this one knows how many wheels are driven or which.

Vector layouts (the enums are :class:`enum.IntEnum`, which numba compiles as integer constants; a block's
member is its first index):

* state: the fixed blocks of :data:`STATE_BLOCKS`, then per motor ``TWIST[n]``, ``ROTOR[n]``, ``TORQUE[n]``,
  then, where the rear axle winds up, its housing's angle and rate (:data:`WINDUP_STATE_BLOCKS`);
* parameters: the scalars and per-wheel blocks of ``P``, then tables (road, path, driver profile, the motor
  table of ``n`` rows of :class:`M` columns at ``P.MOTOR_OFF``, the tyre law, the Magic Formula);
* outputs: the fixed blocks of ``O``, then per motor the blocks of :data:`MOTOR_OUTPUT_BLOCKS`.

Unsprung states: axle ``a`` owns ``ZU[2a], ZU[2a+1]`` (and rates ``WU``): an independent axle's two corner
heaves, left then right; a beam axle's heave and roll (left side up).
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import IntEnum

import numba as nb
import numpy as np

from ..params.schema import MAX_MOTORS, WHEEL_POSITIONS, BusParameters

WHEELS = WHEEL_POSITIONS
AXLES = ("front", "rear")


DOCS_OF = {"S": "state", "P": "parameter", "O": "output", "M": "motor-table column"}


def named_indices(name: str, blocks: tuple[tuple[str, int], ...]) -> type[IntEnum]:
    """An :class:`~enum.IntEnum` of ``(name, length)`` blocks laid end to end: each member the first index of its
    block, ``SIZE`` the total (the controllers lay out their own states and parameters with it)."""
    members, index = {}, 0
    for key, count in blocks:
        members[key] = index
        index += count
    enum = IntEnum(name, members)
    enum.__doc__ = f"Named indices of the twin's {DOCS_OF.get(name, name)} vector (first index of each block)."
    enum.SIZE = index  # type: ignore[attr-defined]
    enum.BLOCKS = blocks  # type: ignore[attr-defined]
    return enum


def block_ends(enum: type[IntEnum]) -> type[IntEnum]:
    """The end (one past the last index) of each block of a :func:`named_indices` enum, by the same names: a block
    is ``v[E.NAME:E_END.NAME]`` in compiled code, its length written once."""
    ends, index = {}, 0
    for key, count in enum.BLOCKS:
        index += count
        ends[key] = index
    end = IntEnum(f"{enum.__name__}_END", ends)
    end.__doc__ = f"One past the last index of each block of {enum.__name__}."
    return end


# name, length, unit, description: the single source of the fixed state list
STATE_BLOCKS: tuple[tuple[str, int, str, str], ...] = (
    ("X", 1, "m", "global x position of the centre of gravity"),
    ("Y", 1, "m", "global y position of the centre of gravity"),
    ("YAW", 1, "rad", "yaw angle (positive to the left)"),
    ("VX", 1, "m/s", "longitudinal velocity, body frame"),
    ("VY", 1, "m/s", "lateral velocity, body frame"),
    ("YAW_RATE", 1, "rad/s", "yaw rate"),
    ("HEAVE", 1, "m", "sprung-mass heave from static equilibrium (up)"),
    ("HEAVE_RATE", 1, "m/s", "sprung-mass heave velocity"),
    ("PITCH", 1, "rad", "sprung-mass pitch (positive nose down, ISO 8855)"),
    ("PITCH_RATE", 1, "rad/s", "pitch rate"),
    ("ROLL", 1, "rad", "sprung-mass roll (positive left side up)"),
    ("ROLL_RATE", 1, "rad/s", "roll rate"),
    ("ZU", 4, "", "unsprung coordinates of the axles from static (corner heaves, or axle heave and roll)"),
    ("WU", 4, "", "their rates"),
    ("HUB_X", 4, "m", "longitudinal wheel-centre displacement relative to the body (paper's c)"),
    ("HUB_V", 4, "m/s", "longitudinal wheel-centre velocity relative to the body"),
    ("OMEGA", 4, "rad/s", "wheel spin speed"),
    ("TIRE_U", 4, "m", "longitudinal contact deflection (transient slip kappa' = u / sigma_kappa)"),
    ("TIRE_V", 4, "m", "lateral contact deflection (transient slip tan alpha' = v / sigma_alpha)"),
    ("BRAKE", 4, "N*m", "mechanical brake torque magnitude per wheel (after the actuator lag)"),
    ("STEER", 1, "rad", "road-wheel steer angle (bicycle-equivalent, after the steering lag)"),
    ("DIST", 1, "m", "distance travelled (arc length)"),
    ("WORK", 1, "J", "work done on the vehicle by motors, road profile and ride coupling"),
    ("DISSIPATED", 1, "J", "energy dissipated (tyres, brakes, dampers, drag, rolling resistance)"),
)
S = named_indices("S", tuple((n, k) for n, k, _, _ in STATE_BLOCKS))
S.MOTORS = S.SIZE  # type: ignore[attr-defined]  # first motor state

# per-motor states, in this order of blocks of n (one entry per motor)
MOTOR_STATE_BLOCKS: tuple[tuple[str, str, str], ...] = (
    ("TWIST", "rad", "torsion of the rotor-wheel drive line at the wheel"),
    ("ROTOR", "rad/s", "rotor speed relative to its stator (as the resolver measures it)"),
    ("TORQUE", "N*m", "air-gap torque (after the current-loop lag)"),
)

# the rear housing's wind-up (mechanisms.axle_windup), after the motors' states when the axle has it
WINDUP_STATE_BLOCKS: tuple[tuple[str, str, str], ...] = (
    ("windup_r", "rad", "rear axle housing's pitch about the wheel axis (positive as the wheels roll forwards)"),
    ("windup_r_rate", "rad/s", "its rate"),
)

# Parameter vector: per-wheel blocks have 4 entries (FL FR RL RR), per-axle blocks 2 (front, rear).
P = named_indices("P", (
    ("G", 1), ("MASS", 1), ("MASS_BODY", 1), ("SPRUNG_MASS", 1), ("IZ", 1), ("IY", 1), ("IX", 1),
    ("H_SPRUNG", 1), ("RHO_CDA", 1),
    ("WX", 4), ("WY", 4),                       # wheel positions from the CG (planar), m
    ("SX", 4), ("SY", 4),                       # suspension points from the sprung CG, m
    ("K_SUSP", 4), ("C_SUSP", 4), ("FS0", 4),   # spring rate, damper rate, static spring force per corner
    ("BEAM", 2), ("ARB", 2), ("M_U", 2), ("I_U", 2),  # per axle: beam (1) or independent (0), anti-roll bar,
    #                                              unsprung mass per corner (independent) or of the axle (beam),
    #                                              roll inertia of a beam axle
    ("ROAD_AHEAD", 4),                          # how far ahead of the rear axle the wheel meets the road, m
    ("STEERED", 4),                             # 1 where the wheel steers
    ("DRIVEN", 4),                              # number of motors on the wheel
    ("KT", 4), ("CT", 4), ("FZ0", 4), ("N_TIRES", 4),  # tyre radial rate and damping per wheel position
    ("HUB_M", 4), ("HUB_K", 4), ("HUB_C", 4),
    ("J_WHEEL", 4), ("R_ROLL", 1), ("F_RR", 1), ("OMEGA_EPS", 1), ("MIRROR", 4), ("SIGMA_MIN", 1),
    ("KAPPA_LIM", 1), ("TANALPHA_LIM", 1), ("C_LOWSPEED", 4), ("V_DAMP", 1),
    ("N_MOTORS", 1), ("MOTOR_OFF", 1), ("N_OUTPUTS", 1),
    ("TB_MAX", 4), ("TAU_B", 1),
    ("BLAW_ON", 1), ("BLAW_W1", 1), ("BLAW_W2", 1), ("BLAW_G3", 1), ("BLAW_G4", 1), ("BLAW_NORM", 1),
    ("V_LOW", 1), ("TAU_STEER", 1), ("WHEELBASE", 1),
    ("V_STOP", 1), ("STOP_ON", 1),
    ("ROAD_OFF", 1), ("ROAD_N", 1), ("ROAD_S0", 1), ("ROAD_DX", 1),
    ("ENV_HALF", 1), ("TILT", 1),               # issue 24: two-point follower's half spacing (0: point), tilted force
    ("RADIUS_ON", 1), ("R0", 1), ("RHO_FZ0", 1), ("BREFF", 1), ("DREFF", 1), ("FREFF", 1),  # load-dependent radii
    ("AS_ON", 1), ("AS_BODY", 1), ("AS_AHEAD", 1), ("AS_HEIGHT", 1),  # rear links: anti-squat, drive reaction
    ("WINDUP_STATE", 1), ("WINDUP_I", 1), ("WINDUP_K", 1), ("WINDUP_C", 1),  # rear housing's wind-up (0: no state)
    ("N_CONTROLLERS", 1), ("CTRL_OFF", 1),       # the controller table: per controller, its parameter block's
    #                                              offset, its first state, first output and memory index, its kind
    ("ECU_DT", 1), ("ECU_DELAY", 1),             # the control unit's tick (s) and computation delay (ticks)
    ("MF_OFF", 1), ("MF_COMBINED", 1),
    # the tyre by the steady-state lane kernels (laws/pacejka/mf6_lanes.py: an MF 6.x file, or any file whose
    # moments enter the plant), their generation (0: MF 5.2, 1: MF 6.x), the moments on, the inflation pressure
    ("LANES_ON", 1), ("LANES_MF6", 1), ("MOMENTS_ON", 1), ("INFLATION", 1), ("LANES_OFF", 1),
    ("LAW_ON", 1), ("LAW_KIND", 1), ("LAW_OFF", 1), ("LAW_N", 1), ("LAW_X0", 1), ("LAW_DX", 1), ("LAW_PEAK", 1), ("LAW_FZREF", 1),
    ("SCALARS_END", 0),
))

# Columns of one row of the motor table (its own values: ratio, inertia, drive line, envelope, current loop)
M = named_indices("M", (
    ("WHEEL", 1), ("RATIO", 1), ("J_ROTOR", 1), ("C_SHAFT", 1), ("D_SHAFT", 1), ("ETA_GEAR", 1), ("P_EPS_GEAR", 1),
    ("T_PEAK", 1), ("P_PEAK", 1), ("W_MAX", 1), ("T_REGEN", 1), ("P_REGEN", 1), ("W_FADE", 1), ("TAU_I", 1),
    ("KT_MOTOR", 1),
))

# Driver profile table columns (time-major rows): t, pedal, brake, target speed
PROFILE_COLS = 4
BRAKE_MODES = {"blended": 0, "regen": 1, "mechanical": 2}
DRIVER_MODES = {"profile": 0, "speed": 1}

# The signal vector u that the controllers write, in chain order, and the plant reads: the driver's pedals and
# steering command, the friction brake commands per wheel, then per motor the requests that shape the torque
# command (traction and regeneration factors, an additive torque) and the command itself (blocks of n).
U = named_indices("U", (("PEDAL", 1), ("BRAKE_PEDAL", 1), ("STEER_CMD", 1), ("FRICTION", 4)))
U.MOTORS = U.SIZE  # type: ignore[attr-defined]
MOTOR_SIGNAL_BLOCKS: tuple[tuple[str, float, str], ...] = (
    ("traction_factor", 1.0, "fraction of the pedal's motoring torque let through (traction control, 1: all)"),
    ("regen_factor", 1.0, "fraction of the regenerative torque asked for that is let through (1: all)"),
    ("torque_offset", 0.0, "torque added to the command at the rotor, N*m (active damping)"),
    ("motor_command", 0.0, "air-gap torque command at the rotor, N*m (the plant's input)"),
)
TRACTION_FACTOR, REGEN_FACTOR, TORQUE_OFFSET, MOTOR_COMMAND = range(len(MOTOR_SIGNAL_BLOCKS))
MOTOR_SIGNAL_DEFAULTS = tuple(default for _, default, _ in MOTOR_SIGNAL_BLOCKS)
N_FIXED_SIGNALS = U.SIZE
N_MOTOR_SIGNALS = len(MOTOR_SIGNAL_BLOCKS)

# Fixed outputs of model.outputs, in this order (per-wheel blocks of 4)
OUTPUT_BLOCKS: tuple[tuple[str, int, str, str], ...] = (
    ("sideslip", 1, "rad", "vehicle sideslip angle atan(vy/|vx|)"),
    ("wheel_torque", 4, "N*m", "drive or brake torque acting on the wheel"),
    ("fx", 4, "N", "longitudinal tyre force, wheel frame"),
    ("fy", 4, "N", "lateral tyre force, wheel frame"),
    ("fz", 4, "N", "vertical tyre force"),
    ("slip", 4, "1", "longitudinal slip kappa = (omega r_e - v_x)/max(|v_x|, v_low) (SPEC §1)"),
    ("slip_angle", 4, "rad", "slip angle atan(v_y/|v_x|) of the wheel (ISO, as the .tir file)"),
    ("sliding_velocity", 4, "m/s", "V2sk = V2 - omega r_e, contact point velocity relative to the road"),
    ("tire_deflection", 4, "m", "radial tyre deflection, positive when compressed"),
    ("steer_angle", 1, "rad", "road-wheel steer angle (bicycle-equivalent)"),
    ("mz", 4, "N*m", "aligning moment of the wheel position's tyres on the vehicle, about the vertical (ISO, "
                      "positive to the left; 0 unless mechanisms.tyre_moments)"),
    ("my", 4, "N*m", "rolling-resistance moment on the wheel's spin (negative while it rolls forwards)"),
    ("steer_torque", 1, "N*m", "the front tyres' aligning moments summed: the steering's load about the "
                               "vertical, kingpin offsets aside (0 unless mechanisms.tyre_moments)"),
)
O = named_indices("O", tuple((n.upper(), k) for n, k, _, _ in OUTPUT_BLOCKS))
O.MOTORS = O.SIZE  # type: ignore[attr-defined]  # first motor output

# per-motor outputs, blocks of n after the fixed ones
MOTOR_OUTPUT_BLOCKS: tuple[tuple[str, str, str], ...] = (
    ("motor_torque", "N*m", "air-gap torque at the rotor"),
    ("motor_torque_at_wheel", "N*m", "air-gap torque times the reducer ratio"),
    ("phase_current", "A", "q-axis phase current (rms), motor_torque / torque_constant"),
)

# plain integers for compiled code (numba reads enum members, not class attributes)
N_FIXED_STATES = S.SIZE
N_FIXED_OUTPUTS = O.SIZE
N_SCALARS = P.SIZE
MOTOR_COLS = M.SIZE
MOTOR_STATES = len(MOTOR_STATE_BLOCKS)
MOTOR_OUTPUTS = len(MOTOR_OUTPUT_BLOCKS)
MAX_MOTOR_SLOTS = MAX_MOTORS


# ---- compiled accessors of the motor part -----------------------------------------------------------
@nb.njit(cache=False, inline='always')
def n_motors(p):
    """Number of motors of the parameter vector ``p``."""
    return int(p[P.N_MOTORS])


@nb.njit(cache=False, inline='always')
def motor_row(p, j):
    """Offset in ``p`` of motor ``j``'s row of the motor table (add an ``M`` column)."""
    return int(p[P.MOTOR_OFF]) + j * MOTOR_COLS


@nb.njit(cache=False, inline='always')
def motor_wheel(p, j):
    """The wheel (0–3) motor ``j`` drives."""
    return int(p[motor_row(p, j) + M.WHEEL])


@nb.njit(cache=False, inline='always')
def twist(p, j):
    """State index of motor ``j``'s drive-line twist."""
    return N_FIXED_STATES + j


@nb.njit(cache=False, inline='always')
def rotor(p, j):
    """State index of motor ``j``'s rotor speed."""
    return N_FIXED_STATES + int(p[P.N_MOTORS]) + j


@nb.njit(cache=False, inline='always')
def torque(p, j):
    """State index of motor ``j``'s air-gap torque."""
    return N_FIXED_STATES + 2 * int(p[P.N_MOTORS]) + j


@nb.njit(cache=False, inline='always')
def windup_state(p):
    """State index of the rear housing's wind-up angle (its rate follows), or 0 when the axle has no wind-up."""
    return int(p[P.WINDUP_STATE])


@nb.njit(cache=False, inline='always')
def motor_output(p, block, j):
    """Output index of motor ``j`` in per-motor output block ``block`` (0: torque, 1: at wheel, 2: current)."""
    return N_FIXED_OUTPUTS + block * int(p[P.N_MOTORS]) + j


@nb.njit(cache=False, inline='always')
def n_outputs(p):
    """Length of the output vector of ``p``'s layout (plant and controllers)."""
    return int(p[P.N_OUTPUTS])


@nb.njit(cache=False, inline='always')
def n_signals(p):
    """Length of the signal vector ``u`` of ``p``'s layout."""
    return N_FIXED_SIGNALS + N_MOTOR_SIGNALS * int(p[P.N_MOTORS])


@nb.njit(cache=False, inline='always')
def signal(p, block, j):
    """Index in ``u`` of motor ``j``'s signal of ``block`` (:data:`TRACTION_FACTOR` ... :data:`MOTOR_COMMAND`)."""
    return N_FIXED_SIGNALS + block * int(p[P.N_MOTORS]) + j


@nb.njit(cache=False, inline='always')
def reset_signals(p, u):
    """``u`` (:func:`n_signals` long) as before the chain runs: pedals, steering and brakes 0, factors 1, offsets 0."""
    for i in range(N_FIXED_SIGNALS):
        u[i] = 0.0
    n = int(p[P.N_MOTORS])
    for b in range(N_MOTOR_SIGNALS):
        for j in range(n):
            u[N_FIXED_SIGNALS + b * n + j] = MOTOR_SIGNAL_DEFAULTS[b]


#: Columns of a row of the controller table: parameter block offset, first state, first output, first memory
#: index, kind (the controller's index in :func:`tractionosc.bus.controllers.kinds`).
CONTROLLER_COLS = 5


@nb.njit(cache=False, inline='always')
def controller_slots(p, k):
    """``(parameter block offset, first state index, first output index)`` of the ``k``-th controller."""
    row = int(p[P.CTRL_OFF]) + CONTROLLER_COLS * k
    return int(p[row]), int(p[row + 1]), int(p[row + 2])


@nb.njit(cache=False, inline='always')
def memory_slot(p, k):
    """First index of the ``k``-th controller's part of the control unit's memory ``w`` (sampled controllers)."""
    return int(p[int(p[P.CTRL_OFF]) + CONTROLLER_COLS * k + 3])


@nb.njit(cache=False, inline='always')
def n_controllers(p):
    """Length of the chain of controllers."""
    return int(p[P.N_CONTROLLERS])


@nb.njit(cache=False, inline='always')
def controller_kind(p, k):
    """Which controller the ``k``-th of the chain is: its index in :func:`tractionosc.bus.controllers.kinds`."""
    return int(p[int(p[P.CTRL_OFF]) + CONTROLLER_COLS * k + 4])


# ---- the layout of one vehicle -------------------------------------------------------------------------------
@dataclass(frozen=True)
class Layout:
    """What the vehicle description and the chosen controllers make of the vectors: the motors (names, wheels),
    the axles' suspension kinds, the controllers' states and outputs, and from them the names, units and sizes
    of the state and output vectors."""

    motors: tuple[str, ...]
    motor_wheels: tuple[int, ...]
    beam: tuple[bool, bool]  # front, rear
    controller_states: tuple[tuple[str, str, str], ...] = ()  # (name, unit, description), expanded per motor
    controller_outputs: tuple[tuple[str, str, int, str, str], ...] = ()  # output blocks, as output_blocks()
    controller_offsets: tuple[tuple[int, int], ...] = ()  # per controller: its first state, its first output
    windup: bool = False  # the rear housing's wind-up states follow the motors' (mechanisms.axle_windup)

    @classmethod
    def of(cls, bp: BusParameters, controllers=()) -> "Layout":
        """The layout of a parameter set with ``controllers`` (modules of :mod:`.controllers`, chain order)."""
        specs = bp.motor_specs()
        motors = tuple(m.name for m in specs)
        n = len(motors)
        windup = bool(bp.mechanisms.axle_windup) and bp.axles.rear.suspension == "beam"
        n_plant_states = N_FIXED_STATES + MOTOR_STATES * n + (len(WINDUP_STATE_BLOCKS) if windup else 0)
        n_plant_outputs = N_FIXED_OUTPUTS + MOTOR_OUTPUTS * n
        states, outputs, offsets = [], [], []
        for ctrl in controllers:
            offsets.append((n_plant_states + len(states), n_plant_outputs + sum(b[2] for b in outputs)))
            for name, per, unit, desc in ctrl.STATES:
                states += ([(f"{name}_{m}", unit, f"{desc}, motor {m}") for m in motors] if per == "motor"
                           else [(name, unit, desc)])
            for name, per, unit, desc in ctrl.OUTPUTS:
                outputs.append((name, per, n if per == "motor" else 1, unit, desc))
        return cls(motors, tuple(WHEELS.index(m.wheel) for m in specs),
                   (bp.axles.front.suspension == "beam", bp.axles.rear.suspension == "beam"),
                   tuple(states), tuple(outputs), tuple(offsets), windup)

    @property
    def n_motors(self) -> int:
        """Number of traction motors."""
        return len(self.motors)

    @property
    def n_plant_states(self) -> int:
        """Length of the plant's part of the state vector (the controllers' states follow it)."""
        return N_FIXED_STATES + MOTOR_STATES * self.n_motors + (len(WINDUP_STATE_BLOCKS) if self.windup else 0)

    @property
    def windup_index(self) -> int:
        """State index of the rear housing's wind-up angle (its rate follows); 0 when there is none."""
        return N_FIXED_STATES + MOTOR_STATES * self.n_motors if self.windup else 0

    @property
    def n_states(self) -> int:
        """Length of the state vector."""
        return self.n_plant_states + len(self.controller_states)

    @property
    def n_outputs(self) -> int:
        """Length of the output vector."""
        return N_FIXED_OUTPUTS + MOTOR_OUTPUTS * self.n_motors + sum(b[2] for b in self.controller_outputs)

    def driven_wheels(self) -> tuple[str, ...]:
        """Names of the wheels with at least one motor, in wheel order."""
        return tuple(w for i, w in enumerate(WHEELS) if i in self.motor_wheels)

    def _unsprung(self) -> list[tuple[str, str, str]]:
        """Names, units and descriptions of the ``ZU`` block (the ``WU`` block is their rates)."""
        out = []
        for a, axle in enumerate(AXLES):
            tag = axle[0]
            if self.beam[a]:
                out += [(f"zu_{tag}", "m", f"{axle} beam axle heave from static"),
                        (f"phi_{tag}", "rad", f"{axle} beam axle roll (left side up)")]
            else:
                out += [(f"zu_{tag}_{w}", "m", f"{axle} unsprung heave {w} from static") for w in WHEELS[2 * a:2 * a + 2]]
        return out

    def states(self) -> list[tuple[str, str, str]]:
        """``(name, unit, description)`` of every state in order (per-wheel blocks suffixed FL FR RL RR,
        per-motor blocks by motor name)."""
        out = []
        for key, count, unit, desc in STATE_BLOCKS:
            if key == "ZU":
                out += self._unsprung()
            elif key == "WU":
                for name, u, d in self._unsprung():
                    rate = (name.replace("zu_", "wu_") if name.startswith("zu_") else name + "_rate")
                    out.append((rate, u + "/s", d.replace(" from static", "") + " rate"))
            elif count == 1:
                out.append((key.lower(), unit, desc))
            else:
                out += [(f"{key.lower()}_{w}", unit, f"{desc}, {w}") for w in WHEELS]
        for key, unit, desc in MOTOR_STATE_BLOCKS:
            out += [(f"{key.lower()}_{m}", unit, f"{desc}, motor {m}") for m in self.motors]
        if self.windup:
            out += list(WINDUP_STATE_BLOCKS)
        return out + list(self.controller_states)

    def state_names(self) -> list[str]:
        """Names of the state vector's entries, in order."""
        return [n for n, _, _ in self.states()]

    def state_units(self) -> list[str]:
        """Units of the state vector's entries, in the order of :meth:`state_names`."""
        return [u for _, u, _ in self.states()]

    def output_blocks(self) -> list[tuple[str, str, int, str, str]]:
        """``(name, dimension, length, unit, description)`` of each output block in order; dimension is
        ``""`` (one value), ``"wheel"`` or ``"motor"``."""
        out = [(n, "" if k == 1 else "wheel", k, u, d) for n, k, u, d in OUTPUT_BLOCKS]
        out += [(n, "motor", self.n_motors, u, d) for n, u, d in MOTOR_OUTPUT_BLOCKS]
        return out + list(self.controller_outputs)

    def state_index(self, block: str, j: int) -> int:
        """Index of motor ``j``'s state of ``block`` (``"TWIST"``, ``"ROTOR"``, ``"TORQUE"``)."""
        k = [b for b, _, _ in MOTOR_STATE_BLOCKS].index(block)
        return N_FIXED_STATES + k * self.n_motors + j

    def motor_slice(self, block: str) -> slice:
        """The slice of the state vector holding ``block`` of every motor."""
        start = self.state_index(block, 0)
        return slice(start, start + self.n_motors)
