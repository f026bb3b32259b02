"""Named indices of the bus twin's state, parameter and output vectors.

Model code reads ``y[S.VX]``, ``p[P.MASS]`` and, for the four wheels (order ``FL FR RL RR``, §1),
``y[S.OMEGA + w]``: never bare numbers. The enums are :class:`enum.IntEnum`, which numba compiles
as integer constants. Blocks of several entries are declared with their length; the enum member is
the first index of the block.
"""

from __future__ import annotations

from enum import IntEnum

WHEELS = ("FL", "FR", "RL", "RR")
MOTORS = ("RL", "RR")
FRONT = (0, 1)
REAR = (2, 3)


DOCS_OF = {"S": "state", "P": "parameter", "O": "output"}


def _enum(name: str, blocks: tuple[tuple[str, int], ...]) -> type[IntEnum]:
    members, index = {}, 0
    for key, count in blocks:
        members[key] = index
        index += count
    enum = IntEnum(name, members)
    enum.__doc__ = f"Named indices of the twin's {DOCS_OF.get(name, name)} vector (first index of each block)."
    enum.SIZE = index  # type: ignore[attr-defined]
    enum.BLOCKS = blocks  # type: ignore[attr-defined]
    return enum


# name, length, unit, description: the single source of the state list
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
    ("ZU_F", 2, "m", "front unsprung heave FL, FR from static"),
    ("WU_F", 2, "m/s", "front unsprung heave velocity FL, FR"),
    ("ZU_R", 1, "m", "rear beam axle heave from static"),
    ("WU_R", 1, "m/s", "rear beam axle heave velocity"),
    ("PHI_R", 1, "rad", "rear beam axle roll"),
    ("PHI_R_RATE", 1, "rad/s", "rear beam axle roll rate"),
    ("HUB_X", 4, "m", "longitudinal wheel-centre displacement relative to the body (paper's c)"),
    ("HUB_V", 4, "m/s", "longitudinal wheel-centre velocity relative to the body"),
    ("OMEGA", 4, "rad/s", "wheel spin speed"),
    ("TIRE_U", 4, "m", "longitudinal contact deflection (transient slip kappa' = u / sigma_kappa)"),
    ("TIRE_V", 4, "m", "lateral contact deflection (transient slip tan alpha' = v / sigma_alpha)"),
    ("TWIST", 2, "rad", "torsion of the rotor-wheel drive line at the wheel, RL, RR"),
    ("ROTOR", 2, "rad/s", "rotor speed RL, RR"),
    ("TORQUE", 2, "N*m", "air-gap torque RL, RR (after the current-loop lag)"),
    ("BRAKE", 4, "N*m", "mechanical brake torque magnitude per wheel (after the actuator lag)"),
    ("STEER", 1, "rad", "road-wheel steer angle (bicycle-equivalent, after the steering lag)"),
    ("SPEED_INT", 1, "m", "integral of the speed error of the driver's PI controller"),
    ("DIST", 1, "m", "distance travelled (arc length)"),
    ("WORK", 1, "J", "work done on the vehicle by motors, road profile and ride coupling"),
    ("DISSIPATED", 1, "J", "energy dissipated (tyres, brakes, dampers, drag, rolling resistance)"),
)

S = _enum("S", tuple((n, k) for n, k, _, _ in STATE_BLOCKS))


def state_names() -> list[str]:
    """Names of the state vector's entries in order (per-wheel blocks suffixed FL FR RL RR, per-motor RL RR)."""
    names = []
    for key, count, _, _ in STATE_BLOCKS:
        if count == 1:
            names.append(key.lower())
        else:
            labels = WHEELS if count == 4 else (("FL", "FR") if key.endswith("_F") else MOTORS)
            names.extend(f"{key.lower()}_{w}" for w in labels)
    return names


def state_units() -> list[str]:
    """Units of the state vector's entries, in the order of :func:`state_names`."""
    return [unit for _, count, unit, _ in STATE_BLOCKS for _ in range(count)]


