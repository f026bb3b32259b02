"""The Magic Formula tyre built from a ``.tir`` file, and the ``pacejka`` friction law.

:class:`MagicFormulaTire` evaluates the steady-state forces of :mod:`.formulas` for arrays of
(κ, α, γ, Fz) with NumPy broadcasting, gives the same equations as SymPy expressions and as
numba-compiled scalar functions generated from them, and reports the closed-form characteristics
(peak μ, slip stiffnesses, relaxation lengths). ``USE_MODE`` of the file decides pure (3) or
combined (4) slip. ``TYRESIDE``: the coefficients are used as written, i.e. for the side named in
the file; ``mirror=True`` evaluates the tyre mounted on the other side
(``Fy(α, γ) → -Fy(-α, -γ)``, ``Fx(α, γ) → Fx(-α, -γ)``).
"""

from __future__ import annotations

import dataclasses
from functools import cached_property
from pathlib import Path
from typing import Any, Callable, ClassVar, Mapping

import numpy as np
import sympy as sp

from ...errors import LawDomainError, UserInputError
from ...symbolic.namespaces import NUMPY, SYMPY
from ..base import Law, compile_expression, param, register_law
from . import formulas as mf
from . import steady_state
from .evaluate import evaluate
from ...data import tire_path
from .tir import TirFile, read_tir

SYMBOLS = {n: sp.Symbol(n, real=True) for n in ("kappa", "alpha", "gamma")}
SYMBOLS["fz"] = sp.Symbol("fz", positive=True)


#: The largest road friction coefficient a tyre is rescaled to (racing slicks on a warm, dry track reach ~1.8).
MU_ROAD_MAX = 3.0


