"""Magic Formula 5.2 / 6.1 / 6.2 against an independent implementation: MFeval under GNU Octave.

The stored values (tests/reference/mf6/, made by its make_reference.py, provenance in each file) cover
loads 0.2–1.5 F_z0, slip −0.5…0.6, slip angle −0.3…0.12 rad, camber −1.7…3°, pressure nominal and +20 %,
turn slip 0, 0.01, −0.05 1/m, limit checks on and off. Targets (issue: tyre files as suppliers deliver
them): forces and moments within 1e-6 of each output's largest magnitude over the grid, loaded and
effective radius within 1e-6 m, wherever MFeval's value is finite.
"""

from pathlib import Path

import numpy as np
import pytest

from tractionosc.laws import MagicFormulaTire
from tractionosc.laws.pacejka import steady_state
from tractionosc.symbolic.namespaces import NUMPY

REF = Path(__file__).parent / "reference" / "mf6"
TIRES = {"bus_mf61": "bus_mf61.tir", "bus_mf62": "bus_mf62.tir",
         "CityBus_Pac02Tire": "CityBus_Pac02Tire.tir", "mf_185_80R14": "mf_185_80R14.tir"}
COLUMNS = {"fx": 0, "fy": 1, "mx": 3, "my": 4, "mz": 5, "effective_radius": 12, "deflection": 13,
           "contact_length": 14, "trail": 15, "mu_x": 16, "mu_y": 17, "loaded_radius": 19,
           "contact_width": 20, "residual_moment": 21, "kya": 25, "sigma_x": 26, "sigma_y": 27, "kxk": 29}
LENGTHS = {"effective_radius", "loaded_radius", "deflection"}
CASES = sorted(p.stem for p in REF.glob("*.npz"))