# Parameter vector. Per-wheel blocks have 4 entries (FL FR RL RR), per-motor blocks 2 (RL RR).
P = _enum("P", (
    ("G", 1), ("MASS", 1), ("MASS_BODY", 1), ("SPRUNG_MASS", 1), ("IZ", 1), ("IY", 1), ("IX", 1),
    ("H_SPRUNG", 1), ("RHO_CDA", 1),
    ("WX", 4), ("WY", 4),                       # wheel positions from the CG (planar), m
    ("SX", 4), ("SY", 4),                       # suspension points from the sprung CG, m
    ("K_SUSP", 4), ("C_SUSP", 4), ("FS0", 4),   # spring rate, damper rate, static spring force per corner
    ("ARB_F", 1), ("ARB_R", 1), ("TRACK_F", 1), ("TRACK_R", 1),
    ("M_UF", 1), ("M_AXLE", 1), ("I_AXLE", 1),
    ("KT", 4), ("CT", 4), ("FZ0", 4), ("N_TIRES", 4),  # tyre radial rate and damping per wheel position
    ("HUB_M", 4), ("HUB_K", 4), ("HUB_C", 4),
    ("J_WHEEL", 4), ("R_ROLL", 1), ("F_RR", 1), ("OMEGA_EPS", 1), ("MIRROR", 4), ("SIGMA_MIN", 1),
    ("KAPPA_LIM", 1), ("TANALPHA_LIM", 1), ("C_LOWSPEED", 4), ("V_DAMP", 1),
    ("RATIO", 1), ("J_ROTOR", 1), ("C_SHAFT", 1), ("D_SHAFT", 1), ("ETA_GEAR", 1), ("P_EPS_GEAR", 1),
    ("T_PEAK", 1), ("P_PEAK", 1), ("W_MAX", 1), ("T_REGEN", 1), ("P_REGEN", 1), ("W_FADE", 1), ("TAU_I", 1),
    ("KT_MOTOR", 1),
    ("TB_MAX", 4), ("TAU_B", 1), ("BRAKE_MODE", 1),
    ("BLAW_ON", 1), ("BLAW_W1", 1), ("BLAW_W2", 1), ("BLAW_G3", 1), ("BLAW_G4", 1), ("BLAW_NORM", 1),
    ("TCS_ON", 1), ("TCS_THRESHOLD", 1), ("TCS_GAIN", 1), ("V_LOW", 1),
    ("DRIVER_MODE", 1), ("KP_SPEED", 1), ("KI_SPEED", 1), ("TAU_STEER", 1), ("STEER_MAX", 1),
    ("LOOKAHEAD_MIN", 1), ("LOOKAHEAD_TIME", 1), ("WHEELBASE", 1), ("STEER_ON", 1),
    ("V_STOP", 1), ("STOP_ON", 1),
    ("ROAD_OFF", 1), ("ROAD_N", 1), ("ROAD_S0", 1), ("ROAD_DX", 1),
    ("PATH_OFF", 1), ("PATH_N", 1), ("PATH_DS", 1),
    ("PROFILE_OFF", 1), ("PROFILE_N", 1),
    ("MF_OFF", 1), ("MF_COMBINED", 1),
    ("LAW_ON", 1), ("LAW_KIND", 1), ("LAW_OFF", 1), ("LAW_N", 1), ("LAW_X0", 1), ("LAW_DX", 1), ("LAW_PEAK", 1), ("LAW_FZREF", 1),
    ("SCALARS_END", 0),
))

# Driver profile table columns (time-major rows): t, pedal, brake, target speed
PROFILE_COLS = 4
BRAKE_MODES = {"blended": 0, "regen": 1, "mechanical": 2}
DRIVER_MODES = {"profile": 0, "speed": 1}

# Outputs of model.outputs, in this order (per-wheel blocks of 4, per-motor of 2)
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
    ("motor_torque", 2, "N*m", "air-gap torque at the rotor"),
    ("motor_torque_at_wheel", 2, "N*m", "air-gap torque times the reducer ratio"),
    ("phase_current", 2, "A", "q-axis phase current (rms), motor_torque / torque_constant"),
    ("pedal", 1, "1", "accelerator pedal 0-1"),
    ("brake_pedal", 1, "1", "brake pedal 0-1"),
    ("steer_angle", 1, "rad", "road-wheel steer angle (bicycle-equivalent)"),
)
O = _enum("O", tuple((n.upper(), k) for n, k, _, _ in OUTPUT_BLOCKS))

# plain integers for compiled code (numba reads enum members, not class attributes)
N_STATES = S.SIZE
N_OUTPUTS = O.SIZE
N_SCALARS = P.SIZE
