"""Issue 26, item 4: the bus twin with MF 6.1 / 6.2 tyre files, and the tyre's moments in the plant.

The lane kernels the twin calls (laws/pacejka/mf6_lanes.py) against the NumPy form of the same steady-state
equations (which tests/test_mf6_reference.py checks against MFeval); the twin's use of them: the mirrored right
side, the aligning moment on the yaw and as the steering torque, the file's rolling-resistance moment, the
inflation pressure as a parameter, the power balance with all of it, and the refusals.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from tractionosc.bus.layout import O, P, S
from tractionosc.bus.scenario import load_scenario, parse_scenario
from tractionosc.bus.twin import BusTwin
from tractionosc.data import tire_path
from tractionosc.errors import UserInputError
from tractionosc.laws import MagicFormulaTire, read_tir
from tractionosc.laws.pacejka import kernel6, mf6_lanes
from tractionosc.laws.pacejka import steady_state as ss
from tractionosc.laws.pacejka import vertical as vt
from tractionosc.symbolic.namespaces import NUMPY

from .conftest import assert_one_line_error

MF61, MF62 = tire_path("bus_mf61.tir"), tire_path("bus_mf62.tir")
LANE_FILES = ["bus_mf61.tir", "bus_mf62.tir", "CityBus_Pac02Tire.tir", "335_65R22_5_G275MSA_95psi.tir",
              "mf_185_80R14.tir"]


def _coefficients(name):
    tir = read_tir(tire_path(name))
    return tir, ss.coefficient_set(dict(tir.coefficients()), tir.fittyp)


# ---- the lane kernels ----------------------------------------------------------------------------------------
@pytest.mark.parametrize("combined", [True, False], ids=["combined", "pure"])
@pytest.mark.parametrize("name", LANE_FILES)
def test_the_lane_kernels_are_the_steady_state_model(name, combined):
    """F_x, F_y, M_z, M_y of four wheels at once (camber 0, no turn slip, E ≤ 1) equal the NumPy steady state at
    random points over slip, slip angle, load and speed (each call at a random pressure, the kernels' coefficient),
    to 1e-12 of each output's largest value; the MF 6 forces-only kernels equal the first two outputs."""
    tir, c = _coefficients(name)
    fittyp = float(tir.fittyp)
    full = getattr(mf6_lanes, kernel6.lane_variant_name(fittyp, combined))
    forces = getattr(mf6_lanes, kernel6.lane_variant_name(fittyp, combined, moments=False), None)
    rng = np.random.default_rng(26)
    fz0, p0 = c["FNOMIN"], c["NOMPRES"]
    got, ref, got2 = [], [], []
    for _ in range(250):
        kappa, alpha = rng.uniform(-1.0, 1.0, 4), rng.uniform(-0.5, 0.5, 4)
        fz, vx, p = rng.uniform(0.05, 2.0, 4) * fz0, rng.uniform(0.0, 35.0, 4), rng.uniform(0.7, 1.3) * p0
        cv = kernel6.lane_coefficient_vector(c, p)
        y = np.concatenate([kappa, np.tan(alpha), fz, vx])
        out = np.empty(16)
        full(y, cv, out, np.empty(mf6_lanes.LANE_WORK))
        got.append(out.reshape(4, 4))
        if forces is not None:
            out2 = np.empty(8)
            forces(y, cv, out2, np.empty(mf6_lanes.LANE_WORK))
            got2.append(out2.reshape(2, 4))
        modes = ss.Modes(combined=combined, turn_slip=False, limit_checks=True)
        i = ss.Inputs(c, modes, NUMPY, fz=fz, kappa=kappa, alpha=alpha, gamma=0 * fz, vx=vx, p=p + 0 * fz, phi=0 * fz,
                      phit=0 * fz)
        o = ss.forces_and_moments(i, c, modes, NUMPY)
        ref.append(np.array([o[k] for k in kernel6.LANE_OUTPUTS]))
    got, ref = np.concatenate(got, axis=1), np.concatenate(ref, axis=1)
    scale = np.maximum(np.abs(ref).max(axis=1, keepdims=True), 1e-30)
    assert np.all(np.abs(got - ref) <= 1e-12 * scale)
    if forces is not None:
        assert np.all(np.abs(np.concatenate(got2, axis=1) - got[:2]) <= 1e-12 * scale[:2])
    assert np.abs(ref[2]).max() > 0  # the aligning moment is there to compare


def test_the_shipped_lane_kernels_are_what_the_equations_print():
    """laws/pacejka/mf6_lanes.py is generated text kept in the package (`python -m tractionosc.laws.pacejka.kernel6`
    rewrites it)."""
    assert kernel6.LANES_SHIPPED.read_text() == kernel6.lanes_source(), \
        "run: python -m tractionosc.laws.pacejka.kernel6"


@pytest.mark.parametrize("name", ["bus_mf61.tir", "bus_mf62.tir"])
def test_mf6_relaxation_lengths_are_k_over_c(name):
    """σ_κ = K_xκ/C_x and σ_α = K_yα/C_y at the pressure (Besselink et al. 2010, (17)–(19)), as `tire eval`."""
    _, c = _coefficients(name)
    for fz in (0.3 * c["FNOMIN"], c["FNOMIN"], 1.7 * c["FNOMIN"]):
        for p in (c["NOMPRES"], 1.2 * c["NOMPRES"]):
            out = np.empty(3)
            mf6_lanes.mf6_relax(np.array([fz]), kernel6.lane_coefficient_vector(c, p), out)
            modes = ss.Modes(combined=False)
            one = np.ones(1)
            i = ss.Inputs(c, modes, NUMPY, fz=fz * one, kappa=0 * one, alpha=0 * one, gamma=0 * one, vx=one,
                          p=p * one, phi=0 * one, phit=0 * one)
            o = ss.forces_and_moments(i, c, modes, NUMPY)
            _, _, sx, sy = vt.relaxation(c, fz, 0.0, i.dpi, o["kxk"], o["kya"])
            np.testing.assert_allclose(out, [sx[0], sy[0], o["kxk"][0]], rtol=1e-12)


def test_a_wheel_of_the_twin_has_the_file_s_force_at_its_pressure():
    """The twin's lane path for one wheel (a loaded front tyre, mirrored or not) against `MagicFormulaTire.evaluate`
    at the same slip, load, speed and inflation pressure: the pressure is the twin's parameter."""
    from tractionosc.bus.rigs import _LaneWork

    tyre = MagicFormulaTire(MF62, mu_road=0.8)
    for pressure in (None, 1.0e6):
        overrides = {"tire.tir_file": str(MF62)}
        if pressure is not None:
            overrides["tire.inflation_pressure"] = pressure
        twin = BusTwin.from_scenario("straight-accel-dry", overrides=overrides)
        p = twin.p
        assert p[P.INFLATION] == (pressure or tyre.c6["INFLPRES"])
        cl = p[int(p[P.LANES_OFF]):]
        lanes = _LaneWork()
        for w in (0, 1):  # FL uses the file as it is, FR mirrored: F_x is even in the side
            for kappa in (-0.3, 0.05, 0.2):
                got = lanes.fx(p, w, kappa, 40e3, 12.0, cl)
                ref = tyre.evaluate(fz=40e3, kappa=kappa, vx=12.0, pressure=p[P.INFLATION], turn_slip=False)["fx"]
                assert got == pytest.approx(float(ref), rel=1e-9)
        if pressure is None:  # the MF 6.2 twin without the moments: the coefficient's rolling resistance, no M_z
            t, y, *_ = twin.integrate(t_end=1.0)
            out = twin.outputs(t, y)
            assert np.all(out[:, O.MZ:O.MZ + 4] == 0) and out[:, O.STEER_TORQUE].max() == 0
            k = len(t) - 1
            r_l = twin.p[P.R0] - out[k, O.TIRE_DEFLECTION:O.TIRE_DEFLECTION + 4]  # load_dependent_radius is on
            np.testing.assert_allclose(out[k, O.MY:O.MY + 4], -p[P.F_RR] * out[k, O.FZ:O.FZ + 4] * r_l, rtol=1e-9)
    fx_lo = MagicFormulaTire(MF62).evaluate(fz=40e3, kappa=0.2, pressure=6e5, turn_slip=False)["fx"]
    fx_hi = MagicFormulaTire(MF62).evaluate(fz=40e3, kappa=0.2, pressure=1e6, turn_slip=False)["fx"]
    assert abs(float(fx_hi) - float(fx_lo)) > 1e-3 * abs(float(fx_lo))  # the pressure moves the force


# ---- the twin with the moments ---------------------------------------------------------------------------------
def _coast(**params):
    """``straight-accel-dry`` on a flat road, its first 3 s, with parameters ``params`` (its chain of controllers,
    so the compiled modules are those of the full benchmarks/bus.py tyre table too)."""
    sc = dataclasses.replace(load_scenario("straight-accel-dry"), road_profile="flat", t_end=3.0)
    return BusTwin.from_scenario(sc, overrides=params)


def test_moments_on_a_straight_flat_road_leave_the_bus_straight():
    """Left and right tyres are mirrored, so their aligning moments (the file's conicity and ply steer too) cancel:
    the yaw rate stays 0 to rounding. The rolling-resistance moment is the file's M_y at each wheel's load and
    speed (the file's, not `tire.rolling_resistance`), negative while the wheels roll forwards, and the power
    balance closes with it."""
    twin = _coast(**{"tire.tir_file": str(MF62), "mechanisms.tyre_moments": True})
    t, y, *_ = twin.integrate()
    assert np.abs(y[:, S.YAW_RATE]).max() < 1e-9 and np.abs(y[:, S.VY]).max() < 1e-9
    assert twin.power_balance(y)["power_balance_residual"] < 1e-5
    out = twin.outputs(t, y)
    my, fz = out[:, O.MY:O.MY + 4], out[:, O.FZ:O.FZ + 4]
    assert np.all(my[1:] < 0)
    tyre = MagicFormulaTire(MF62, mu_road=twin.params.values.road.mu)
    k = len(t) // 2
    n_t = twin.p[P.N_TIRES:P.N_TIRES + 4]
    slip = out[k, O.SLIP:O.SLIP + 4]
    ref = n_t * tyre.evaluate(fz=fz[k] / n_t, kappa=slip, vx=y[k, S.VX], turn_slip=False)["my"]
    ref *= twin.params.values.tire.unloaded_radius / tyre.c6["UNLOADED_RADIUS"]  # the preset's R0 (tir_scaling)
    np.testing.assert_allclose(my[k], ref, rtol=2e-3)  # kinematic slip for the transient one: nearly steady
    # the file's M_y is not the coefficient's: a different rolling resistance moves the run only without moments
    plain = _coast(**{"tire.tir_file": str(MF62), "mechanisms.tyre_moments": True, "tire.rolling_resistance": 0.02})
    _, y2, *_ = plain.integrate()
    np.testing.assert_array_equal(y2[-1], y[-1])


def test_the_mf52_lane_kernel_gives_the_mf52_kernel_s_forces():
    """A PAC2002 file through the lane kernels (its moments on) has the forces of the MF 5.2 kernel at the same
    states (the two forms agree to rounding: 4e-16 of the peak over a grid), and an aligning moment besides."""
    base = _coast()
    t, y, *_ = base.integrate()
    with_moments = _coast(**{"mechanisms.tyre_moments": True})
    assert with_moments.compiled() is not base.compiled()
    a, b = base.outputs(t, y), with_moments.outputs(t, y)
    for j in (O.FX, O.FX + 3, O.FY + 1, O.FZ + 2):
        np.testing.assert_allclose(b[:, j], a[:, j], rtol=1e-9, atol=1e-6)
    assert np.all(a[1:, O.MY + 2] < 0) and np.all(b[1:, O.MY + 2] < 0)
    assert np.all(a[:, O.MZ:O.MZ + 4] == 0) and np.abs(b[:, O.MZ:O.MZ + 4]).max() > 0


def test_the_aligning_moment_of_a_turn_loads_the_steering_and_the_balance_closes():
    """In a turn on a dry road with an MF 6.2 file and the moments on: the steering torque is the front wheels' M_z,
    and it opposes the steer angle (the self-aligning torque: positive trail), while M_z enters the yaw and its
    power M_z r the balance. (`turn-regen-ice` at μ 0.8: the chain of controllers of `_coast`, one compiled module.)"""
    twin = BusTwin.from_scenario("turn-regen-ice", overrides={"tire.tir_file": str(MF62), "road.mu": 0.8,
                                                              "mechanisms.tyre_moments": True})
    t, y, *_ = twin.integrate()
    assert twin.power_balance(y)["power_balance_residual"] < 1e-4
    out = twin.outputs(t, y)
    mz = out[:, O.MZ:O.MZ + 4]
    steer_torque, delta = out[:, O.STEER_TORQUE], out[:, O.STEER_ANGLE]
    np.testing.assert_allclose(steer_torque, mz[:, 0] + mz[:, 1], rtol=1e-12, atol=1e-9)
    brake = twin.dataset(t, y, np.zeros(4, dtype=np.int64), 0, 0.0)["brake_pedal"].values > 0
    turning = np.abs(delta) > 0.02
    driving = turning & ~brake
    assert driving.sum() > 100
    # rolling into the turn the aligning torque opposes the steer angle everywhere; braking in it, the combined
    # slip's F_x arm (s F_x of M_z) and the falling lateral force turn it round at times, as a tyre does
    assert np.all(np.sign(steer_torque[driving]) == -np.sign(delta[driving]))
    assert np.mean(np.sign(steer_torque[turning]) == -np.sign(delta[turning])) > 0.75
    assert np.median(np.abs(steer_torque[turning])) > 100.0  # N·m: a bus's front axle, not rounding


# ---- refusals --------------------------------------------------------------------------------------------------
def test_a_pressure_for_a_file_without_a_pressure_model_is_refused(cli, tmp_path):
    with pytest.raises(UserInputError, match="tire.inflation_pressure"):
        BusTwin.from_scenario("straight-accel-dry", overrides={"tire.inflation_pressure": 9e5})
    out = tmp_path / "r.nc"
    result = cli("simulate", "straight-accel-dry", "--out", out, "--set", "tire.inflation_pressure=900 kPa",
                 "--no-progress")
    assert_one_line_error(result)
    assert "tire.inflation_pressure" in result.err and "MF 6.1 / 6.2" in result.err and not out.exists()


def test_a_pressure_outside_the_file_s_range_is_refused():
    with pytest.raises(UserInputError, match=r"PRESMIN 500000 Pa <= p <= PRESMAX 1.1e\+06 Pa"):
        BusTwin.from_scenario("straight-accel-dry", overrides={"tire.tir_file": str(MF62),
                                                                "tire.inflation_pressure": "1.5 MPa"})


def test_an_mf6_file_without_carcass_stiffness_is_refused(tmp_path):
    text = MF61.read_text()
    bad = tmp_path / "no_cx.tir"
    bad.write_text("\n".join("LONGITUDINAL_STIFFNESS = 0" if line.startswith("LONGITUDINAL_STIFFNESS") else line
                             for line in text.splitlines()))
    with pytest.raises(UserInputError, match="LONGITUDINAL_STIFFNESS") as info:
        BusTwin.from_scenario("straight-accel-dry", overrides={"tire.tir_file": str(bad)})
    assert str(bad) in str(info.value)


def test_a_tire_law_does_not_combine_with_an_mf6_file():
    sc = parse_scenario({"scenario": {"id": "law", "t_end": "1 s", "road_profile": "flat"},
                         "tire_law": {"law": "rational", "mu_p": 0.6, "s_p": 0.08}, "parameters": {"tire.tir_file": str(MF62)}},
                        source="law.toml")
    with pytest.raises(UserInputError, match="does not combine with an MF 6.x file"):
        BusTwin.from_scenario(sc)
