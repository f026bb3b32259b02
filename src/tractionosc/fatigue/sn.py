"""S–N curves in load terms and Miner's rule (Palmgren–Miner linear damage accumulation).

A component's curve (:class:`~tractionosc.params.schema.FatigueComponent`) gives the number of cycles
(rainflow components) or revolutions (load-duration components) it endures at a load L::

    N(L) = N_ref (L_ref / L)^k                       L >= L_D
    N(L) = N_D (L_D / L)^(2k - 1)                    L <  L_D, beyond_knee = "haibach"
    N(L) = infinity                                  L <  L_D, beyond_knee = "cutoff" (endurance limit)
    N(L) = N_ref (L_ref / L)^k                       L <  L_D, beyond_knee = "miner" (elementary Miner)

with the knee's load L_D = L_ref (N_ref / N_D)^(1/k) where ``knee_cycles`` N_D is given (one slope
everywhere otherwise). Damage D = Σ n_i / N(L_i); the component fails at D = 1 (Palmgren–Miner).

- Gears (ISO 6336-6): L is the torque, n the revolutions spent at it (the load duration distribution);
  the torque exponent is half the stress exponent in contact (σ_H ∝ √T), equal to it in bending.
- Rolling bearings (ISO 281): L10 = (C / P)^p 10⁶ revolutions, i.e. the same law with L_ref = C (in
  torque terms), N_ref = 10⁶ and k = p (3 ball, 10/3 roller) and no knee; the equivalent load over a
  duty is P = (Σ n_i P_i^p / Σ n_i)^(1/p).
- Shafts: L is the rainflow range, corrected for the mean by Goodman, ΔL / (1 − |L_m| / L_u).

The damage-equivalent load (range) of a rainflow count at N_eq cycles with exponent m is
ΔL_eq = (Σ n_i ΔL_i^m / N_eq)^(1/m): a sine of amplitude A over N cycles gives 2A at N.
"""

from __future__ import annotations

import numpy as np

from ..errors import UserInputError


def knee_load(component) -> float | None:
    """L_D: the load at the knee, or None for a curve of one slope."""
    if component.knee_cycles is None:
        return None
    k = component.exponent
    return component.reference_load * (component.reference_cycles / component.knee_cycles) ** (1.0 / k)


def inverse_life(component, load: np.ndarray) -> np.ndarray:
    """1 / N(L) for loads ``load`` ≥ 0 (zero load does no damage)."""
    load = np.abs(np.asarray(load, dtype=float))
    k = component.exponent
    with np.errstate(divide="ignore", over="ignore"):
        out = (load / component.reference_load) ** k / component.reference_cycles
        ld = knee_load(component)
        if ld is not None and component.beyond_knee != "miner":
            below = load < ld
            if component.beyond_knee == "cutoff":
                out = np.where(below, 0.0, out)
            else:  # Haibach: 2k - 1 from the knee's point (L_D, N_D)
                out = np.where(below, (load / ld) ** (2 * k - 1) / component.knee_cycles, out)
    return out


def goodman(component, ranges: np.ndarray, means: np.ndarray) -> np.ndarray:
    """Ranges corrected for the mean (rainflow components with ``mean_correction = "goodman"``)."""
    if component.mean_correction != "goodman":
        return ranges
    ratio = np.abs(means) / component.ultimate_load
    if np.any(ratio >= 1.0):
        worst = float(np.max(np.abs(means)))
        raise UserInputError(f"a cycle's mean torque {worst:.6g} N*m reaches the ultimate load "
                             f"{component.ultimate_load:.6g} N*m: the Goodman correction is undefined (the part "
                             "fails statically)", field="fatigue.ultimate_load")
    return ranges / (1.0 - ratio)


def equivalent_range(sum_of_powers: float, exponent: float, reference_cycles: float) -> float:
    """ΔL_eq = (Σ n ΔL^m / N_eq)^(1/m)."""
    return float((sum_of_powers / reference_cycles) ** (1.0 / exponent)) if sum_of_powers > 0 else 0.0
