"""What the tyre's moments change in the twin (docs/validation-tire.md, "The bus twin with MF 6 files"): in a
scenario (default ``turn-accel-dry``), with the preset's PAC2002 file and with the MF 6.2 example, each with
``mechanisms.tyre_moments`` off and on — the steering torque while steering (median and largest |.|), the yaw
rate and lateral velocity at the run's end, the rear-left wheel's rolling-resistance moment (median over the run) and the
power balance.

    python docs/scripts/tyre_moments_effect.py [SCENARIO]
"""

import sys

import numpy as np

from tractionosc.bus.layout import O, S
from tractionosc.bus.twin import BusTwin

CASES = {"PAC2002": {}, "PAC2002, moments": {"mechanisms.tyre_moments": True},
         "MF 6.2": {"tire.tir_file": "bus_mf62.tir"},
         "MF 6.2, moments": {"tire.tir_file": "bus_mf62.tir", "mechanisms.tyre_moments": True}}


def main(scenario: str = "turn-accel-dry") -> None:
    for label, overrides in CASES.items():
        twin = BusTwin.from_scenario(scenario, overrides=overrides)
        t, y, *_ = twin.integrate()
        out = twin.outputs(t, y)
        steering = np.abs(out[:, O.STEER_ANGLE]) > 0.02
        torque = np.abs(out[steering, O.STEER_TORQUE]) if steering.any() else np.zeros(1)
        k = len(t) - 1
        print(f"{label:<18} steering torque median {np.median(torque):6.0f} N*m, max {torque.max():6.0f}; "
              f"at {t[k]:g} s yaw rate {y[k, S.YAW_RATE]:.4f} rad/s, v_y {y[k, S.VY]:+.4f} m/s; "
              f"M_y RL median {np.median(out[1:, O.MY + 2]):5.0f} N*m; "
              f"power balance {twin.power_balance(y)['power_balance_residual']:.1e}")


if __name__ == "__main__":
    main(*sys.argv[1:2])