class MagicFormulaTire:
    """A tyre of a ``.tir`` file with optional road friction ``mu_road`` (see :func:`coefficient_set`)."""

    def __init__(self, tir: TirFile | str | Path, *, mu_road: float | None = None, mirror: bool = False) -> None:
        self.tir = tir if isinstance(tir, TirFile) else read_tir(tire_path(tir))
        if mu_road is not None and not (np.isfinite(mu_road) and 0 < mu_road <= MU_ROAD_MAX):
            raise UserInputError(f"got {mu_road}", field="--mu-road",
                                 allowed=f"a finite friction coefficient in (0, {MU_ROAD_MAX:g}]")
        self.mu_road = mu_road
        self.mirror = mirror
        self.c = mf.coefficient_set(self.tir.coefficients(), mu_road=mu_road)
        use_mode = int(abs(self.tir.get("MODEL", "USE_MODE", 4.0))) % 10
        self.combined = use_mode >= 4
        self.side = str(self.tir.get("MODEL", "TYRESIDE", "LEFT")).upper()
        self.fittyp = self.tir.fittyp
        flat = self.tir.coefficients()
        if mu_road is not None:  # the same road rescaling as the force kernels (see formulas.coefficient_set)
            flat = {**flat, "LMUX": self.c["LMUX"], "LMUY": self.c["LMUY"]}
        self.c6 = steady_state.coefficient_set(flat, self.fittyp)

    # ---- properties of the file -----------------------------------------------------------
    @property
    def nominal_load(self) -> float:
        return self.c["FNOMIN"]

    @property
    def unloaded_radius(self) -> float:
        return self.c["UNLOADED_RADIUS"]

    def _at(self, fz: float | None, gamma: float) -> dict[str, np.ndarray]:
        return self.evaluate(fz=fz, gamma=gamma, limit_checks=False)

    def peak_mu(self, fz: float | None = None, gamma: float = 0.0) -> tuple[float, float]:
        """Closed-form peak coefficients ``(|D_x|/F_z, |D_y|/F_z)`` (4.E13, 4.E23) at ``fz`` (default nominal)."""
        fz = self.nominal_load if fz is None else fz
        if self.fittyp in (61, 62):
            out = self._at(fz, gamma)
            return abs(float(out["mu_x"])), abs(float(out["mu_y"]))
        return abs(float(mf.mu_x(fz, gamma, self.c, NUMPY))), abs(float(mf.mu_y(fz, gamma, self.c, NUMPY)))

    def slip_stiffness(self, fz: float | None = None, gamma: float = 0.0) -> tuple[float, float]:
        """Closed-form ``(K_xκ in N, K_yα in N/rad)`` (4.E15, 4.E25) at ``fz`` (default nominal)."""
        fz = self.nominal_load if fz is None else fz
        if self.fittyp in (61, 62):
            out = self._at(fz, gamma)
            return float(out["kxk"]), float(out["kya"])
        return float(mf.kx(fz, self.c, NUMPY)), float(mf.ky(fz, gamma, self.c, NUMPY))

    def relaxation_lengths(self, fz: float | None = None, gamma: float = 0.0) -> tuple[float, float]:
        """``(σκ, σα)`` in m; zero where the file has no PTX/PTY coefficients (MF 6.x: K/C of the carcass)."""
        fz = self.nominal_load if fz is None else fz
        if self.fittyp in (61, 62):
            out = self._at(fz, gamma)
            return float(np.nan_to_num(out["sigma_x"])), float(np.nan_to_num(out["sigma_y"]))
        return (float(mf.relaxation_length_x(fz, self.c, NUMPY)),
                float(mf.relaxation_length_y(fz, gamma, self.c, NUMPY)))

    @property
    def has_pressure(self) -> bool:
        """MF 6.x files model the inflation pressure (NOMPRES and the PP* coefficients); MF 5.2 files do not."""
        return self.fittyp in (61, 62)

    @property
    def has_turn_slip(self) -> bool:
        return "TURNSLIP_COEFFICIENTS" in self.tir.sections

    def contents(self) -> list[str]:
        """What the file describes, as the model reads it."""
        parts = ["pure and combined slip forces F_x, F_y", "moments M_x, M_y, M_z (trail, residual torque)"]
        if self.has_pressure:
            parts.append(f"inflation pressure (nominal {self.c6['NOMPRES']:g} Pa, inflated {self.c6['INFLPRES']:g} Pa)")
        if self.has_turn_slip:
            parts.append("turn slip ([TURNSLIP_COEFFICIENTS])")
        parts.append("loaded radius by the MF 6.2 vertical model" if self.fittyp == 62
                     else "loaded radius by the MF 5.2/6.1 quadratic deflection")
        parts.append("effective rolling radius, contact patch, relaxation lengths")
        return parts

    def evaluate(self, *, fz: Any = None, kappa: Any = 0.0, alpha: Any = 0.0, gamma: Any = 0.0, phit: Any = 0.0,
                 vx: Any = None, pressure: Any = None, omega: Any = None, combined: bool | None = None,
                 turn_slip: bool = False, limit_checks: bool = True,
                 compiled: bool | None = None) -> dict[str, np.ndarray]:
        """Every steady-state output (:data:`~.evaluate.OUTPUTS`) at broadcast inputs, ISO-W frame, SI units.

        ``vx`` defaults to the file's LONGVL, ``pressure`` to its INFLPRES; ``combined`` to the file's
        USE_MODE; ``turn_slip`` needs the file's [TURNSLIP_COEFFICIENTS]; ``limit_checks`` clamps the inputs
        to the file's ranges and applies the low-speed model (TNO's default). Coefficients as in the file
        (TYRESIDE as written). ``compiled``: the generated numba kernel or the NumPy form of the same equations
        (default: the kernel from 64 points on).
        """
        if turn_slip and not self.has_turn_slip:
            raise UserInputError("the file has no [TURNSLIP_COEFFICIENTS]: turn slip cannot be evaluated",
                                 source=self.tir.path, field="turn slip", allowed="turn slip off for this file")
        if pressure is not None:
            if not self.has_pressure:
                raise UserInputError(f"a {self.tir.version_label} file has no pressure model", source=self.tir.path,
                                     field="pressure", allowed="an MF 6.1 or 6.2 file (NOMPRES and the PP* coefficients)")
            p = np.asarray(pressure, float)
            if not np.all(p > 0):
                raise UserInputError(f"inflation pressure must be > 0, got {p[~(p > 0)].flat[0]:g} Pa",
                                     field="pressure", allowed="> 0 Pa")
        modes = steady_state.Modes(combined=self.combined if combined is None else combined, turn_slip=turn_slip,
                                   limit_checks=limit_checks)
        return evaluate(self.c6, modes, fz=self.nominal_load if fz is None else fz, kappa=kappa, alpha=alpha,
                        gamma=gamma, phit=phit, vx=vx, p=pressure, omega=omega, compiled=compiled)

    def summary(self) -> dict[str, Any]:
        mux, muy = self.peak_mu()
        kxk, kya = self.slip_stiffness()
        sx, sy = self.relaxation_lengths()
        return {
            "file": self.tir.path, "format": self.tir.format_label, "fittyp": self.fittyp,
            "file_version": self.tir.get("MDI_HEADER", "FILE_VERSION"), "tyreside": self.side,
            "contains": self.contents(), "unknown_keys": self.tir.unknown,
            "default_modes": (f"{'combined' if self.combined else 'pure'} slip (USE_MODE), turn slip "
                              f"{'on' if self.has_turn_slip else 'off (no [TURNSLIP_COEFFICIENTS])'}, limit checks on; "
                              "ISO-W, SI units, radians"),
            "use_mode": int(self.tir.get("MODEL", "USE_MODE", 4.0)), "combined_slip": self.combined,
            "nominal_load_N": self.nominal_load, "unloaded_radius_m": self.unloaded_radius,
            "peak_mu_x": mux, "peak_mu_y": muy,
            "slip_stiffness_x_N": kxk, "cornering_stiffness_N_per_rad": kya,
            "relaxation_length_x_m": sx, "relaxation_length_y_m": sy,
            "mu_road": self.mu_road,
        }

    # ---- forces ----------------------------------------------------------------------------
    def forces(self, kappa: Any = 0.0, alpha: Any = 0.0, gamma: Any = 0.0, fz: Any = None,
               xp: Any = NUMPY) -> tuple[Any, Any]:
        """Steady-state ``(Fx, Fy)`` in N; arrays broadcast. ``Fz <= 0`` gives zero forces."""
        if fz is None:
            fz = self.nominal_load
        if self.fittyp in (61, 62):
            return self._forces6(kappa, alpha, gamma, fz, xp)
        sgn = -1.0 if self.mirror else 1.0
        if xp is NUMPY:
            kappa, alpha, gamma, fz = (np.asarray(a, dtype=float) for a in (kappa, alpha, gamma, fz))
            loaded = fz > 0
            fz = np.where(loaded, fz, 0.0)
        a, g = sgn * alpha, sgn * gamma
        if self.combined:
            fx = mf.fx_combined(kappa, a, fz, g, self.c, xp)
            fy = mf.fy_combined(kappa, a, fz, g, self.c, xp)
        else:
            fx = mf.fx_pure(kappa, fz, g, self.c, xp) + 0 * a
            fy = mf.fy_pure(a, fz, g, self.c, xp) + 0 * kappa
        fy = sgn * fy
        if xp is NUMPY:
            fx, fy = np.where(loaded, fx, 0.0), np.where(loaded, fy, 0.0)
        return fx, fy

    def _forces6(self, kappa: Any, alpha: Any, gamma: Any, fz: Any, xp: Any) -> tuple[Any, Any]:
        """MF 6.x ``(Fx, Fy)`` of :mod:`.steady_state` at the file's LONGVL and INFLPRES, no limit checks."""
        sgn = -1.0 if self.mirror else 1.0
        modes = steady_state.Modes(combined=self.combined, limit_checks=False)
        c = self.c6
        if xp is NUMPY:
            kappa, alpha, gamma, fz = np.broadcast_arrays(*(np.asarray(a, float) for a in (kappa, alpha, gamma, fz)))
            out = evaluate(c, modes, fz=fz, kappa=kappa, alpha=sgn * alpha, gamma=sgn * gamma)
            loaded = fz > 0
            return np.where(loaded, out["fx"], 0.0), np.where(loaded, sgn * out["fy"], 0.0)
        i = steady_state.Inputs(c, modes, xp, fz=fz, kappa=kappa, alpha=sgn * alpha, gamma=sgn * gamma,
                                vx=c["LONGVL"], p=c["INFLPRES"], phi=0, phit=0)
        out = steady_state.forces_and_moments(i, c, modes, xp)
        return out["fx"], sgn * out["fy"]

    def grid(self, fz: float, kappa: Any = (0.0,), alpha: Any = (0.0,), gamma: float = 0.0) -> list[dict[str, float]]:
        """Forces on the grid κ × α (κ outer, α inner) at one load: ``[{fz, kappa, alpha, fx, fy}, ...]``."""
        k, a = np.meshgrid(np.asarray(kappa, float), np.asarray(alpha, float), indexing="ij")
        fx, fy = self.forces(k.ravel(), a.ravel(), gamma, fz)
        return [{"fz": float(fz), "kappa": float(ki), "alpha": float(ai), "fx": float(x), "fy": float(y)}
                for ki, ai, x, y in zip(k.ravel(), a.ravel(), np.atleast_1d(fx), np.atleast_1d(fy))]

    def fx(self, kappa: Any, alpha: Any = 0.0, gamma: Any = 0.0, fz: Any = None) -> Any:
        return self.forces(kappa, alpha, gamma, fz)[0]

    def fy(self, alpha: Any, kappa: Any = 0.0, gamma: Any = 0.0, fz: Any = None) -> Any:
        return self.forces(kappa, alpha, gamma, fz)[1]

    def expressions(self) -> tuple[sp.Expr, sp.Expr]:
        """``(Fx, Fy)`` as SymPy expressions of the symbols kappa, alpha, gamma, fz (Fz > 0)."""
        s = SYMBOLS
        return self.forces(s["kappa"], s["alpha"], s["gamma"], s["fz"], xp=SYMPY)

    @cached_property
    def compiled(self) -> tuple[Callable[..., float], Callable[..., float]]:
        """numba scalar functions ``fx(kappa, alpha, gamma, fz)``, ``fy(...)`` generated from :meth:`expressions`."""
        args = tuple(SYMBOLS[n] for n in ("kappa", "alpha", "gamma", "fz"))
        fx, fy = self.expressions()
        return compile_expression(fx, args), compile_expression(fy, args)


