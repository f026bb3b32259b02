"""Typed, frozen schemas of the bus parameter file (SPEC §6, §10). All values SI.

Each section is a pydantic model with ``extra="forbid"`` (unknown keys are errors), constraints on
every number (physically impossible values are refused when the object is built) and, through
:func:`~tractionosc.params.fields.quantity`, the unit kind used to read ``"275 mm"``-style input.
Where a value is the paper's, its source says "Klimov 2023 Table 2"; every other value is an
engineering estimate whose reasoning is stored beside it in the preset file.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Annotated, Literal

from pydantic import BaseModel, Field, ValidationError, create_model, field_validator, model_validator

from .fields import FROZEN, quantity

G = 9.80665  # m/s², standard gravity (the axle loads of Table 2 are masses in kg)


class Vehicle(BaseModel):
    """Masses, dimensions, inertias and aerodynamics of the bus."""
    model_config = FROZEN
    mass: float = quantity("mass", "gross vehicle mass", gt=0)
    front_axle_load: float = quantity("mass", "static front axle load (as mass)", gt=0)
    rear_axle_load: float = quantity("mass", "static rear axle load (as mass)", gt=0)
    length: float = quantity("length", "overall length", gt=0)
    width: float = quantity("length", "overall width", gt=0)
    height: float = quantity("length", "overall height", gt=0)
    wheelbase: float = quantity("length", "wheelbase", gt=0)
    front_track: float = quantity("length", "front track", gt=0)
    rear_track: float = quantity("length", "rear track (between dual-tyre centres)", gt=0)
    cg_height: float = quantity("length", "height of the centre of gravity above ground", gt=0)
    yaw_inertia: float = quantity("inertia", "sprung-mass yaw moment of inertia", gt=0)
    pitch_inertia: float = quantity("inertia", "sprung-mass pitch moment of inertia", gt=0)
    roll_inertia: float = quantity("inertia", "sprung-mass roll moment of inertia", gt=0)
    frontal_area: float = quantity("area", "frontal area", gt=0)
    drag_coefficient: float = quantity("dimensionless", "aerodynamic drag coefficient", gt=0, lt=2)

    @model_validator(mode="after")
    def _axle_loads_add_up(self) -> "Vehicle":
        total = self.front_axle_load + self.rear_axle_load
        if abs(total - self.mass) > 0.005 * self.mass:
            raise ValueError(f"front_axle_load + rear_axle_load = {total:g} kg differs from mass = "
                             f"{self.mass:g} kg by more than 0.5 %")
        if self.wheelbase >= self.length:
            raise ValueError(f"wheelbase {self.wheelbase:g} m is not shorter than the length {self.length:g} m")
        if max(self.front_track, self.rear_track) > self.width:
            raise ValueError("a track is wider than the vehicle")
        return self

    @property
    def front_axle_distance(self) -> float:
        """Distance CG → front axle (m), from the static axle loads: a = L · m_r / m."""
        return self.wheelbase * self.rear_axle_load / (self.front_axle_load + self.rear_axle_load)


class Suspension(BaseModel):
    """Air springs, dampers, anti-roll bars and unsprung masses."""
    model_config = FROZEN
    front_type: str = Field(description="front suspension type")
    rear_type: str = Field(description="rear suspension type")
    front_stiffness: float = quantity("stiffness", "front air-spring rate per wheel", gt=0)
    front_damping: float = quantity("damping", "front damper rate per wheel", ge=0)
    rear_stiffness: float = quantity("stiffness", "rear air-spring rate per side of the beam axle", gt=0)
    rear_damping: float = quantity("damping", "rear damper rate per side", ge=0)
    front_unsprung_mass: float = quantity("mass", "unsprung mass per front wheel", gt=0)
    rear_axle_mass: float = quantity("mass", "rear unsprung mass: the beam axle with motors and wheels (an "
                                     "independent rear axle: both corners together)", gt=0)
    rear_axle_roll_inertia: float = quantity("inertia", "roll inertia of the rear beam axle", gt=0)
    front_axle_roll_inertia: float | None = quantity("inertia", "roll inertia of the front axle if it is a beam "
                                                     "(axles.front.suspension = \"beam\"); unused otherwise",
                                                     default=None, gt=0)
    front_spring_track: float = quantity("length", "lateral distance between the front air springs", gt=0)
    rear_spring_track: float = quantity("length", "lateral distance between the rear air springs", gt=0)
    front_antiroll_stiffness: float = quantity("torsional_stiffness", "front anti-roll bar, body roll", ge=0)
    rear_antiroll_stiffness: float = quantity("torsional_stiffness", "rear anti-roll bar, body roll", ge=0)
    longitudinal_damping: float = quantity("damping", "damping of the wheel-centre longitudinal compliance, "
                                           "per tyre", ge=0)


class Tire(BaseModel):
    """The tyre: its .tir file, radii, radial and longitudinal stiffness and damping, wheel inertias."""
    model_config = FROZEN
    size: str = Field(description="tyre size designation")
    tir_file: str = Field(description="Magic Formula property file (package data or a path)")
    tir_scaling: str = Field(description="how the .tir file is adapted to the size")
    rear_dual: bool = Field(description="dual tyres on the rear axle")
    unloaded_radius: float = quantity("length", "unloaded radius", gt=0)
    rolling_radius: float = quantity("length", "effective rolling radius", gt=0)
    vertical_stiffness: float = quantity("stiffness", "radial stiffness per tyre", gt=0)
    vertical_damping: float = quantity("damping", "radial damping per tyre", ge=0)
    longitudinal_stiffness: float = quantity("stiffness", "paper's c: longitudinal compliance per tyre", gt=0)
    rolling_resistance: float = quantity("dimensionless", "rolling resistance coefficient (the twin's M_y = -f F_z "
                                         "R_l; with mechanisms.tyre_moments the .tir file's M_y instead)", ge=0, lt=0.05)
    inflation_pressure: float | None = quantity("pressure", "inflation pressure of an MF 6.1 / 6.2 .tir file's "
                                                "pressure model (omitted: the file's INFLPRES)", default=None,
                                                gt=0, le=2.0e6)
    low_speed_damping: float = quantity("damping", "carcass damping of the contact deflection below 2 m/s, per tyre",
                                        ge=0)
    front_wheel_inertia: float = quantity("inertia", "spin inertia of one front wheel with tyre", gt=0)
    rear_wheel_inertia: float = quantity("inertia", "spin inertia of one rear (dual) wheel set", gt=0)

    @field_validator("size")
    @classmethod
    def _size_format(cls, value: str) -> str:
        if not re.fullmatch(r"\d{3}/\d{2} ?R ?\d{2}(\.\d)?", value.strip()):
            raise ValueError(f"size {value!r} is not of the form 275/70 R22.5")
        return value

    @model_validator(mode="after")
    def _radii(self) -> "Tire":
        if not 0.8 * self.unloaded_radius <= self.rolling_radius <= self.unloaded_radius:
            # a loaded tyre rolls on 93–98 % of its unloaded radius (Pacejka 2012, §7.2); 80 % is a flat tyre
            raise ValueError(f"rolling_radius {self.rolling_radius:g} m must lie between 0.8 and 1 × unloaded_radius "
                             f"{self.unloaded_radius:g} m")
        return self


class Drive(BaseModel):
    """The drive line between rotor and wheel: reducer ratio, rotor inertia, c_m and its damping."""
    model_config = FROZEN
    gear_ratio: float = quantity("dimensionless", "wheel reducer ratio (rotor / wheel speed)", gt=1)
    rotor_inertia: float = quantity("inertia", "rotor inertia at the rotor", gt=0)
    shaft_stiffness: float = quantity("torsional_stiffness", "c_m between rotor and wheel, at the wheel", gt=0)
    shaft_damping: float = quantity("torsional_damping", "damping between rotor and wheel, at the wheel", ge=0)
    gear_efficiency: float = quantity("dimensionless", "reducer efficiency", gt=0, le=1)


class Motor(BaseModel):
    """The traction motor's torque and power envelope, regeneration limits and current loop."""
    model_config = FROZEN
    count: int | None = Field(None, description="number of traction motors; when given it must equal the number "
                              "of [motors] tables", ge=1)
    motor_type: str = Field(description="machine type")
    peak_torque: float = quantity("torque", "peak torque at the rotor", gt=0)
    peak_power: float = quantity("power", "peak mechanical power", gt=0)
    max_speed: float = quantity("angular_speed", "maximum rotor speed", gt=0)
    regen_torque: float = quantity("torque", "peak regenerative torque at the rotor", gt=0)
    regen_power: float = quantity("power", "peak regenerative power", gt=0)
    current_loop_time_constant: float = quantity("time", "first-order lag of the torque (current) loop", gt=0)
    torque_constant: float = quantity("torque_per_current", "torque per phase current (rms)", gt=0)
    regen_fade_speed: float = quantity("angular_speed", "rotor speed below which regeneration fades to 0", gt=0)

    @property
    def base_speed(self) -> float:
        """Rotor speed where the constant-torque and constant-power limits meet (rad/s)."""
        return self.peak_power / self.peak_torque

    @model_validator(mode="after")
    def _envelope(self) -> "Motor":
        if self.base_speed >= self.max_speed:
            raise ValueError(f"base speed peak_power/peak_torque = {self.base_speed:.1f} rad/s is not below "
                             f"max_speed = {self.max_speed:.1f} rad/s")
        return self


