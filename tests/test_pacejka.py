"""Magic Formula: every shipped file loads; closed forms hold; values agree with an independent implementation."""

import math

import numpy as np
import pytest

from tractionosc.errors import UserInputError
from tractionosc.laws import MagicFormulaTire, make_law, read_tir
from tractionosc.laws.pacejka import formulas as mf
from tractionosc.symbolic.namespaces import NUMPY

from .conftest import TIRES52
from .reference.mf52 import RefTire


def test_every_shared_file_loads(tir_path):
    tire = MagicFormulaTire(tir_path)
    s = tire.summary()
    assert s["nominal_load_N"] > 0 and s["unloaded_radius_m"] > 0
    assert 0.3 < s["peak_mu_x"] < 2 and 0.3 < s["peak_mu_y"] < 2
    assert s["slip_stiffness_x_N"] > 0


def test_fx_at_minus_shx_equals_vertical_shift(tir52_path):
    """Pure slip: Fx0(κ = −S_Hx) = S_Vx exactly, and Fx0(0) = S_Vx + K_x S_Hx to first order."""
    tire = MagicFormulaTire(tir52_path)
    c = tire.c
    for fz in (0.6 * tire.nominal_load, tire.nominal_load, 1.3 * tire.nominal_load):
        _, dfz = mf.load_terms(fz, c)
        shx = (c["PHX1"] + c["PHX2"] * dfz) * c["LHX"]
        svx = fz * (c["PVX1"] + c["PVX2"] * dfz) * c["LVX"] * c["LMUX"]
        assert mf.fx_pure(-shx, fz, 0.0, c, NUMPY) == pytest.approx(svx, abs=1e-9 * fz)
        kx = float(mf.kx(fz, c, NUMPY))
        assert mf.fx_pure(0.0, fz, 0.0, c, NUMPY) == pytest.approx(svx + kx * shx, abs=1e-2 * abs(kx * shx) + 1e-9 * fz)


def test_peak_and_slip_stiffness_equal_closed_forms(tir52_path):
    tire = MagicFormulaTire(tir52_path)
    c = tire.c
    for fz in (0.7 * tire.nominal_load, tire.nominal_load):
        _, dfz = mf.load_terms(fz, c)
        svx = fz * (c["PVX1"] + c["PVX2"] * dfz) * c["LVX"] * c["LMUX"]
        kappa = np.linspace(-1.5, 1.5, 600001)
        fx = mf.fx_pure(kappa, fz, 0.0, c, NUMPY) - svx
        mux, _ = tire.peak_mu(fz)
        assert np.max(np.abs(fx)) == pytest.approx(mux * fz, rel=1e-6)  # D_x = μ_x F_z (C_x > 1)
        shx = (c["PHX1"] + c["PHX2"] * dfz) * c["LHX"]
        h = 1e-7
        slope = (mf.fx_pure(-shx + h, fz, 0.0, c, NUMPY) - mf.fx_pure(-shx - h, fz, 0.0, c, NUMPY)) / (2 * h)
        kx, ky = tire.slip_stiffness(fz)
        assert slope == pytest.approx(kx, rel=1e-5)  # dFx/dκ at the shifted origin = B C D = K_x
        shy = (c["PHY1"] + c["PHY2"] * dfz) * c["LHY"]
        slope_y = (mf.fy_pure(-shy + h, fz, 0.0, c, NUMPY) - mf.fy_pure(-shy - h, fz, 0.0, c, NUMPY)) / (2 * h)
        assert slope_y == pytest.approx(ky, rel=1e-5)
        closed_kx = fz * (c["PKX1"] + c["PKX2"] * dfz) * math.exp(c["PKX3"] * dfz) * c["LKX"]
        assert kx == pytest.approx(closed_kx, rel=1e-14)


@pytest.mark.parametrize("mu_road", [None, 0.35, 0.8])
def test_values_agree_with_independent_implementation(tir52_path, mu_road):
    tire = MagicFormulaTire(tir52_path, mu_road=mu_road)
    ref = RefTire(tir52_path, mu_road=mu_road)
    rng = np.random.default_rng(7)
    for _ in range(150):
        kappa = rng.uniform(-1, 1)
        alpha = rng.uniform(-0.35, 0.35)
        gamma = rng.uniform(-0.05, 0.05)
        fz = rng.uniform(0.3, 1.6) * tire.nominal_load
        fx, fy = tire.forces(kappa, alpha, gamma, fz)
        rfx, rfy = ref.forces(kappa, alpha, fz, gamma, combined=tire.combined)
        assert float(fx) == pytest.approx(rfx, rel=1e-9, abs=1e-6)
        assert float(fy) == pytest.approx(rfy, rel=1e-9, abs=1e-6)


def test_mu_road_scales_peak():
    tire = MagicFormulaTire(TIRES52[1], mu_road=0.35)
    mux, muy = tire.peak_mu()
    assert mux == pytest.approx(0.35) and muy == pytest.approx(0.35)
    with pytest.raises(UserInputError):
        MagicFormulaTire(TIRES52[1], mu_road=0.0)


