"""The MF 5.2 / 6.1 / 6.2 forces and moments of :mod:`.steady_state` as compiled kernels of a coefficient vector.

The equations are taken once more with every coefficient a SymPy symbol and printed by
:mod:`tractionosc.codegen` as numba functions reading ``p[j]`` (the order of :data:`COEFFICIENTS`) and
the conditioned inputs ``y`` (the order of :data:`INPUTS`), one function per variant of
:class:`~.steady_state.Modes` and generation (MF 5.2 or MF 6.x). The printed text is shipped as
:mod:`.mf6_kernel` (importing generates nothing; numba compiles a function on its first call and caches
it); a test checks the shipped text is what :func:`kernel_source` prints now, and
``python -m tractionosc.laws.pacejka.kernel6`` rewrites it after a change of the equations.

``<variant>(y, p, out)`` writes :data:`OUTPUTS` for one point; ``points_<variant>(Y, p, OUT)`` loops over
the columns of ``Y`` (len(INPUTS) × n) into ``OUT`` (len(OUTPUTS) × n), on every core: one row per
quantity, so that filling the inputs and reading the outputs are contiguous copies.

The same equations are printed a second way for vehicle models (:func:`lanes_source` → shipped
:mod:`.mf6_lanes`): four points at a time (:func:`tractionosc.codegen.lane_function`), inputs
:data:`LANE_INPUTS`, outputs :data:`LANE_OUTPUTS` (or the forces alone), coefficients
:data:`LANE_COEFFICIENTS` with the run's inflation pressure last, in the modes a vehicle model runs (the file's
slip mode, E ≤ 1, camber 0, no turn slip); and the MF 6.x relaxation lengths ``mf6_relax``. The bus twin calls
them (:mod:`tractionosc.bus.tire`).
"""

from __future__ import annotations

import itertools
from pathlib import Path
from types import ModuleType
from typing import Any, Mapping

import numpy as np
import sympy as sp

from ...symbolic.namespaces import NUMPY, SYMPY
from . import steady_state as ss
from . import vertical as vt

INPUTS = ("kappa", "alpha", "gamma", "fz", "p", "vx", "phi", "phit", "fz_low", "reduction", "fz_mx", "fz_my",
          "clip")
#: inputs of the MF 6.2 vertical force ``mf62_fz(y, p, out)``: out = (F_z, ρ_z) at loaded radius rl
VERTICAL_INPUTS = ("rl", "gamma", "fx", "fy", "dpi", "omega")
OUTPUTS = ("fx", "fy", "mx", "my", "mz", "trail", "residual_moment", "mu_x", "mu_y", "kxk", "kya")


def variant_name(fittyp: float, modes: ss.Modes) -> str:
    """The kernel function of a generation (FITTYP) and modes: ``mf52_pure``, ``mf6_combined_turnslip`` …"""
    family = "mf52" if fittyp in (5.0, 6.0, 21.0) else "mf6"
    return f"{family}_{'combined' if modes.combined else 'pure'}{'_turnslip' if modes.turn_slip else ''}"


def _variants():
    """One kernel per generation, slip mode and turn slip; the limit checks' E ≤ 1 is the input ``clip``."""
    for family, combined, turn_slip in itertools.product((6.0, 61.0), (True, False), (False, True)):
        yield family, ss.Modes(combined=combined, turn_slip=turn_slip, limit_checks=True)


class _Recorder(ss.Coefficients):
    """Coefficients that note every key the equations read (their values: any non-degenerate number)."""

    def __init__(self, fittyp: float) -> None:
        super().__init__(FITTYP=fittyp)
        self.read: set[str] = set()

    def __getitem__(self, key: str) -> float:
        if key != "FITTYP":
            self.read.add(key)
            return 0.7
        return super().__getitem__(key)


