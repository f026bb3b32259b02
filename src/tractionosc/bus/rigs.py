"""Test rigs: each subsystem of the twin alone, driven the way a test bench drives it, against its known answer.

The compiled subsystem functions (the very ones the plant calls) are integrated with SciPy
(``solve_ivp``, LSODA or RK45 at tight tolerances), so a wrong sign or factor inside one of them shows here
rather than somewhere in a 54-state vehicle. Every rig returns a :class:`RigResult`: what it measured, the
independent reference value of each measured quantity, and their relative differences.

* :func:`drive_line` — the rotor, reducer and drive line of one motor on a locked wheel, or with the wheel
  free of the road (lossless reducer: the linear two-inertia oscillator); reference: its damped frequency
  and logarithmic decrement, ``ω_n² = c_m / J_eq`` with ``J_eq = J_m i²`` (locked) or
  ``J_m i² J_w / (J_m i² + J_w)`` (free), ``ζ = d_m / (2 √(c_m J_eq))``.
* :func:`wheel_drum` — one wheel on a drum at speed ``V`` and load ``F_z``: driven by a torque at the wheel,
  by its motor's air-gap torque through reducer and drive line, or held at a slip; reference: the steady
  slip that is the root of ``r F_x(κ) = T`` with ``F_x`` of :class:`~tractionosc.laws.pacejka.MagicFormulaTire`
  (the ``.tir`` file, independently of the coefficient-vector kernel) or of the scenario's §2 law, and the
  shaft torque ``η i T_m``.
* :func:`cleat` — the road as the tyre feels it (issue 24, ``mechanisms.enveloping``): the effective height and
  slope of the two-point follower over a step and over a sinusoidal road; reference: a ramp of length ``l_s``
  and slope ``h/l_s`` over the step (length ``l_s + Δx``: the table's own step takes one grid interval), a wave of length λ attenuated by ``|cos(π l_s/λ)|``; and the tilted
  contact force on a constant grade against the grade resistance ``Σ F_z · β``.
* :func:`links` — the rear axle's links (``mechanisms.anti_squat``, ``drive_reaction``) on a traction force: the
  vertical force pair ``F_x tan θ`` they put between body and axle, read from the plant's accelerations, against
  ``F_x h_ic / l_ic`` (torques reacted on the housing) and ``F_x (h_ic − R_l)/l_ic`` (on the body); their
  difference is the wheel torque's reaction on the housing over the links' lever, ``T/l_ic``.
* :func:`windup` — the rear housing's pitch on its links (``mechanisms.axle_windup``): the drives' reaction on
  the housing, the static wind-up and its force pair, the free vibration with the wheels held against the
  Lagrangian eigenvalues.
* :func:`quarter_car` — a corner (its share of the sprung mass on the spring, the unsprung mass on the radial
  tyre) on a shaker of sinusoidal road height; reference: the body amplitude of the linear two-mass transfer
  function while the tyre stays on the road; the share of time out of contact is measured.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import UserInputError
from ..params.schema import G
from .layout import M, P, S, WHEELS, motor_row

RIGS = ("wheel-drum", "quarter-car", "drive-line", "cleat", "links", "windup")


@dataclass(frozen=True)
class RigResult:
    """One rig run: its settings, what it measured, the reference value of each measured quantity."""

    rig: str
    settings: dict[str, Any]
    measured: dict[str, float]
    expected: dict[str, float] = field(default_factory=dict)

    def relative_error(self) -> dict[str, float]:
        """``|measured − expected| / |expected|`` of every quantity with a reference."""
        return {k: abs(self.measured[k] - e) / abs(e) if e else abs(self.measured[k])
                for k, e in self.expected.items()}

    def as_dict(self) -> dict[str, Any]:
        """The result as plain data (the CLI's JSON)."""
        return {"rig": self.rig, "settings": self.settings, "measured": self.measured, "expected": self.expected,
                "relative_error": self.relative_error()}


def _motor(twin, motor: str | None) -> tuple[int, int, int]:
    """``(motor index, row offset, wheel index)`` of ``motor`` (default: the first)."""
    names = twin.layout.motors
    if motor is None:
        motor = names[0]
    if motor not in names:
        raise UserInputError(f"no motor {motor!r}", field="--motor", allowed=", ".join(names))
    j = names.index(motor)
    return j, motor_row(twin.p, j), twin.layout.motor_wheels[j]


def _wheel(wheel: str) -> int:
    if wheel not in WHEELS:
        raise UserInputError(f"no wheel {wheel!r}", field="--wheel", allowed=", ".join(WHEELS))
    return WHEELS.index(wheel)


#: The bounds of a rig's settings, checked before any integration (a 10⁷ s run or a 1 MHz shaker does not end).
RIG_LIMITS = {"--duration": 600.0, "--frequency": 100.0, "--amplitude": 0.1, "--twist": 0.5, "--height": 0.3,
              "--wavelength": 100.0, "--grade": 0.3, "--deflection": 0.2}


def _positive(value: float, name: str) -> float:
    """``value`` if it is finite, > 0 and within :data:`RIG_LIMITS`, else one clear error naming the option."""
    high = RIG_LIMITS.get(name)
    allowed = f"0 < {name.lstrip('-')} <= {high:g}" if high is not None else "> 0"
    if not (math.isfinite(value) and value > 0):
        raise UserInputError(f"must be a finite number > 0, got {value}", field=name, allowed=allowed)
    if high is not None and value > high:
        raise UserInputError(f"{value:g} is beyond what the rig runs", field=name, allowed=allowed)
    return float(value)


# ---- drive line -----------------------------------------------------------------------------------------
def drive_line(twin, *, motor: str | None = None, wheel: str = "locked", twist: float = 0.01,
               duration: float = 2.0) -> RigResult:
    """Free vibration of a motor's drive line from an initial twist (rad), the wheel ``"locked"`` or ``"free"``
    of the road, the reducer lossless (η = 1: the classic linear two-inertia oscillator)."""
    from scipy.integrate import solve_ivp
    from scipy.signal import find_peaks

    from . import drive

    if wheel not in ("locked", "free"):
        raise UserInputError(f"wheel {wheel!r}", field="--wheel", allowed="locked, free")
    _positive(duration, "--duration")
    if not (math.isfinite(twist) and twist != 0 and abs(twist) <= RIG_LIMITS["--twist"]):
        raise UserInputError(f"initial twist {twist}", field="--twist",
                             allowed=f"a finite twist, 0 < |twist| <= {RIG_LIMITS['--twist']:g} rad")
    j, m, w = _motor(twin, motor)
    p = twin.p.copy()
    p[m + M.ETA_GEAR] = 1.0
    j_wheel = p[P.J_WHEEL + w]
    free = wheel == "free"

    def f(t, s):
        d_twist, d_omega, _, t_shaft, _ = drive.rates(p, m, s[0], s[1], 0.0, s[2], 0.0)
        return [d_twist, d_omega, t_shaft / j_wheel if free else 0.0]

    sol = solve_ivp(f, (0.0, duration), [twist, 0.0, 0.0], rtol=1e-10, atol=1e-12, dense_output=True,
                    max_step=1e-3)
    t = np.linspace(0.0, duration, 200_001)
    x = sol.sol(t)[0]
    peaks, _ = find_peaks(x)
    if peaks.size < 3:
        raise UserInputError(f"fewer than 3 periods in {duration:g} s", field="--duration",
                             allowed="a longer duration")
    period = float(np.diff(t[peaks]).mean())
    decrement = float(np.log(x[peaks[0]] / x[peaks[1]]))
    j_rot = p[m + M.J_ROTOR] * p[m + M.RATIO] ** 2
    j_eq = j_rot * j_wheel / (j_rot + j_wheel) if free else j_rot
    c, d = p[m + M.C_SHAFT], p[m + M.D_SHAFT]
    zeta = d / (2 * math.sqrt(c * j_eq))
    wd = math.sqrt(c / j_eq) * math.sqrt(1 - zeta**2)
    return RigResult("drive-line", {"motor": twin.layout.motors[j], "wheel": wheel, "twist_rad": twist,
                                    "duration_s": duration},
                     {"frequency_hz": 1.0 / period, "log_decrement": decrement},
                     {"frequency_hz": wd / (2 * math.pi), "log_decrement": 2 * math.pi * zeta / math.sqrt(1 - zeta**2)})


# ---- wheel on a drum ----------------------------------------------------------------------------------------
def _reference_force(twin, w: int, fz: float, speed: float):
    """The reference longitudinal force (N) of wheel position ``w`` at load ``fz`` as a function of the slip
    (vectorised): the scenario's §2 law scaled by load, or the ``.tir`` file's Magic Formula (each tyre of a dual
    position carrying half). The file is read once per rig run, not once per slip."""
    law = twin.scenario.tire_law
    if law is not None:
        ref = law.reference_load or twin.p[P.LAW_FZREF]
        scale_x = 1.0 if law.kind == 0 else max(abs(speed), twin.p[P.V_LOW])
        return lambda kappa: fz / ref * np.asarray(law.law.steady_force(np.asarray(kappa, float) * scale_x), float)
    from ..laws.pacejka.magic_formula import MagicFormulaTire

    n = twin.p[P.N_TIRES + w]
    mf = MagicFormulaTire(twin.params.values.tire.tir_file, mu_road=twin.params.values.road.mu)
    return lambda kappa: n * np.asarray(mf.fx(np.asarray(kappa, float), 0.0, 0.0, fz / n), float)


class _LaneWork:
    """The arrays of one call of :func:`.tire.forces4_lanes`, for a rig's single wheel."""

    def __init__(self) -> None:
        from ..laws.pacejka.mf6_lanes import LANE_WORK

        self.fz, self.lanes_in, self.lanes_out, self.moments = np.zeros(4), np.zeros(8), np.zeros(8), np.zeros(8)
        self.vx, self.l_in, self.l_out, self.work = np.zeros(4), np.zeros(16), np.zeros(16), np.zeros(LANE_WORK)

    def fx(self, p, w, kappa, load, speed, coefficients) -> float:
        from . import tire

        self.fz[:] = 0.0
        self.fz[w] = load
        self.lanes_in[:] = 0.0
        self.lanes_in[w] = kappa
        self.vx[:] = speed
        tire.forces4_lanes(p, self.fz, self.lanes_in, self.lanes_out, self.moments, self.vx, self.l_in, self.l_out,
                           self.work, coefficients, *tire.lane_kernel(tire.kernel_name(p)))
        return float(self.lanes_out[w])


def wheel_drum(twin, *, wheel: str | None = None, speed: float = 10.0, load: float = 50_000.0,
               torque: float | None = None, motor_torque: float | None = None, slip: float | None = None,
               duration: float = 5.0) -> RigResult:
    """One wheel on a drum at ``speed`` (m/s) and ``load`` (N) until steady: driven by ``torque`` at the wheel
    (N·m), by its motor's constant air-gap ``motor_torque`` (N·m, through the reducer and drive line), or held at
    ``slip``. Measures the steady slip, the longitudinal force, the shaft torque (driven by the motor)."""
    from scipy.integrate import solve_ivp
    from scipy.optimize import brentq

    from . import drive, tire

    given = [x is not None for x in (torque, motor_torque, slip)]
    if sum(given) != 1:
        raise UserInputError("give exactly one of a wheel torque, a motor torque or a slip",
                             field="--torque / --motor-torque / --slip")
    speed, load, duration = _positive(speed, "--speed"), _positive(load, "--load"), _positive(duration, "--duration")
    p = twin.p
    if motor_torque is not None:
        j, m, w = _motor(twin, None) if wheel is None else _motor_on(twin, _wheel(wheel))
    else:
        w = _wheel(wheel or WHEELS[twin.layout.motor_wheels[0]])
    coeffs = p[int(p[P.MF_OFF]):]
    mf_in, mf_out = np.empty(4), np.empty(2)
    r = p[P.R_ROLL]
    n = p[P.N_TIRES + w]
    lane_coeffs = p[int(p[P.LANES_OFF]):]
    sk, sa = tire.relaxation(p, load / n, mf_in, mf_out, coeffs, p[P.HUB_K + w] / n, lane_coeffs, np.empty(3))
    settings = {"wheel": WHEELS[w], "speed_m_s": speed, "load_N": load, "duration_s": duration}
    lanes = _LaneWork() if p[P.LANES_ON] > 0.5 else None

    def fx_of(u):
        if lanes is not None:  # the steady-state lane kernels the plant calls (an MF 6.x file, or the moments on)
            return lanes.fx(p, w, u / sk, load, speed, lane_coeffs)
        return tire.forces(p, w, u / sk, 0.0, load, mf_in, mf_out, coeffs, speed)[0]

    if slip is not None:
        if not (math.isfinite(slip) and -1.0 < slip < 1.0):
            raise UserInputError(f"slip {slip} outside -1 < κ < 1", field="--slip")
        omega = speed * (1 + slip) / r
        sol = solve_ivp(lambda t, s: [tire.slip_rates(p, s[0], 0.0, sk, sa, omega * r - speed, speed, 0.0)[0]],
                        (0, duration), [0.0], method="LSODA", rtol=1e-10, atol=1e-12)
        u = sol.y[0, -1]
        return RigResult("wheel-drum", {**settings, "slip": slip}, {"slip": u / sk, "fx_N": fx_of(u)},
                         {"slip": slip, "fx_N": float(_reference_force(twin, w, load, speed)(slip))})

    if torque is not None:
        def f(t, s):
            omega, u = s
            du, _ = tire.slip_rates(p, u, 0.0, sk, sa, omega * r - speed, speed, 0.0)
            return [(torque - r * fx_of(u)) / p[P.J_WHEEL + w], du]

        sol = solve_ivp(f, (0, duration), [speed / r, 0.0], method="LSODA", rtol=1e-10, atol=1e-12)
        omega, u = sol.y[:, -1]
        drive_torque = torque
        measured = {"slip": u / sk, "wheel_slip": omega * r / speed - 1.0, "fx_N": fx_of(u)}
        expected_shaft = None
        settings["torque_Nm"] = torque
    else:
        def f(t, s):
            tw, om_m, omega, u = s
            d_tw, d_om, _, t_shaft, _ = drive.rates(p, m, tw, om_m, motor_torque, omega, motor_torque)
            du, _ = tire.slip_rates(p, u, 0.0, sk, sa, omega * r - speed, speed, 0.0)
            return [d_tw, d_om, (t_shaft - r * fx_of(u)) / p[P.J_WHEEL + w], du]

        omega0 = speed / r
        sol = solve_ivp(f, (0, duration), [0.0, omega0 * p[m + M.RATIO], omega0, 0.0], method="LSODA", rtol=1e-10,
                        atol=1e-12)
        tw, om_m, omega, u = sol.y[:, -1]
        t_shaft = drive.shaft_torque(p, m, tw, om_m, omega)
        eta = p[m + M.ETA_GEAR]
        expected_shaft = (eta if motor_torque >= 0 else 1.0 / eta) * p[m + M.RATIO] * motor_torque
        drive_torque = t_shaft
        measured = {"slip": u / sk, "wheel_slip": omega * r / speed - 1.0, "fx_N": fx_of(u), "shaft_torque_Nm": t_shaft,
                    "rotor_to_wheel_speed": om_m / omega}
        settings.update(motor=twin.layout.motors[j], motor_torque_Nm=motor_torque)
    # the steady slip is the root below the force peak (the stable branch), bracketed by 0 and the peak's slip
    sign = 1.0 if drive_torque >= 0 else -1.0
    force = _reference_force(twin, w, load, speed)
    grid = sign * np.linspace(0.0, 0.5, 2001)
    forces = sign * force(grid) * np.ones_like(grid)
    k_peak, peak = grid[int(np.argmax(forces))], float(forces.max())
    if abs(drive_torque) / r >= peak:
        raise UserInputError(f"{abs(drive_torque) / r:.0f} N at the contact is beyond the tyre's peak {peak:.0f} N at "
                             f"this load: the wheel spins up, there is no steady slip", field="--torque / --motor-torque")
    kappa = brentq(lambda k: float(force(k)) - drive_torque / r, 0.0, k_peak, xtol=1e-14)
    expected = {"slip": kappa, "wheel_slip": kappa, "fx_N": drive_torque / r}
    if expected_shaft is not None:
        expected.update(shaft_torque_Nm=expected_shaft, rotor_to_wheel_speed=p[m + M.RATIO])
    return RigResult("wheel-drum", settings, {k: float(v) for k, v in measured.items()}, expected)


def _motor_on(twin, w: int) -> tuple[int, int, int]:
    for j, mw in enumerate(twin.layout.motor_wheels):
        if mw == w:
            return j, motor_row(twin.p, j), w
    raise UserInputError(f"no motor drives wheel {WHEELS[w]}", field="--wheel",
                         allowed=", ".join(twin.layout.driven_wheels()))


# ---- a corner on a shaker ------------------------------------------------------------------------------------
def quarter_car(twin, *, corner: str = "FL", frequency: float = 1.0, amplitude: float = 1e-3,
                duration: float = 12.0) -> RigResult:
    """An independent corner (its share ``F_s0/g`` of the sprung mass on the spring, the unsprung mass on the
    radial tyre) on a shaker of road height ``amplitude sin(2π f t)``; body amplitude over the last 4 s."""
    from scipy.integrate import solve_ivp

    from . import suspension, tire

    w = _wheel(corner)
    p = twin.p
    if p[P.BEAM + w // 2] > 0.5:
        raise UserInputError(f"corner {corner} is on a beam axle: the quarter car needs an independent corner",
                             field="--corner", allowed=", ".join(WHEELS[2 * a + k] for a in range(2) if p[P.BEAM + a] < 0.5
                                                                  for k in range(2)))
    frequency, amplitude = _positive(frequency, "--frequency"), _positive(amplitude, "--amplitude")
    duration = _positive(duration, "--duration")
    if duration < 4.0 + 3.0 / frequency:
        raise UserInputError(f"{duration:g} s leaves no settled 4 s to measure", field="--duration",
                             allowed=f">= {4.0 + 3.0 / frequency:g} s")
    mb = p[P.FS0 + w] / G
    mu = p[P.M_U + w // 2]
    om = 2 * math.pi * frequency
    y = np.zeros(S.SIZE)

    def f(t, s):
        y[S.HEAVE], y[S.HEAVE_RATE], y[S.ZU + w], y[S.WU + w] = s
        fs, _, _ = suspension.spring_force(p, y, w)
        fz, _ = tire.vertical(p, w, amplitude * math.sin(om * t) - s[2], amplitude * om * math.cos(om * t) - s[3])
        return [s[1], (fs - mb * G) / mb, s[3], (fz - fs - mu * G) / mu]

    sol = solve_ivp(f, (0, duration), [0, 0, 0, 0], rtol=1e-9, atol=1e-12, dense_output=True,
                    max_step=min(0.002, 0.05 / frequency))
    t = np.linspace(duration - 4.0, duration, 40_001)
    s = sol.sol(t)
    body = s[0]
    fz = np.array([tire.vertical(p, w, amplitude * math.sin(om * tk) - zk, amplitude * om * math.cos(om * tk) - vk)[0]
                   for tk, zk, vk in zip(t[::10], s[2][::10], s[3][::10])])
    ks, cs, kt, ct = p[P.K_SUSP + w], p[P.C_SUSP + w], p[P.KT + w], p[P.CT + w]
    mass = np.diag([mb, mu])
    stiff = np.array([[ks, -ks], [-ks, ks + kt]])
    damp = np.array([[cs, -cs], [-cs, cs + ct]])
    x = np.linalg.solve(-om**2 * mass + 1j * om * damp + stiff, np.array([0, kt + 1j * om * ct]))
    measured = {"body_transmissibility": float((body.max() - body.min()) / 2 / amplitude),
                "min_fz_N": float(fz.min()), "contact_lost_share": float(np.mean(fz == 0.0))}
    expected = {"body_transmissibility": float(abs(x[0]))} if measured["contact_lost_share"] == 0 else {}
    return RigResult("quarter-car", {"corner": corner, "frequency_hz": frequency, "amplitude_m": amplitude,
                                     "duration_s": duration}, measured, expected)


# ---- cleat: the road as the tyre feels it ------------------------------------------------------------------
def _road_table(p: np.ndarray, z: np.ndarray, dz: np.ndarray) -> np.ndarray:
    """A copy of ``p`` whose road (both tracks) is the profile ``z``, ``dz`` on the twin's own grid."""
    q = p.copy()
    off, n = int(p[P.ROAD_OFF]), int(p[P.ROAD_N])
    for track in range(2):
        base = off + track * 2 * n
        q[base:base + n] = z
        q[base + n:base + 2 * n] = dz
    return q


def cleat(twin, *, height: float = 0.02, wavelength: float = 1.0, grade: float = 0.02) -> RigResult:
    """The two-point follower of ``mechanisms.enveloping`` (on, with the twin's spacing, whatever the scenario
    says) over a step of ``height`` and a sine of ``wavelength`` (module docstring), and the tilted contact on a
    ``grade`` at the bus's static loads: the sum of the wheels' forces along the road against ``−Σ F_z β``."""
    from .road_kernel import effective_road

    height = _positive(height, "--height")
    wavelength = _positive(wavelength, "--wavelength")
    grade = _positive(grade, "--grade")
    p = twin.p
    spacing = twin.params.values.mechanisms.enveloping_spacing
    n, s0, dx = int(p[P.ROAD_N]), p[P.ROAD_S0], p[P.ROAD_DX]
    s = s0 + dx * np.arange(n)
    mid = s0 + dx * (n // 2)
    step = _road_table(p, np.where(s >= mid, height, 0.0), np.zeros(n))
    step[P.ENV_HALF] = 0.5 * spacing
    probe = np.linspace(mid - 2 * spacing, mid + 2 * spacing, 4001)
    z_e, _, beta = np.array([effective_road(step, 0, x) for x in probe]).T
    inside = probe[(z_e > 1e-12 * height) & (z_e < (1 - 1e-12) * height)]
    k = 2 * np.pi / wavelength
    wave = _road_table(p, np.sin(k * s), k * np.cos(k * s))
    wave[P.ENV_HALF] = 0.5 * spacing
    far = np.linspace(s0 + 0.25 * n * dx, s0 + 0.25 * n * dx + 5 * wavelength, 2001)
    z_w = np.array([effective_road(wave, 0, x)[0] for x in far])
    # the grade: every wheel on the ramp z = β s, the bus in its initial state: the plant's total longitudinal
    # force (the momentum rate of body and wheel centres, :mod:`.chassis`) with the tilt on and off
    from .layout import N_FIXED_SIGNALS, N_MOTOR_SIGNALS, O, reset_signals
    plant = twin.compiled().plant

    y = twin.y0.copy()
    y[S.DIST] = s0 + 0.5 * n * dx  # well inside the table (a wheel reads s = DIST + its ROAD_AHEAD)
    ramp = _road_table(p, grade * (s - y[S.DIST]), np.full(n, grade))  # 0 under the rear axle
    ramp[P.ENV_HALF] = 0.0
    lift = grade * p[P.WHEELBASE]  # the front axle stands that much higher: its tyres at their static deflection
    y[S.ZU] = lift
    y[S.ZU + 1] = 0.0 if p[P.BEAM] > 0.5 else lift
    u = np.empty(N_FIXED_SIGNALS + N_MOTOR_SIGNALS * int(p[P.N_MOTORS]))
    total, fz_sum = {}, 0.0
    for tilt in (0.0, 1.0):
        q = ramp.copy()
        q[P.TILT] = tilt
        reset_signals(q, u)
        dy, out = np.empty_like(y), np.zeros(int(q[P.N_OUTPUTS]))
        plant(0.0, y, u, q, dy, out)
        ax = dy[S.VX] - y[S.YAW_RATE] * y[S.VY]
        total[tilt] = p[P.MASS_BODY] * ax + sum(p[P.HUB_M + w] * (ax + dy[S.HUB_V + w]) for w in range(4))
        fz_sum = float(out[O.FZ:O.FZ + 4].sum())
    measured = {"step_effective_slope": float(beta.max()), "step_ramp_length": float(inside[-1] - inside[0]),
                "wave_attenuation": float(0.5 * np.ptp(z_w)), "grade_force": float(total[1.0] - total[0.0])}
    expected = {"step_effective_slope": height / spacing, "step_ramp_length": spacing + dx,
                "wave_attenuation": abs(math.cos(math.pi * spacing / wavelength)), "grade_force": -fz_sum * grade}
    return RigResult("cleat", {"height": height, "wavelength": wavelength, "grade": grade, "spacing": spacing},
                     measured, expected)


# ---- links: anti-squat and the drive's reaction ----------------------------------------------------------
def links(twin, *, deflection: float = 0.015) -> RigResult:
    """The bus on its springs at 10 m/s with both rear contacts deflected forwards by ``deflection`` (a traction
    force, the tyre file's at that transient slip): the plant's body-heave and axle-heave accelerations with the
    links' mechanism on (each drive reaction) and off give the force pair; references in the module docstring."""
    from .layout import N_FIXED_SIGNALS, N_MOTOR_SIGNALS, O, reset_signals
    plant = twin.compiled().plant

    deflection = _positive(deflection, "--deflection")
    p = twin.p
    if p[P.BEAM + 1] < 0.5:
        raise UserInputError("the links' rig needs a beam rear axle", field="axles.rear.suspension", allowed="beam")
    y = twin.y0.copy()
    y[S.VX] = 10.0
    y[S.OMEGA:S.OMEGA + 4] = 10.0 / p[P.R_ROLL]
    y[S.TIRE_U + 2:S.TIRE_U + 4] = deflection
    u = np.empty(N_FIXED_SIGNALS + N_MOTOR_SIGNALS * int(p[P.N_MOTORS]))
    runs = {}
    for name, on, body in (("off", 0.0, 0.0), ("housing", 1.0, 0.0), ("body", 1.0, 1.0)):
        q = p.copy()
        q[P.AS_ON], q[P.AS_BODY], q[P.RADIUS_ON] = on, body, 0.0
        q[P.WINDUP_STATE] = 0.0  # rigid links (the wind-up's own pair: rig windup)
        out = np.zeros(int(q[P.N_OUTPUTS]))
        dy = np.empty_like(y)
        reset_signals(q, u)
        plant(0.0, y, u, q, dy, out)
        runs[name] = (dy, out)
    fx = runs["off"][1][O.FX + 2:O.FX + 4]
    ms, mu = p[P.SPRUNG_MASS], p[P.M_U + 1]
    measured, expected = {}, {}
    for name in ("housing", "body"):
        dy_on, dy_off = runs[name][0], runs["off"][0]
        measured[f"{name}_pair_on_body"] = float((dy_on[S.HEAVE_RATE] - dy_off[S.HEAVE_RATE]) * ms)
        measured[f"{name}_pair_on_axle"] = float(-(dy_on[S.WU + 2] - dy_off[S.WU + 2]) * mu)
        arm = p[P.AS_HEIGHT] - (p[P.R_ROLL] if name == "body" else 0.0)
        expected[f"{name}_pair_on_body"] = expected[f"{name}_pair_on_axle"] = float(fx.sum() * arm / p[P.AS_AHEAD])
    measured["housing_reaction"] = measured["housing_pair_on_body"] - measured["body_pair_on_body"]
    expected["housing_reaction"] = float(fx.sum() * p[P.R_ROLL] / p[P.AS_AHEAD])  # the wheel torque over l_ic
    return RigResult("links", {"deflection": deflection, "fx_rear_N": float(fx.sum()),
                               "instant_centre_ahead": float(p[P.AS_AHEAD]),
                               "instant_centre_height": float(p[P.AS_HEIGHT])}, measured, expected)


# ---- wind-up: the rear housing's pitch on its links --------------------------------------------------------
def windup(twin, *, torque: float = 10_000.0) -> RigResult:
    """The rear housing's wind-up (``mechanisms.axle_windup``) on the bus at rest, every rear drive line
    twisted to the shaft torque ``torque`` (N·m at the wheel) with its rotor in equilibrium:

    * the housing's reaction, ``I_a θ̈_a`` from the plant with the links unloaded, against Newton's third law for
      the drives as a whole, ``−Σ T_shaft`` (stators and gears carry the wheels' torque back onto the housing);
    * at the static wind-up ``θ_a − θ_b = −Σ T / k_w`` the housing's residual acceleration (zero) and the load
      transfer it causes, the links' force pair ``Σ T / l_ic`` on body and axle;
    * the free vibration with the wheels held (no losses): the frequencies of the plant's housing and drive lines
      against the eigenvalues of the Lagrangian ``M q̈ + K q = 0`` in ``q = (θ_a, ψ_1 … ψ_n)`` (``ψ`` the rotors'
      angles relative to the housing), ``T = ½ I_a θ̇_a² + Σ ½ J_m (ψ̇_j + θ̇_a)²``,
      ``V = ½ k_w θ_a² + Σ ½ c_m (ψ_j / i + θ_a)²`` — derived from the energies, not from the plant's equations."""
    from scipy.linalg import eigh

    from . import drive
    from .layout import N_FIXED_SIGNALS, N_MOTOR_SIGNALS, MOTOR_COMMAND, reset_signals, signal
    plant = twin.compiled().plant

    if not (math.isfinite(torque) and torque != 0 and abs(torque) <= 1.0e5):
        raise UserInputError(f"torque {torque}", field="--torque", allowed="a finite torque, 0 < |torque| <= 100 kN*m")
    lay = twin.layout
    if not lay.windup:
        raise UserInputError("the wind-up rig needs the housing's wind-up", field="mechanisms.axle_windup",
                             allowed="true (with mechanisms.anti_squat = true)")
    p = twin.p.copy()
    iw = lay.windup_index
    rear = [j for j in range(lay.n_motors) if lay.motor_wheels[j] >= 2]
    y = twin.y0.copy()
    y[S.VX] = 0.0
    y[S.OMEGA:S.OMEGA + 4] = 0.0
    u = np.empty(N_FIXED_SIGNALS + N_MOTOR_SIGNALS * lay.n_motors)
    reset_signals(p, u)
    for j in rear:
        m = motor_row(p, j)
        y[lay.state_index("ROTOR", j)] = 0.0
        y[lay.state_index("TWIST", j)] = torque / p[m + M.C_SHAFT]
        f, _ = drive.efficiency_factor(p, m, torque, 0.0)
        y[lay.state_index("TORQUE", j)] = u[signal(p, MOTOR_COMMAND, j)] = f * torque / p[m + M.RATIO]
    out = np.zeros(int(p[P.N_OUTPUTS]))

    def rates(state, q=p):
        dy = np.empty_like(state)
        plant(0.0, state, u, q, dy, out)
        return dy

    total = torque * len(rear)
    unloaded = rates(y)
    wound = y.copy()
    wound[iw] = y[S.PITCH] - total / p[P.WINDUP_K]
    held = rates(wound)
    ms, mu = p[P.SPRUNG_MASS], p[P.M_U + 1]
    measured = {"housing_reaction": float(p[P.WINDUP_I] * unloaded[iw + 1]),
                "static_residual": float(p[P.WINDUP_I] * held[iw + 1]),
                "pair_on_body": float((held[S.HEAVE_RATE] - unloaded[S.HEAVE_RATE]) * ms),
                "pair_on_axle": float(-(held[S.WU + 2] - unloaded[S.WU + 2]) * mu)}
    expected = {"housing_reaction": -total, "static_residual": 0.0,
                "pair_on_body": total / p[P.AS_AHEAD], "pair_on_axle": total / p[P.AS_AHEAD]}

    # free vibration, lossless, wheels held: the plant's Jacobian on (θ_a, θ̇_a, twists, rotor speeds)
    q = p.copy()
    q[P.WINDUP_C] = 0.0
    for j in rear:
        m = motor_row(q, j)
        q[m + M.D_SHAFT], q[m + M.ETA_GEAR] = 0.0, 1.0
    reset_signals(q, u)
    rest = twin.y0.copy()
    rest[S.VX] = 0.0
    rest[S.OMEGA:S.OMEGA + 4] = 0.0
    for j in rear:
        rest[lay.state_index("ROTOR", j)] = 0.0
    idx = [iw, iw + 1] + [lay.state_index("TWIST", j) for j in rear] + [lay.state_index("ROTOR", j) for j in rear]
    jac = np.empty((len(idx), len(idx)))
    for col, i in enumerate(idx):
        h = 1e-6
        up, down = rest.copy(), rest.copy()
        up[i] += h
        down[i] -= h
        jac[:, col] = (rates(up, q)[idx] - rates(down, q)[idx]) / (2 * h)
    plant_hz = np.sort(np.abs(np.linalg.eigvals(jac).imag))[::2] / (2 * math.pi)
    n = len(rear)
    mass = np.zeros((n + 1, n + 1))
    stiff = np.zeros((n + 1, n + 1))
    mass[0, 0], stiff[0, 0] = q[P.WINDUP_I], q[P.WINDUP_K]
    for k, j in enumerate(rear, start=1):
        m = motor_row(q, j)
        jm, c, i_r = q[m + M.J_ROTOR], q[m + M.C_SHAFT], q[m + M.RATIO]
        mass[0, 0] += jm
        mass[0, k] = mass[k, 0] = jm
        mass[k, k] = jm
        stiff[0, 0] += c
        stiff[0, k] = stiff[k, 0] = c / i_r
        stiff[k, k] = c / i_r**2
    lagrange_hz = np.sort(np.sqrt(eigh(stiff, mass, eigvals_only=True))) / (2 * math.pi)
    names = [f"drive_line_{k + 1}_hz" for k in range(n)] + ["windup_hz"]
    for name, a, b in zip(names, plant_hz[-(n + 1):], lagrange_hz):
        measured[name], expected[name] = float(a), float(b)
    return RigResult("windup", {"torque_at_wheel": torque, "drives": n, "pitch_inertia": float(p[P.WINDUP_I]),
                                "windup_stiffness": float(p[P.WINDUP_K]), "instant_centre_ahead": float(p[P.AS_AHEAD])},
                     measured, expected)