def test_symbolic_and_compiled_forces_agree(tir52_path):
    tire = MagicFormulaTire(tir52_path)
    fx_e, fy_e = tire.expressions()
    fx_c, fy_c = tire.compiled
    from tractionosc.laws.pacejka.magic_formula import SYMBOLS as S

    for kappa, alpha, gamma, fz in [(0.05, 0.02, 0.0, 30000.0), (-0.3, -0.1, 0.01, 15000.0), (0.8, 0.2, -0.02, 4000.0)]:
        num_fx, num_fy = tire.forces(kappa, alpha, gamma, fz)
        subs = {S["kappa"]: kappa, S["alpha"]: alpha, S["gamma"]: gamma, S["fz"]: fz}
        assert float(fx_e.subs(subs)) == pytest.approx(float(num_fx), rel=1e-10)
        assert float(fy_e.subs(subs)) == pytest.approx(float(num_fy), rel=1e-10, abs=1e-9)
        assert fx_c(kappa, alpha, gamma, fz) == pytest.approx(float(num_fx), rel=1e-12)
        assert fy_c(kappa, alpha, gamma, fz) == pytest.approx(float(num_fy), rel=1e-12, abs=1e-9)


def test_mirror_flips_lateral():
    tire = MagicFormulaTire(TIRES52[1])
    other = MagicFormulaTire(TIRES52[1], mirror=True)
    fx1, fy1 = tire.forces(0.1, 0.05, 0.01, 30000.0)
    fx2, fy2 = other.forces(0.1, -0.05, -0.01, 30000.0)
    assert float(fx2) == pytest.approx(float(fx1)) and float(fy2) == pytest.approx(-float(fy1))


def test_zero_load_gives_zero_force():
    tire = MagicFormulaTire(TIRES52[1])
    fx, fy = tire.forces(np.array([0.1, 0.1]), 0.1, 0.0, np.array([0.0, -10.0]))
    assert np.all(fx == 0) and np.all(fy == 0)


def test_relaxation_lengths_closed_form():
    tire = MagicFormulaTire(TIRES52[1])  # CityBus: PTX1 1.5, PTY1 1.2, PTY2 2.5
    sx, sy = tire.relaxation_lengths()
    assert sx == pytest.approx(1.5 * 0.548)  # Fz = Fz0: σκ = PTX1 R0
    assert sy == pytest.approx(1.2 * math.sin(2 * math.atan(1 / 2.5)) * 0.548)


def test_pacejka_law_from_file_section(tmp_path):
    law = make_law("pacejka", {"tir": "CityBus_Pac02Tire.tir", "fz": "30 kN"})
    assert law(0.1) == pytest.approx(float(MagicFormulaTire(TIRES52[1]).fx(0.1, 0, 0, 30000.0)))
    assert law.compiled(0.1) == pytest.approx(law(0.1))


BAD_TIR = {
    "empty.tir": "",
    "binary.tir": "\0\1\2",
    "no_model.tir": "[UNITS]\nLENGTH = 'meter'\n",
    "unknown_format.tir": "[MODEL]\nPROPERTY_FILE_FORMAT = 'MF_99'\n",
    "bad_number.tir": "[MODEL]\nPROPERTY_FILE_FORMAT = 'PAC2002'\n[VERTICAL]\nFNOMIN = abc\n",
    "missing_coeff.tir": "[MODEL]\nPROPERTY_FILE_FORMAT = 'PAC2002'\n[DIMENSION]\nUNLOADED_RADIUS = 0.5\n",
    "unterminated.tir": "[MODEL\n",
    "inch.tir": "[UNITS]\nLENGTH = 'inch'\n[MODEL]\nPROPERTY_FILE_FORMAT = 'PAC2002'\n",
}


@pytest.mark.parametrize("name", sorted(BAD_TIR))
def test_bad_tir_files_get_one_clear_error(tmp_path, name):
    path = tmp_path / name
    path.write_bytes(BAD_TIR[name].encode())
    with pytest.raises(UserInputError) as info:
        read_tir(path)
    assert str(path) in info.value.one_line()


def test_truncated_real_file_is_refused(tmp_path):
    text = TIRES52[1].read_text()
    path = tmp_path / "cut.tir"
    path.write_text(text[: len(text) // 3])
    with pytest.raises(UserInputError, match="missing or non-numeric required coefficient"):
        read_tir(path)


@pytest.mark.parametrize("tir_path", TIRES52, ids=lambda p: p.name)
def test_coefficient_vector_kernel_agrees_with_numpy(tir_path):
    """The bus twin's compiled kernel (coefficients as a vector) gives the NumPy forces, σ and K."""
    from tractionosc.laws.pacejka.kernel import coefficient_vector, kernel

    tire = MagicFormulaTire(tir_path, mu_road=0.6)
    k = kernel()
    c = coefficient_vector(tire.c)
    out = np.empty(2)
    fz0 = tire.nominal_load
    for kappa in (-0.9, -0.1, 0.0, 0.03, 0.4):
        for alpha in (-0.3, 0.0, 0.05, 0.2):
            for fz in (0.3 * fz0, fz0, 1.7 * fz0):
                (k.mf_combined if tire.combined else k.mf_pure)(np.array([kappa, alpha, 0.02, fz]), c, out)
                fx, fy = tire.forces(kappa, alpha, 0.02, fz)
                assert out[0] == pytest.approx(float(fx), rel=1e-11, abs=1e-7)
                assert out[1] == pytest.approx(float(fy), rel=1e-11, abs=1e-7)
        k.mf_stiffness(np.array([0.0, 0.0, 0.0, fz0]), c, out)
        assert out[0] == pytest.approx(tire.slip_stiffness(fz0)[0], rel=1e-12)
        k.mf_relax(np.array([0.0, 0.0, 0.0, fz0]), c, out)
        assert out[0] == pytest.approx(tire.relaxation_lengths(fz0)[0], rel=1e-12, abs=1e-12)
