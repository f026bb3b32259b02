"""Four-at-a-time transcendental functions and the four-wheel Magic Formula built on them.

The vector functions (glibc's libmvec where present) are checked against the scalar libm the rest of the package
uses: within 4 ulp (glibc's documented bound for them), special values alike. The lane kernels generated from
SymPy are checked against the scalar kernels generated from the same expressions, and the twin's four-wheel
tyre call against its wheel-by-wheel form, on loads off the ground, mirrored wheels, pure and combined slip.
"""

from __future__ import annotations

import math
import os
import subprocess
import sys

import numba as nb
import numpy as np
import pytest
import sympy as sp

from tractionosc import vecmath
from tractionosc.bus import tire
from tractionosc.bus.layout import P
from tractionosc.laws.pacejka.mf_kernel import LANE_WORK
from tractionosc.codegen import lane_function, load_generated, numba_function


@nb.njit(cache=False)
def apply_case(which, x, out):
    for i in range(0, x.shape[0], 4):
        if which == 0:
            vecmath.atan4(x[i:i + 4], out[i:i + 4])
        elif which == 1:
            vecmath.sin4(x[i:i + 4], out[i:i + 4])
        elif which == 2:
            vecmath.cos4(x[i:i + 4], out[i:i + 4])
        else:
            vecmath.exp4(x[i:i + 4], out[i:i + 4])


def _ulp_error(got, want):
    finite = np.isfinite(want)
    assert np.array_equal(np.isnan(got), np.isnan(want)) and np.array_equal(got[np.isinf(want)], want[np.isinf(want)])
    spacing = np.spacing(np.maximum(np.abs(want[finite]), np.finfo(float).tiny))
    return float(np.max(np.abs(got[finite] - want[finite]) / spacing)) if finite.any() else 0.0


@pytest.mark.parametrize("which, fn, lo, hi", [
    (0, math.atan, -1e-6, 1e-6), (0, math.atan, -3.0, 3.0), (0, math.atan, -1e8, 1e8),
    (1, math.sin, -1e-6, 1e-6), (1, math.sin, -10.0, 10.0), (1, math.sin, -1e5, 1e5),
    (2, math.cos, -1e-6, 1e-6), (2, math.cos, -10.0, 10.0), (2, math.cos, -1e5, 1e5),
    (3, math.exp, -700.0, 700.0), (3, math.exp, -1e-6, 1e-6),
])
def test_four_lane_functions_are_within_4_ulp_of_libm(which, fn, lo, hi):
    rng = np.random.default_rng(which)
    x = np.concatenate([rng.uniform(lo, hi, 40_000), [0.0, -0.0, np.inf, -np.inf, np.nan, 1.0, -1.0, 0.5]])
    x = x[: len(x) // 4 * 4]
    out = np.empty_like(x)
    apply_case(which, x, out)
    want = np.array([fn(v) if not (which in (1, 2) and math.isinf(v)) else math.nan for v in x])
    assert _ulp_error(out, want) <= 4.0


def test_exp_overflows_and_underflows_like_libm():
    x = np.array([710.0, 1000.0, -746.0, -1000.0])
    out = np.empty(4)
    apply_case(3, x, out)
    assert np.array_equal(out, np.array([math.inf, math.inf, 0.0, 0.0]))


@pytest.mark.parametrize("env", [{"TRACTIONOSC_NO_LIBMVEC": "1"},
                                 {"NUMBA_CPU_NAME": "generic"}])  # no AVX in the code: the vector ABI would break
def test_without_libmvec_the_scalar_loops_give_libm_exactly(env, tmp_path):
    code = ("import numpy as np, math\nfrom tractionosc import vecmath\nassert vecmath.BACKEND == 'scalar'\n"
            "import numba as nb\n@nb.njit\ndef f(x, o):\n    vecmath.atan4(x, o)\n"
            "x = np.array([0.3, -2.0, 1e-9, 40.0]); o = np.empty(4); f(x, o)\n"
            "assert all(o[k] == math.atan(x[k]) for k in range(4)), o\nprint('ok')")
    env = {**os.environ, **env, "NUMBA_CACHE_DIR": str(tmp_path)}
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=300)
    assert run.returncode == 0 and run.stdout.strip() == "ok", run.stderr