def _ours(name: str, use_mode: int, compiled: bool | None = None) -> tuple[dict, np.ndarray, np.ndarray]:
    data = np.load(REF / f"{name.rsplit('_', 1)[0]}_{use_mode}.npz")
    x, ref = data["inputs"], data["outputs"]
    tire = MagicFormulaTire(TIRES[name.rsplit("_", 1)[0]])
    kw = dict(fz=x[:, 0], kappa=x[:, 1], alpha=x[:, 2], gamma=x[:, 3], phit=x[:, 4], vx=x[:, 5], combined=True,
              turn_slip=use_mode % 10 == 2, limit_checks=use_mode // 100 == 1, compiled=compiled)
    if x.shape[1] > 6:
        kw["pressure"] = x[:, 6]
    return tire.evaluate(**kw), x, ref


def deviations(name: str, use_mode: int) -> dict[str, tuple[float, float]]:
    """output → (largest |ours − MFeval|, the tolerance) over the points where MFeval is finite."""
    ours, _, ref = _ours(name, use_mode)
    out = {}
    for key, col in COLUMNS.items():
        r = ref[:, col]
        finite = np.isfinite(r)
        tol = 1e-6 if key in LENGTHS else 1e-6 * max(np.max(np.abs(r[finite])), 1e-12)
        out[key] = (float(np.max(np.abs(ours[key][finite] - r[finite]))), tol)
    return out


@pytest.mark.parametrize("case", CASES)
def test_every_output_agrees_with_mfeval(case):
    name, mode = case.rsplit("_", 1)
    dev = deviations(case, int(mode))
    turn_slip = int(mode) % 10 == 2
    for key, (d, tol) in dev.items():
        if turn_slip and key in ("mz", "residual_moment"):
            continue  # K_zγr0 differs on purpose: test_turn_slip_aligning_moment_is_mfevals_but_for_kz_gamma_r0
        assert d <= tol, f"{case}: {key} differs from MFeval by {d:.3g} (tolerance {tol:.3g})"


@pytest.mark.parametrize("case", ["bus_mf62_112", "bus_mf61_211", "CityBus_Pac02Tire_111"])
def test_compiled_kernel_is_the_numpy_form(case):
    """The generated numba kernel and the NumPy form of the same equations agree to rounding on every output."""
    name, mode = case.rsplit("_", 1)
    fast, _, _ = _ours(case, int(mode), compiled=True)
    slow, _, _ = _ours(case, int(mode), compiled=False)
    for key in fast:
        scale = max(np.max(np.abs(slow[key])), 1e-300)
        # the MF 6.2 loaded radius is a root to 1e-9 m: rounding in F_x, F_y moves it within that
        if key in ("loaded_radius", "deflection"):
            assert np.max(np.abs(fast[key] - slow[key])) <= 2e-9, key
            continue
        tol = 1e-6 if key == "vertical_stiffness" else 1e-12  # F_z/ρ_z with ρ_z a root to 1e-9 m
        assert np.max(np.abs(fast[key] - slow[key])) <= tol * scale, key


def _mfeval_kz_gamma_r0(fz, dfz, gamma, c, xp):
    """MFeval's K_zγr0, as its Solver.m codes it (a product where the book and TNO have a sum)."""
    return fz * c["UNLOADED_RADIUS"] * (c["QDZ8"] * c["QDZ9"] * dfz + (c["QDZ10"] + c["QDZ11"] * dfz * xp.abs(gamma))) * c["LKZC"]


@pytest.mark.parametrize("case", [c for c in CASES if c.endswith("2")])
def test_turn_slip_aligning_moment_is_mfevals_but_for_kz_gamma_r0(case, monkeypatch):
    """With MFeval's K_zγr0 put in, turn-slip M_z and M_zr agree with MFeval wherever it is finite: the rest
    of the spin chain (ζ0…ζ8, D_rφ, M_zφ90, the camber spin) is the same; at φ_t = 0 MFeval gives NaN (0/0)."""
    monkeypatch.setattr(steady_state, "kz_gamma_r0", _mfeval_kz_gamma_r0)
    name, mode = case.rsplit("_", 1)
    ours, x, ref = _ours(case, int(mode), compiled=False)  # the NumPy form, where the patch takes effect
    for key in ("mz", "residual_moment"):
        r = ref[:, COLUMNS[key]]
        finite = np.isfinite(r)
        assert np.all(~finite == (x[:, 4] == 0))  # MFeval's NaN is exactly the zero-turn-slip rows
        assert np.all(np.isfinite(ours[key]))
        assert np.max(np.abs(ours[key][finite] - r[finite])) <= 1e-6 * np.max(np.abs(r[finite]))


def test_turn_slip_moment_is_continuous_at_zero_turn_slip():
    """ζ7 at φ_t = 0 is the limit of the ratio: M_z(φ_t = 0) is the φ_t → 0 limit of M_z(φ_t)."""
    tire = MagicFormulaTire(TIRES["bus_mf62"])
    for kappa, alpha in ((0.0, 0.0), (0.05, 0.03), (-0.1, -0.08)):
        at = [float(tire.evaluate(fz=35000.0, kappa=kappa, alpha=alpha, gamma=0.03, phit=p, turn_slip=True)["mz"])
              for p in (0.0, 1e-9, 1e-8)]
        slope = (at[2] - at[1]) / 9e-9
        assert abs(at[0] - (at[1] - slope * 1e-9)) <= 1e-9 * max(1.0, abs(at[0]))


def test_kz_gamma_r0_is_the_camber_stiffness_of_the_residual_torque():
    """K_zγr0 = D_r's camber factor over γ (4.E47): its value at small γ is the slope of that factor."""
    tire = MagicFormulaTire(TIRES["bus_mf62"])
    c = tire.c6
    fz, dfz = 30000.0, (30000.0 - c["FNOMIN"]) / c["FNOMIN"]
    expected = fz * c["UNLOADED_RADIUS"] * (c["QDZ8"] + c["QDZ9"] * dfz) * c["LKZC"]
    assert steady_state.kz_gamma_r0(fz, dfz, 0.0, c, NUMPY) == pytest.approx(expected, rel=1e-15)