class Brake(BaseModel):
    """Friction brakes: maximum torques and actuator lag."""
    model_config = FROZEN
    front_max_torque: float = quantity("torque", "maximum brake torque per front wheel", gt=0)
    rear_max_torque: float = quantity("torque", "maximum brake torque per rear wheel", gt=0)
    actuator_time_constant: float = quantity("time", "first-order lag of the brake actuator", gt=0)


class Road(BaseModel):
    """Road friction and the ISO 8608 class and seed of its profile."""
    model_config = FROZEN
    mu: float = quantity("dimensionless", "peak tyre-road friction coefficient", gt=0, le=1.5)
    iso8608_class: str = Field(description="ISO 8608 road class A–H")
    seed: int = Field(description="seed of the random road profile", ge=0)
    coherence: Literal["independent", "isotropic", "exponential"] = Field(
        "independent", description="coherence of the left and right tracks (tractionosc.bus.road): independent; "
        "isotropic (Dodds & Robson 1973: rho = kB K1(kB), no free parameter); exponential (rho = exp(-a n B))")
    coherence_decay: float = quantity("dimensionless", "exponential coherence: a in rho(n) = exp(-a n B)",
                                      default=1.0, ge=0)
    track_separation: float | None = quantity("length", "lateral distance B of the two road tracks (omitted: the "
                                              "mean of the front and rear tracks)", default=None, gt=0)

    @field_validator("iso8608_class")
    @classmethod
    def _road_class(cls, value: str) -> str:
        value = value.strip().upper()
        if value not in tuple("ABCDEFGH"):
            raise ValueError(f"road class {value!r} is not one of A, B, C, D, E, F, G, H")
        return value