def _coefficient_names() -> tuple[str, ...]:

    names: set[str] = set()
    with np.errstate(all="ignore"):
        for fittyp, modes in _variants():
            c = _Recorder(fittyp)
            i = ss.Inputs(c, modes, NUMPY, **{k: np.array([0.3]) for k in INPUTS})
            ss.forces_and_moments(i, c, modes, NUMPY)
            names |= c.read
        c = _Recorder(62.0)
        vt.fz_62(c, *(np.array([0.3]) for _ in VERTICAL_INPUTS))
        names |= c.read
    return tuple(sorted(names))


COEFFICIENTS: tuple[str, ...] = _coefficient_names()


def _carcass_keys() -> tuple[str, ...]:

    return vt.CARCASS_KEYS


def coefficient_vector(c: Mapping[str, float]) -> np.ndarray:
    """A tyre's coefficients (:func:`.steady_state.coefficient_set`) as the vector the kernels read."""
    return np.array([float(c[name]) for name in COEFFICIENTS])


def _symbols():
    return (tuple(sp.Symbol(n, real=True) for n in INPUTS), tuple(sp.Symbol(f"c_{n}", real=True) for n in COEFFICIENTS))


def variant_source(fittyp: float, modes: ss.Modes) -> str:
    """Source of one variant's point function and its loop over points."""
    from ...codegen import numba_function

    y_syms, p_syms = _symbols()
    c = ss.Coefficients(dict(zip(COEFFICIENTS, p_syms)), FITTYP=fittyp)
    i = ss.Inputs(c, modes, SYMPY, **dict(zip(INPUTS, y_syms)))
    out = ss.forces_and_moments(i, c, modes, SYMPY)
    name = variant_name(fittyp, modes)
    return (numba_function(name, "y, p, out", [out[k] for k in OUTPUTS], "out", None, y_syms, p_syms,
                           sp.Symbol("t_unused"))
            + f"{_POINTS_DECORATOR}\ndef points_{name}(Y, p, OUT):\n"
              f"    for k in numba.prange(Y.shape[1]):\n        {name}(Y[:, k], p, OUT[:, k])\n\n\n")


def vertical_source() -> str:
    """Source of the MF 6.2 vertical force ``mf62_fz`` and the loaded-radius root loop over points."""
    from ...codegen import numba_function

    _, p_syms = _symbols()
    v_syms = tuple(sp.Symbol(n, real=True) for n in VERTICAL_INPUTS)
    c = ss.Coefficients(dict(zip(COEFFICIENTS, p_syms)), FITTYP=62.0)
    return (numba_function("mf62_fz", "y, p, out", list(vt.fz_62(c, *v_syms, xp=SYMPY)), "out", None, v_syms, p_syms,
                           sp.Symbol("t_unused"))
            + _ROOT.replace("@DECORATOR", _POINTS_DECORATOR))


def kernel_source() -> str:
    """Python source of every variant's kernel, generated from the SymPy form of :mod:`.steady_state`."""
    from ...codegen import HEADER

    header = HEADER.replace("SymPy definitions; do not edit",
                            "the Magic Formula equations of laws/pacejka/steady_state.py; do not edit:\n"
                            "# regenerate with `python -m tractionosc.laws.pacejka.kernel6`")
    parts = [header.replace("import numba\n", "import numba\nimport numpy as np\n", 1)]
    parts += [variant_source(fittyp, modes) for fittyp, modes in _variants()]
    parts.append(vertical_source())
    return "".join(parts).rstrip() + "\n"


#: the loops over points run on every core (numba's threads; the points are independent)
_POINTS_DECORATOR = "@numba.njit(cache=True, fastmath=False, error_model='numpy', parallel=True)"