def test_the_backend_is_named():
    assert vecmath.BACKEND in ("libmvec-avx2", "scalar")


# ---- lane kernels from SymPy -----------------------------------------------------------------------------
def test_a_lane_kernel_equals_the_scalar_kernel_of_the_same_expressions():
    y0, y1, a, b = sp.symbols("y0 y1 a b", real=True)
    exprs = [sp.sin(b * sp.atan(a * y0 - sp.Rational(1, 3) * (a * y0 - sp.atan(a * y0)))),  # a Magic Formula shape
             sp.exp(-y1**2) * sp.cos(y0) + sp.sqrt(y0**2 + b),
             sp.atan(y0 + sp.atan(y1)) / (1 + y1**2),
             sp.Min(1, sp.Abs(y0)) * sp.sign(y1) + y0 * y1]  # no transcendental: arithmetic only
    t = sp.Symbol("t")
    scalar = numba_function("f", "y, p, out", exprs, "out", None, [y0, y1], [a, b], t)
    lanes, work = lane_function("f4", "y, p, out, t", exprs, [y0, y1], [a, b])
    assert lanes.count("atan4(") == 4 and lanes.count("sin4(") == 1 and lanes.count("cos4(") == 1
    header = "import math\nimport numba\nfrom tractionosc.vecmath import atan4, cos4, exp4, sin4\n\n\n"
    module = load_generated(header + scalar + lanes, "test_lanes")
    rng = np.random.default_rng(5)
    p = np.array([1.7, 2.3])
    for _ in range(200):
        pts = rng.uniform(-3, 3, (4, 2))
        y = pts.T.ravel().copy()
        out4 = np.empty(4 * len(exprs))
        module.f4(y, p, out4, np.zeros(work))
        for k in range(4):
            one = np.empty(len(exprs))
            module.f(pts[k].copy(), p, one)
            np.testing.assert_allclose(out4[k::4], one, rtol=1e-13, atol=1e-15)
    # and against numpy, independently of both
    pts = rng.uniform(-3, 3, (4, 2))
    out4 = np.empty(4 * len(exprs))
    module.f4(pts.T.ravel().copy(), p, out4, np.zeros(work))
    x0, x1 = pts[:, 0], pts[:, 1]
    ref = np.sin(2.3 * np.arctan(1.7 * x0 - (1.7 * x0 - np.arctan(1.7 * x0)) / 3))
    np.testing.assert_allclose(out4[0:4], ref, rtol=1e-13)
    np.testing.assert_allclose(out4[4:8], np.exp(-x1**2) * np.cos(x0) + np.sqrt(x0**2 + 2.3), rtol=1e-13)


def test_the_shipped_magic_formula_lanes_equal_the_scalar_kernel():
    from tractionosc.data import tire_path
    from tractionosc.laws.pacejka import mf_kernel as K
    from tractionosc.laws.pacejka.formulas import coefficient_set
    from tractionosc.laws.pacejka.kernel import coefficient_vector
    from tractionosc.laws.pacejka.tir import read_tir

    for name in ("CityBus_Pac02Tire.tir", "mf_185_80R14.tir", "335_65R22_5_G275MSA_95psi.tir"):
        c = coefficient_vector(coefficient_set(dict(read_tir(tire_path(name)).coefficients()), mu_road=0.8))
        rng = np.random.default_rng(11)
        for _ in range(300):
            pts = np.column_stack([rng.uniform(-1, 1, 4), rng.uniform(-0.6, 0.6, 4), rng.uniform(-0.05, 0.05, 4),
                                   rng.uniform(500.0, 60_000.0, 4)])
            for lanes_fn, scalar_fn in ((K.mf_combined4, K.mf_combined), (K.mf_pure4, K.mf_pure)):
                out4 = np.empty(8)
                lanes_fn(pts.T.ravel().copy(), c, out4, np.zeros(K.LANE_WORK))
                for k in range(4):
                    one = np.empty(2)
                    scalar_fn(pts[k].copy(), c, one)
                    np.testing.assert_allclose(out4[k::4], one, rtol=1e-12, atol=1e-9)