class TractionControl(BaseModel):
    """The slip traction control: a PI slip controller on the control unit (``method = "pi"``), or the static
    torque cut above a slip threshold of the paper's era (``"threshold"``, which limit-cycles: issue 11)."""
    model_config = FROZEN
    enabled: bool = Field(description="slip-based torque reduction on")
    method: Literal["pi", "threshold"] = Field(
        "pi", description="pi: PI control of the slip measured from the rotor speed, with anti-windup, on the "
        "control unit's clock; threshold: static torque cut above slip_threshold (ideal sensors, continuous)")
    slip_threshold: float = quantity("dimensionless", "κ above which torque is reduced (pi method: where the "
                                    "controller engages)", gt=0, lt=1)
    gain: float = quantity("dimensionless", "threshold method: torque reduction per unit κ above threshold "
                           "(fraction)", gt=0)
    target_slip: float = quantity("dimensionless", "pi method: the slip the controller holds a spinning wheel at",
                                  default=0.04, gt=0, lt=1)
    kp: float = quantity("dimensionless", "pi method: fraction of the motoring torque cut per unit of slip above "
                         "the target", default=4.0, gt=0)
    ki: float = quantity("frequency", "pi method: fraction of the motoring torque cut per second per unit of slip "
                         "above the target", default=40.0, ge=0)


class Ecu(BaseModel):
    """The control unit the sampled controllers run on (traction control, active damping, regeneration
    limiter): its clock and its computation delay."""
    model_config = FROZEN
    sample_rate: float = quantity("frequency", "control-loop rate: sensors read and commands written once per "
                                  "tick, held in between (zero-order hold)", default=1000.0, ge=50.0, le=20000.0)
    delay_samples: int = Field(1, description="computation delay in ticks: a command computed from the "
                               "measurements of tick k acts from tick k + delay", ge=0, le=4)