#: the MF 6.2 loaded radius, point by point: Illinois regula falsi on the bracket [lo, hi] (Y rows 6, 7),
#: else [wide_lo, wide_hi] (8, 9), to ``tol`` metres; a bisection step where the secant leaves the bracket
_ROOT = '''
@numba.njit(cache=True, fastmath=False, error_model='numpy')
def _excess_62(r, y, p, w, fzt):
    """F_z,62(r) - F_z; w[1] is the deflection at r."""
    y[0] = r
    mf62_fz(y, p, w)
    return w[0] - fzt


@DECORATOR
def loaded_radius_62(Y, p, tol, RL, RHO, OK):
    for k in numba.prange(Y.shape[1]):
        w = np.empty(2)
        y = np.empty(6)
        fzt = Y[0, k]
        for j in range(1, 6):
            y[j] = Y[j, k]
        a, b = Y[6, k], Y[7, k]
        ga, gb = _excess_62(a, y, p, w, fzt), _excess_62(b, y, p, w, fzt)
        if not (ga >= 0.0 and gb <= 0.0):
            a, b = Y[8, k], Y[9, k]
            ga, gb = _excess_62(a, y, p, w, fzt), _excess_62(b, y, p, w, fzt)
        OK[k] = 1.0 if (ga >= 0.0 and gb <= 0.0) else 0.0
        if OK[k] == 0.0 or ga == 0.0:  # no root in the bracket: its nearer end; a root at a
            b = b if (OK[k] == 0.0 and gb > 0.0) else a
            gb = 0.0
        for _ in range(200):
            if gb == 0.0 or abs(b - a) <= tol:
                break
            r = b - gb * (b - a) / (gb - ga)
            if not (r > min(a, b) and r < max(a, b)):
                r = 0.5 * (a + b)
            gr = _excess_62(r, y, p, w, fzt)
            if gr * gb < 0.0:
                a, ga = b, gb
            else:
                ga = ga / 2.0
            b, gb = r, gr
        _excess_62(b, y, p, w, fzt)
        RL[k] = b
        RHO[k] = w[1]
'''



SHIPPED = Path(__file__).with_name("mf6_kernel.py")

# ---- the four-point kernels of vehicle models (:mod:`.mf6_lanes`) ----------------------------------
#: inputs of one lane (one wheel): slip κ, tan α, load F_z > 0, forward speed |V_x| ≥ 0; the inflation pressure is
#: the coefficient ``PRESSURE`` (one for the vehicle's run: whatever depends on it alone is computed once a call)
LANE_INPUTS = ("kappa", "tan_alpha", "fz", "vx")
LANE_OUTPUTS = ("fx", "fy", "mz", "my")
#: the lane kernels' coefficient vector: :data:`COEFFICIENTS` (the same indices), then the carcass stiffnesses
#: that the MF 6.x relaxation lengths need, then the inflation pressure of the run
LANE_COEFFICIENTS: tuple[str, ...] = (COEFFICIENTS + tuple(k for k in _carcass_keys() if k not in COEFFICIENTS)
                                      + ("PRESSURE",))
LANES_SHIPPED = Path(__file__).with_name("mf6_lanes.py")


def lane_variant_name(fittyp: float, combined: bool, moments: bool = True) -> str:
    """``mf52_combined4``, ``mf6_forces_pure4`` …: the four-point kernel of a generation (FITTYP), slip mode and
    outputs (all of :data:`LANE_OUTPUTS`, or the forces alone)."""
    family = "mf52" if fittyp in (5.0, 6.0, 21.0) else "mf6"
    return f"{family}_{'' if moments else 'forces_'}{'combined' if combined else 'pure'}4"


#: the lane kernels shipped: (FITTYP, combined, moments); MF 5.2's forces alone are :mod:`.mf_kernel`'s
LANE_VARIANTS = tuple((f, c, m) for f, m in ((6.0, True), (61.0, False), (61.0, True)) for c in (True, False))


def _lane_symbols():
    kappa, tan_alpha = sp.Symbol("kappa", real=True), sp.Symbol("tan_alpha", real=True)
    fz, vx = sp.Symbol("fz", positive=True), sp.Symbol("vx", nonnegative=True)
    p_syms = tuple(sp.Symbol(f"c_{n}", positive=True) if n == "PRESSURE" else sp.Symbol(f"c_{n}", real=True)
                   for n in LANE_COEFFICIENTS)
    return (kappa, tan_alpha, fz, vx), p_syms