# ---- the twin's four-wheel tyre call -----------------------------------------------------------------------
@nb.njit(cache=False)
def _both(p, kappa, tan_alpha, fz, vxw):
    coeffs = p[int(p[P.MF_OFF]):]
    lanes_in = np.empty(16)
    lanes_out = np.empty(8)
    mf_in = np.empty(4)
    mf_out = np.empty(2)
    for w in range(4):
        lanes_in[w] = kappa[w]
        lanes_in[4 + w] = tan_alpha[w]
    tire.forces4(p, fz, lanes_in, lanes_out, np.empty(LANE_WORK), vxw, mf_in, mf_out, coeffs)
    one = np.empty(8)
    for w in range(4):
        fx, fy = tire.forces(p, w, kappa[w], math.atan(tan_alpha[w]), fz[w], mf_in, mf_out, coeffs, vxw[w])
        one[w] = fx
        one[4 + w] = fy
    return lanes_out, one


def _law_twin():
    from tractionosc.bus.scenario import parse_scenario
    from tractionosc.bus.twin import BusTwin

    sc = parse_scenario({"scenario": {"id": "law", "t_end": "1 s", "road_profile": "flat"},
                         "tire_law": {"law": "rational", "mu_p": 0.6, "s_p": 0.08, "fz": "57 kN"}}, source="test")
    return BusTwin.from_scenario(sc)


@pytest.mark.parametrize("variant", ["combined", "pure", "law", "hub-motors"])
def test_the_four_wheel_tyre_call_equals_the_wheel_by_wheel_one(variant):
    from tractionosc.bus.twin import BusTwin

    if variant == "law":
        twin = _law_twin()
    elif variant == "hub-motors":
        from pathlib import Path

        examples = Path(__file__).resolve().parents[1] / "examples"
        twin = BusTwin.from_scenario("turn-accel-dry", params_file=str(examples / "bus-4-hub-motors.toml"))
    else:
        twin = BusTwin.from_scenario("turn-accel-dry")
    p = twin.p.copy()
    if variant == "pure":
        p[P.MF_COMBINED] = 0.0
    assert any(p[P.MIRROR + w] > 0.5 for w in range(4)) or variant == "law"  # mirrored wheels are covered
    rng = np.random.default_rng(2)
    for trial in range(300):
        kappa = rng.uniform(-0.8, 0.8, 4)
        tan_alpha = rng.uniform(-0.5, 0.5, 4)
        fz = rng.uniform(0.0, 70_000.0, 4)
        fz[rng.integers(0, 4)] = -rng.uniform(0.0, 1000.0) if trial % 3 == 0 else fz[0]  # a wheel off the ground
        vxw = rng.uniform(-2.0, 25.0, 4)
        four, one = _both(p, kappa, tan_alpha, fz, vxw)
        np.testing.assert_allclose(four, one, rtol=1e-12, atol=1e-8)
        assert np.all(four[[w for w in range(4) if fz[w] <= 0.0]] == 0.0)


def test_with_numba_disabled_the_kernel_runs_as_python():
    code = ("import numpy as np\nfrom tractionosc import vecmath\nassert vecmath.BACKEND == 'scalar'\n"
            "from tractionosc.data import tire_path\nfrom tractionosc.laws.pacejka import mf_kernel as K\n"
            "from tractionosc.laws.pacejka.formulas import coefficient_set\n"
            "from tractionosc.laws.pacejka.kernel import coefficient_vector\n"
            "from tractionosc.laws.pacejka.tir import read_tir\n"
            "tir = read_tir(tire_path('CityBus_Pac02Tire.tir'))\n"
            "c = coefficient_vector(coefficient_set(dict(tir.coefficients()), mu_road=0.8))\n"
            "pts = np.array([[0.1, 0.02, 0.0, 3e4], [-0.05, -0.1, 0.0, 2e4], [0.3, 0.0, 0.0, 5e4], [0.0, 0.2, 0.0, 1e4]])\n"
            "out = np.empty(8)\nK.mf_combined4(pts.T.ravel().copy(), c, out, np.zeros(K.LANE_WORK))\n"
            "for k in range(4):\n    one = np.empty(2)\n    K.mf_combined(pts[k], c, one)\n"
            "    assert np.allclose(out[k::4], one, rtol=1e-12), (out, one)\nprint('ok')")
    env = {**os.environ, "NUMBA_DISABLE_JIT": "1"}
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=300)
    assert run.returncode == 0 and run.stdout.strip() == "ok", run.stderr