class Mechanisms(BaseModel):
    """Paths by which traction and vertical motion feed each other (issue 24), each switchable so that its effect
    can be measured; all off reproduces the twin before them."""
    model_config = FROZEN
    tilted_contact: bool = Field(False, description="the contact force normal to the effective road plane: a "
                                 "component -F_z * slope along the road on each wheel centre")
    enveloping: bool = Field(False, description="the road as the tyre feels it: the two-point follower (Zegelaar "
                             "1998, Schmeitz 2004) instead of the point under the wheel centre")
    enveloping_spacing: float = quantity("length", "the two-point follower's spacing l_s (about 0.8 x the contact "
                                         "length)", default=0.28, gt=0, le=2.0)
    anti_squat: bool = Field(False, description="the rear axle's links turn its longitudinal tyre forces into a "
                             "vertical force pair between body and axle, F_x tan(theta) (anti-squat and anti-lift)")
    drive_reaction: Literal["housing", "body"] = Field(
        "housing", description="where the rear wheels' drive and brake torques react: on the axle housing (a portal "
        "axle with hub motors: tan(theta) from the contact patch to the links' instant centre) or on the body "
        "(inboard motors with drive shafts: from the wheel centre)")
    rear_instant_centre_ahead: float = quantity("length", "side-view instant centre of the rear axle's links: "
                                                "distance ahead of the axle", default=4.0, gt=0.05, le=100.0)
    rear_instant_centre_height: float = quantity("length", "side-view instant centre of the rear axle's links: "
                                                 "height above the road", default=0.35, ge=0.0, le=5.0)
    load_dependent_radius: bool = Field(False, description="the effective rolling radius from the .tir file's BREFF, "
                                        "DREFF, FREFF at the tyre's deflection, and the loaded radius R0 - rho as the "
                                        "arm of F_x (instead of one rolling_radius for both)")
    axle_windup: bool = Field(False, description="the rear beam axle's housing pitches about the wheel axis (a "
                              "state), held by the links' bushings: the drive and brake torques react on it, and the "
                              "torque the links carry makes the force pair (needs anti_squat and drive_reaction = "
                              "\"housing\"; an independent rear axle has no housing to wind up, and no such state)")
    rear_axle_pitch_inertia: float = quantity("inertia", "pitch inertia of the rear axle housing with its motors and "
                                              "reducers about the wheel axis (not the wheels' spin)", default=60.0,
                                              gt=0, le=1.0e4)
    windup_stiffness: float = quantity("torsional_stiffness", "the links' resistance to the housing's pitch "
                                       "relative to the body (bushings in series)", default=5.0e6, gt=0, le=1.0e9)
    windup_damping: float = quantity("torsional_damping", "the bushings' damping of that pitch", default=4.0e3,
                                     ge=0, le=1.0e7)

    tyre_moments: bool = Field(False, description="the .tir file's moments enter the plant: the aligning moment "
                               "M_z on the body's yaw (and the steering torque output), the rolling-resistance "
                               "moment M_y on the wheels' spin instead of tire.rolling_resistance")

    @model_validator(mode="after")
    def _windup_links(self) -> "Mechanisms":
        if self.axle_windup and not self.anti_squat:
            raise ValueError("axle_windup = true needs anti_squat = true: the wind-up is held by the rear links, "
                             "whose instant centre the anti-squat geometry gives")
        if self.axle_windup and self.drive_reaction != "housing":
            raise ValueError("axle_windup = true needs drive_reaction = \"housing\": with inboard motors the housing "
                             "carries no drive torque to wind it up")
        return self


#: Overrides that switch every mechanism of issue 24 off and make the tracks independent: the twin before them
#: (``tests/test_bus_regression.py`` pins its figures; ``--set`` each to measure what the mechanisms change).
MECHANISMS_OFF: dict[str, object] = {
    "mechanisms.tilted_contact": False, "mechanisms.enveloping": False, "mechanisms.anti_squat": False,
    "mechanisms.load_dependent_radius": False, "mechanisms.axle_windup": False, "mechanisms.tyre_moments": False,
    "road.coherence": "independent"}