def lane_exprs(fittyp: float, combined: bool) -> list[sp.Expr]:
    """:data:`LANE_OUTPUTS` of one wheel, as SymPy expressions of :data:`LANE_INPUTS` and the coefficients.

    The modes a vehicle model runs: the file's slip mode, no turn slip, the limit checks' E ≤ 1 (the input
    clamps and the low-speed model are the vehicle model's own business), camber 0, α = atan(tan α) (so the
    model's tan α enters without a tangent), a forward speed ≥ 0 (the caller mirrors backward running)."""
    (kappa, tan_alpha, fz, vx), p_syms = _lane_symbols()
    p = p_syms[-1]
    c = ss.Coefficients(dict(zip(LANE_COEFFICIENTS, p_syms)), FITTYP=fittyp)
    modes = ss.Modes(combined=combined, turn_slip=False, limit_checks=True)
    zero = sp.Integer(0)
    i = ss.Inputs(c, modes, SYMPY, fz=fz, kappa=kappa, alpha=sp.atan(tan_alpha), gamma=zero, vx=vx, p=p, phi=zero,
                  phit=zero, clip=sp.Integer(1))
    out = ss.forces_and_moments(i, c, modes, SYMPY)
    return [out[k] for k in LANE_OUTPUTS]


def lane_relaxation_exprs() -> list[sp.Expr]:
    """``(σ_κ, σ_α, K_xκ)`` of an MF 6.x tyre at load F_z and pressure p, zero slip and camber: σ = K/C with the
    carcass stiffnesses C_x, C_y (:func:`.vertical.carcass_stiffness`; Besselink et al. 2010, (17)–(19))."""

    (kappa, tan_alpha, fz, vx), p_syms = _lane_symbols()
    p = p_syms[-1]
    c = ss.Coefficients(dict(zip(LANE_COEFFICIENTS, p_syms)), FITTYP=61.0)
    modes = ss.Modes(combined=False, turn_slip=False, limit_checks=True)
    zero = sp.Integer(0)
    i = ss.Inputs(c, modes, SYMPY, fz=fz, kappa=zero, alpha=zero, gamma=zero, vx=sp.Integer(1), p=p, phi=zero,
                  phit=zero, clip=sp.Integer(1))
    _, _, kxk = ss.fx_pure(i, c, modes, SYMPY)
    kya = ss.fy_pure(i, c, modes, SYMPY).kya
    cx, cy = vt.carcass_stiffness(c, fz, i.dpi)
    return [sp.Abs(kxk / cx), sp.Abs(kya / cy), kxk]


def lanes_source() -> str:
    """Python source of the four-point kernels (:mod:`.mf6_lanes`): per generation and slip mode, and the MF 6.x
    relaxation lengths ``mf6_relax(y, p, out)`` with ``y = (F_z,)``."""
    from ...codegen import HEADER, lane_function, numba_function

    (kappa, tan_alpha, fz, vx), p_syms = _lane_symbols()
    header = HEADER.replace("SymPy definitions; do not edit",
                            "the Magic Formula equations of laws/pacejka/steady_state.py; do not edit:\n"
                            "# regenerate with `python -m tractionosc.laws.pacejka.kernel6`")
    parts = [header.replace("import numba\n", "import numba\n\nfrom tractionosc.vecmath import atan4, cos4, exp4, "
                                               "sin4  # noqa: F401\n", 1)]
    work = 0
    for fittyp, combined, moments in LANE_VARIANTS:
        exprs = lane_exprs(fittyp, combined)
        text, size = lane_function(lane_variant_name(fittyp, combined, moments), "y, p, out, t",
                                   exprs if moments else exprs[:2], (kappa, tan_alpha, fz, vx), p_syms, cache=False)
        parts.append(text)
        work = max(work, size)
    parts.append(numba_function("mf6_relax", "y, p, out", lane_relaxation_exprs(), "out", None, (fz,), p_syms,
                                sp.Symbol("t_unused")))
    parts.insert(1, f"#: work-array length of the four-point functions\nLANE_WORK = {work}\n\n\n")
    return "".join(parts).rstrip() + "\n"