@register_law
@dataclasses.dataclass(frozen=True)
class Pacejka(Law):
    """Longitudinal Magic Formula force ``Fx(κ)`` at fixed load, slip angle and camber, as a friction law."""

    family: ClassVar[str] = "pacejka"
    variables: ClassVar[tuple[str, ...]] = ("kappa",)
    variable_kinds: ClassVar[tuple[str, ...]] = ("dimensionless",)
    summary: ClassVar[str] = "Magic Formula Fx(kappa) of a .tir file (PAC2002 / MF 5.x)"
    example: ClassVar[dict] = {"tir": "CityBus_Pac02Tire.tir"}
    example_range: ClassVar[tuple[float, float]] = (-1.0, 1.0)

    tir: str = dataclasses.field(metadata={"doc": "path of the .tir file"})
    fz: float | None = param("force", "vertical load (N); default the file's FNOMIN", None)
    alpha: float = param("angle", "slip angle (rad)", 0.0)
    gamma: float = param("angle", "camber (rad)", 0.0)
    mu_road: float | None = param("dimensionless", "road peak friction at nominal load", None)

    def __post_init__(self) -> None:
        if self.fz is not None and not self.fz > 0:
            raise LawDomainError(f"fz must be > 0, got {self.fz}", field="fz", allowed="fz > 0")
        _ = self.tire

    @cached_property
    def tire(self) -> MagicFormulaTire:
        return MagicFormulaTire(self.tir, mu_road=self.mu_road)

    @property
    def load(self) -> float:
        return self.tire.nominal_load if self.fz is None else self.fz

    @property
    def reference_load(self) -> float:
        """The load the force curve is taken at (N)."""
        return self.load

    def self_check(self) -> list[str]:
        """The file's slip stiffness at the law's load."""
        kx, _ = self.tire.slip_stiffness(self.load)
        return [f"slip stiffness K_x = {kx:.6g} N at Fz = {self.load:g} N"]

    def parameters(self) -> dict[str, float]:
        return {}

    def expression(self, *, substitute: bool = True) -> sp.Expr:
        fx, _ = self.tire.expressions()
        subs = {SYMBOLS["alpha"]: self.alpha, SYMBOLS["gamma"]: self.gamma, SYMBOLS["fz"]: self.load}
        return fx.subs(subs)

    def variable_symbols(self) -> dict[str, sp.Symbol]:
        return {"kappa": SYMBOLS["kappa"]}

    def __call__(self, kappa: Any) -> Any:
        return self.tire.fx(kappa, self.alpha, self.gamma, self.load)

    @classmethod
    def from_mapping(cls, mapping: Mapping[str, Any], *, source: str | None = None, prefix: str = "friction"):
        data = dict(mapping)
        if "tir" in data:
            given = Path(str(data["tir"]))
            if source and not given.is_absolute() and (Path(source).parent / given).exists():
                given = Path(source).parent / given
            data["tir"] = str(tire_path(given))
        return super().from_mapping(data, source=source, prefix=prefix)