class Sensors(BaseModel):
    """The channels as the paper's loggers saw them (issue 24): the ABS wheel-speed sensor, the inverter's torque
    estimate and the rate they are logged at (:mod:`tractionosc.bus.sensors`)."""
    model_config = FROZEN
    abs_teeth: int = Field(100, description="teeth of the ABS tone ring (the sensor gives one edge a tooth)",
                           ge=4, le=1000)
    abs_timeout: float = quantity("time", "after this long without an edge the ABS speed falls as one tooth pitch "
                                  "over the time since the last edge", default=0.1, gt=0, le=10.0)
    torque_estimate_time_constant: float = quantity(
        "time", "first-order lag of the inverter's torque estimate (from its measured phase currents)",
        default=0.002, ge=0, le=1.0)
    logger_rate: float = quantity("frequency", "rate the sensor channels are sampled and held at (CAN)",
                                  default=100.0, gt=0, le=10000.0)


class ActiveDamping(BaseModel):
    """Active damping of the drive line: a torque correction of each motor from a measured speed (issue 11)."""
    model_config = FROZEN
    enabled: bool = Field(False, description="active damping on")
    signal: Literal["speed_difference", "wheel_speed"] = Field(
        "speed_difference", description="speed_difference: the rotor speed over the ratio minus the wheel speed "
        "(the drive line's twist rate, a virtual damper across the shaft); wheel_speed: the band-passed wheel speed "
        "(a damper from the wheel to the road's frame)")
    gain: float = quantity("torsional_damping", "torque correction at the wheel per rad/s of the signal",
                           default=5000.0, ge=0)
    band_low: float = quantity("frequency", "wheel_speed signal: low edge of its band-pass", default=2.0, gt=0)
    band_high: float = quantity("frequency", "wheel_speed signal: high edge of its band-pass", default=30.0, gt=0)
    max_torque: float = quantity("torque", "largest correction at the wheel (either sign)", default=3000.0, gt=0)
    inertia_compensation: bool = Field(False, description="add the rotor-inertia decoupling J_r i dw_w/dt at the "
                                       "rotor (the wheel-speed sensor differentiated in [feedforward_low, "
                                       "feedforward_high]): the rotor follows the wheel's road-driven speed "
                                       "changes, so the shaft does not carry them (issue 25)")
    feedforward_low: float = quantity("frequency", "inertia compensation: low edge of the differentiated band (no "
                                      "correction from the bus's own acceleration)", default=1.0, gt=0)
    feedforward_high: float = quantity("frequency", "inertia compensation: high edge of the band", default=60.0,
                                       gt=0)
    feedforward_max: float = quantity("torque", "inertia compensation: largest correction, at the wheel (either "
                                      "sign)", default=5000.0, gt=0)
    feedforward_share: float = quantity("dimensionless", "inertia compensation: the share of the rotor's inertia "
                                        "compensated (1: the rotor follows the wheel exactly)", default=1.0, gt=0,
                                        le=1.5)
    feedforward_slip: float = quantity("dimensionless", "inertia compensation: the wheel-sensor slip up to which it "
                                       "acts in full, fading to none at twice it (at the tyre's friction limit a "
                                       "wheel without its rotor's inertia is unstable)", default=0.02, gt=0, le=0.5)


class DrivabilityFilter(BaseModel):
    """The accelerator pedal's torque request shaped before the powertrain (issue 25): a critically damped
    second-order filter, as a drivability filter in a production drive controller."""
    model_config = FROZEN
    enabled: bool = Field(False, description="drivability filter on")
    time_constant: float = quantity("time", "each of the two first-order stages (10 % settling of a step at 3.89 "
                                    "time constants; 0: no filter)", default=0.08, ge=0, le=2)


class RegenLimiter(BaseModel):
    """Regeneration limited while the onset detector sees an oscillation zone (issue 11, the paper's
    recommendation for intensive braking)."""
    model_config = FROZEN
    enabled: bool = Field(False, description="regeneration limiter on")
    band_low: float = quantity("frequency", "detector band, low edge", default=3.0, gt=0)
    band_high: float = quantity("frequency", "detector band, high edge", default=15.0, gt=0)
    min_amplitude: float = quantity("angular_speed", "detector: smallest oscillation amplitude of the wheel speed "
                                    "(measured at the rotor, over the ratio) that confirms a zone", default=0.3, gt=0)
    noise_floor: float = quantity("angular_speed", "detector's starting noise floor (amplitude of the band-passed "
                                  "measured wheel speed on a quiet road)", default=0.02, gt=0)
    floor_factor: float = quantity("dimensionless", "fraction of the regenerative torque kept while a zone is open",
                                   default=0.0, ge=0, lt=1)
    ramp_down: float = quantity("frequency", "rate the regenerative fraction falls at in a zone (per second)",
                                default=5.0, gt=0)
    ramp_up: float = quantity("frequency", "rate it is restored at after the zone (per second)", default=0.1, gt=0)
    backoff: float = quantity("dimensionless", "after a zone the fraction is restored only up to this share of "
                              "the fraction at which the zone was confirmed (the limit learnt)", default=0.7, gt=0, le=1)