def lane_coefficient_vector(c: Mapping[str, float], pressure: float) -> np.ndarray:
    """A tyre's coefficients (:func:`.steady_state.coefficient_set`) and the inflation pressure (Pa) of the run as the
    vector the lane kernels read."""
    return np.array([float(c[name]) for name in LANE_COEFFICIENTS[:-1]] + [float(pressure)])


def kernel() -> ModuleType:
    """The kernel module (:mod:`.mf6_kernel`, the shipped text of :func:`kernel_source`)."""
    from . import mf6_kernel

    return mf6_kernel


def points(fittyp: float, modes: ss.Modes, c: Mapping[str, float], columns: Mapping[str, Any],
           shape: tuple[int, ...]) -> dict[str, np.ndarray]:
    """:data:`OUTPUTS` (arrays of ``shape``) at the points given as one array (or scalar) per :data:`INPUTS`
    name, each broadcast to ``shape``."""
    n = int(np.prod(shape))
    Y = np.empty((len(INPUTS), n))
    for j, name in enumerate(INPUTS):
        Y[j].reshape(shape)[...] = 1.0 * modes.limit_checks if name == "clip" else columns[name]  # one copy each
    out = np.empty((len(OUTPUTS), n))
    getattr(kernel(), f"points_{variant_name(fittyp, modes)}")(Y, coefficient_vector(c), out)
    return {name: out[j].reshape(shape) for j, name in enumerate(OUTPUTS)}


if __name__ == "__main__":
    LANES_SHIPPED.write_text(lanes_source())
    print(f"wrote {LANES_SHIPPED}")
    SHIPPED.write_text(kernel_source())
    print(f"wrote {SHIPPED}")


def loaded_radius_62(c: Mapping[str, float], fz: Any, gamma: Any, fx: Any, fy: Any, dpi: Any, omega: Any,
                     *, tol: float = 1e-9) -> tuple[Any, Any, Any]:
    """``(R_l, ρ_z, converged)``: the root of F_z,62(R_l) = F_z to ``tol`` metres.

    Illinois regula falsi (the bracket always holds the root) with a bisection step where the secant would
    leave the bracket, point by point in the compiled kernel (:func:`kernel`). The bracket is first the
    MF 6.1 deflection ± 25 % (which the camber and asymmetry terms move little), else
    [R_Ω − R0/2, R_Ω]. A point no bracket holds (a load the deflection cannot carry) is reported
    unconverged and given the nearer end.
    """
    shape = np.broadcast(fz, gamma, fx, fy, dpi, omega).shape
    fz, gamma, fx, fy, dpi, omega = (np.ascontiguousarray(np.broadcast_to(np.asarray(v, float), shape).ravel())
                                     for v in (fz, gamma, fx, fy, dpi, omega))
    r_om = vt.free_radius(c, omega)
    _, rho61 = vt.loaded_radius_61(c, fz, fx, fy, dpi, omega)
    width = np.maximum(0.25 * rho61, 1e-4)
    lo, hi = r_om - rho61 - width, np.minimum(r_om - rho61 + width, r_om)
    Y = np.stack([fz, gamma, fx, fy, dpi, omega, lo, hi, r_om - 0.5 * c["UNLOADED_RADIUS"], r_om])
    rl, rho, ok = np.empty(fz.size), np.empty(fz.size), np.empty(fz.size)
    kernel().loaded_radius_62(Y, coefficient_vector(c), tol, rl, rho, ok)
    return rl.reshape(shape), rho.reshape(shape), ok.reshape(shape) > 0