class Driver(BaseModel):
    """The driver model: speed-following PI and pure-pursuit steering."""
    model_config = FROZEN
    speed_kp: float = quantity("inverse_speed", "speed-following PI: pedal per m/s of speed error", gt=0)
    speed_ki: float = quantity("per_length", "speed-following PI: pedal per m of integrated error", ge=0)
    steer_time_constant: float = quantity("time", "first-order lag of the steering", gt=0)
    max_steer: float = quantity("angle", "largest road-wheel steer angle", gt=0, lt=1.2)
    lookahead_min: float = quantity("length", "pure-pursuit look-ahead at low speed", gt=0)
    lookahead_time: float = quantity("time", "pure-pursuit look-ahead time (look-ahead = time x speed)", ge=0)
    response_time: float = quantity("time", "speed mode: first-order lag from the speed-following PI's pedal and "
                                    "brake commands to the pedals (the driver's neuromuscular response; 0: none)",
                                    default=0.2, ge=0, le=5)


class FatigueComponent(BaseModel):
    """S–N data of one drive-line component, in loads at the wheel (torque, wheel revolutions), for
    ``tractionosc damage`` (issue 28; the equations in :mod:`tractionosc.fatigue.sn`)."""
    model_config = FROZEN
    description: str = Field(description="what the component is and which failure mode its curve describes")
    method: Literal["ldd", "rainflow"] = Field(
        description="ldd: damage from the revolutions spent at each torque (load duration distribution, gears by "
        "ISO 6336-6, rolling bearings by ISO 281); rainflow: damage from rainflow-counted torque cycles (shafts)")
    reference_load: float = quantity("torque", "ldd: the torque at the wheel the component endures for "
                                     "reference_cycles revolutions; rainflow: the torque range it endures for "
                                     "reference_cycles cycles", gt=0)
    reference_cycles: float = quantity("dimensionless", "revolutions (ldd) or cycles (rainflow) at reference_load",
                                       gt=0)
    exponent: float = quantity("dimensionless", "slope k of the S-N curve in torque, N = N_ref (L_ref / L)^k",
                               gt=0, le=50)
    knee_cycles: float | None = quantity("dimensionless", "revolutions or cycles at the knee of the curve (none: "
                                         "one slope everywhere)", default=None, gt=0)
    beyond_knee: Literal["cutoff", "haibach", "miner"] = Field(
        "haibach", description="below the knee's load: cutoff (an endurance limit, no damage), haibach (slope "
        "2k - 1) or miner (the same slope k, elementary Miner)")
    mean_correction: Literal["none", "goodman"] = Field(
        "none", description="rainflow: none, or goodman (range / (1 - |mean| / ultimate_load))")
    ultimate_load: float | None = quantity("torque", "goodman: the static torque at which the component fails",
                                           default=None, gt=0)
    speed_ratio: float = quantity("dimensionless", "ldd: the component's revolutions per wheel revolution (1 for "
                                  "the reducer's output gear, the reducer ratio for a bearing on the rotor)",
                                  default=1.0, gt=0)

    @model_validator(mode="after")
    def _consistent(self) -> "FatigueComponent":
        if self.mean_correction == "goodman":
            if self.method != "rainflow":
                raise ValueError("mean_correction = \"goodman\" applies to method = \"rainflow\" only")
            if self.ultimate_load is None:
                raise ValueError("mean_correction = \"goodman\" needs ultimate_load")
        return self


class Numerics(BaseModel):
    """The twin's numerical constants: floors and smoothing widths that keep its right-hand side an ordinary,
    smooth ODE (none is a property of the bus; defaults are the values the validation was run with)."""
    model_config = FROZEN
    brake_holding_speed: float = quantity("angular_speed", "ω_ε: the Coulomb brake and rolling-resistance torques "
                                          "are T sat(ω/ω_ε), holding a locked wheel inside |ω| < ω_ε", default=1.0, gt=0)
    relaxation_length_floor: float = quantity("length", "floor of the relaxation lengths σκ, σα", default=0.05, gt=0)
    slip_windup_limit: float = quantity("dimensionless", "|κ'| at which the longitudinal contact deflection stops "
                                        "growing (deep sliding)", default=1.5, gt=0)
    slip_angle_windup_limit: float = quantity("dimensionless", "|tan α'| at which the lateral contact deflection "
                                              "stops growing", default=3.0, gt=0)
    slip_speed_floor: float = quantity("speed", "v_low: the slip κ = (ω r − v)/max(|v|, v_low) of §1 and the "
                                       "traction control's", default=0.5, gt=0)
    low_speed_damping_window: float = quantity("speed", "below this speed the carcass damper fades in",
                                               default=2.0, gt=0)
    reducer_power_switch: float = quantity("power", "P_ε: the reducer efficiency switches with the power flow as "
                                           "tanh(P/P_ε)", default=500.0, gt=0)
    standstill_speed: float = quantity("speed", "a run that stops at standstill ends when vx falls through this",
                                       default=0.05, gt=0)


WHEEL_POSITIONS = ("FL", "FR", "RL", "RR")
#: Most motors the compiled twin carries (two per wheel): its scratch buffers are sized by it.
MAX_MOTORS = 8


class Axle(BaseModel):
    """One axle of the two-axle vehicle: whether it steers, its suspension kind, single or dual tyres."""
    model_config = FROZEN
    steered: bool = Field(description="the driver steers this axle (Ackermann, pure pursuit)")
    suspension: Literal["independent", "beam"] = Field(
        description="independent: each corner heaves alone; beam: the axle heaves and rolls as one body")
    dual_tires: bool | None = Field(None, description="dual tyres on each wheel (omitted: tire.rear_dual for "
                                    "the rear axle, single tyres at the front)")


class Axles(BaseModel):
    """The two axles, front and rear (wheels FL FR on the front, RL RR on the rear, SPEC §1)."""
    model_config = FROZEN
    front: Axle = Axle(steered=True, suspension="independent")
    rear: Axle = Axle(steered=False, suspension="beam")

    @model_validator(mode="after")
    def _front_steers(self) -> "Axles":
        if self.rear.steered:
            raise ValueError("a steered rear axle is not modelled (the driver's pure pursuit steers the front "
                             "axle): axles.rear.steered must be false")
        return self


#: Keys of a motor's own block: every key of [drive] and [motor] that is a number of that motor.
PER_MOTOR_SECTIONS = {"drive": Drive, "motor": Motor}
PER_MOTOR_KEYS = {name: section for section, model in PER_MOTOR_SECTIONS.items()
                  for name, info in model.model_fields.items() if info.annotation is float}


def _per_motor_field(section: str, name: str):
    info = PER_MOTOR_SECTIONS[section].model_fields[name]
    annotation = Annotated[float, *info.metadata] | None
    return annotation, Field(None, description=f"this motor's {section}.{name} (omitted: the shared value) — "
                             f"{info.description}", json_schema_extra=info.json_schema_extra)


def _check_wheel(value: str | None) -> str | None:
    if value is not None and value not in WHEEL_POSITIONS:
        raise ValueError(f"wheel {value!r} is not one of {', '.join(WHEEL_POSITIONS)}")
    return value


MotorBlock = create_model(
    "MotorBlock", __config__=FROZEN, __doc__="One traction motor: the wheel it drives and the values of its own "
    "that differ from the shared [drive] and [motor] sections.",
    __validators__={"_wheel": field_validator("wheel")(lambda cls, v: _check_wheel(v))},
    wheel=(str | None, Field(None, description=f"the wheel it drives: {', '.join(WHEEL_POSITIONS)} (omitted: the "
                             "motor's name, when that is a wheel position)")),
    **{name: _per_motor_field(section, name) for name, section in PER_MOTOR_KEYS.items()})


@dataclass(frozen=True)
class MotorSpec:
    """A motor resolved: its name, wheel, and its full drive-line and motor values (shared ones where it has none
    of its own)."""

    name: str
    wheel: str
    drive: Drive
    motor: Motor


def _paper_motors() -> dict:
    return {w: MotorBlock() for w in ("RL", "RR")}


class BusParameters(BaseModel):
    """The whole parameter file of the bus digital twin."""

    model_config = FROZEN
    name: str = Field(description="preset name")
    description: str = Field(description="one line on what the preset is")
    vehicle: Vehicle
    suspension: Suspension
    tire: Tire
    drive: Drive
    motor: Motor
    brake: Brake
    road: Road
    traction_control: TractionControl
    driver: Driver
    ecu: Ecu = Ecu()
    sensors: Sensors = Sensors()
    mechanisms: Mechanisms = Mechanisms()
    active_damping: ActiveDamping = ActiveDamping()
    regen_limiter: RegenLimiter = RegenLimiter()
    drivability_filter: DrivabilityFilter = DrivabilityFilter()
    axles: Axles = Axles()
    numerics: Numerics = Numerics()
    motors: dict[str, MotorBlock] = Field(default_factory=_paper_motors,  # type: ignore[valid-type]
                                          description="the traction motors by name (omitted: one on each rear wheel)")
    fatigue: dict[str, FatigueComponent] = Field(default_factory=dict,
                                                 description="drive-line components' S-N data by name ([fatigue.NAME])")

    def motor_specs(self) -> list[MotorSpec]:
        """Every motor with its values resolved: its own where its block gives them, else the shared section's."""
        specs = []
        for name, block in self.motors.items():
            own = {k: v for k, v in block.model_dump().items() if k != "wheel" and v is not None}
            values = {}
            for section, model in PER_MOTOR_SECTIONS.items():
                shared = getattr(self, section).model_dump()
                shared.update({k: v for k, v in own.items() if PER_MOTOR_KEYS[k] == section})
                try:
                    values[section] = model.model_validate(shared)
                except ValidationError as exc:
                    first = exc.errors(include_url=False)[0]
                    where = ".".join(str(part) for part in first["loc"])
                    message = first["msg"].removeprefix("Value error, ")
                    raise ValueError(f"motor {name}{' ' + where if where else ''}: {message}") from None
            specs.append(MotorSpec(name, block.wheel or name, values["drive"], values["motor"]))
        return specs

    def dual_tires(self, axle: str) -> bool:
        """Whether ``axle`` ("front"/"rear") carries dual tyres (its own key, else the legacy tire.rear_dual)."""
        own = getattr(self.axles, axle).dual_tires
        return own if own is not None else (self.tire.rear_dual if axle == "rear" else False)

    @model_validator(mode="after")
    def _layout(self) -> "BusParameters":
        if not 1 <= len(self.motors) <= MAX_MOTORS:
            raise ValueError(f"{len(self.motors)} motors listed in [motors]: between 1 and {MAX_MOTORS} are allowed")
        for name in self.motors:
            if not re.fullmatch(r"[A-Za-z][A-Za-z0-9_]{0,15}", name):
                raise ValueError(f"motor name {name!r}: a letter, then letters, digits or _ (16 at most)")
        for name in self.fatigue:
            if not re.fullmatch(r"[A-Za-z][A-Za-z0-9_-]{0,31}", name):
                raise ValueError(f"fatigue component name {name!r}: a letter, then letters, digits, _ or - (32 at most)")
        for name, block in self.motors.items():
            if block.wheel is None and name not in WHEEL_POSITIONS:
                raise ValueError(f"motor {name}: give the wheel it drives (motors.{name}.wheel, one of "
                                 f"{', '.join(WHEEL_POSITIONS)})")
        per_wheel = [sum((b.wheel or n) == w for n, b in self.motors.items()) for w in WHEEL_POSITIONS]
        if max(per_wheel) > 2:
            raise ValueError("more than two motors on one wheel")
        if self.motor.count is not None and self.motor.count != len(self.motors):
            raise ValueError(f"motor.count = {self.motor.count} but {len(self.motors)} motors are listed in [motors] "
                             f"({', '.join(self.motors)})")
        if self.axles.front.suspension == "beam" and self.suspension.front_axle_roll_inertia is None:
            raise ValueError("a beam front axle needs suspension.front_axle_roll_inertia")
        self.motor_specs()  # each motor's resolved values pass their section's checks
        return self
