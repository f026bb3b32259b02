"""What each mechanism of issue 24 changes (docs/validation-bus.md, section 6): the RL wheel torque's 3-15 Hz
amplitude, F_x's 3-15 Hz RMS and the motor torque's PSD peak, median over road seeds 1-4, for each mechanism alone
from all off and for all on (the preset).

    python docs/scripts/mechanisms_effect.py [SCENARIO ...]
"""

import sys

import numpy as np
from scipy.signal import welch

from tractionosc.runs.metrics import band_pass
from tractionosc.studies.suppression import band_amplitude
from tractionosc.bus.twin import BusTwin
from tractionosc.params.schema import MECHANISMS_OFF

OFF = dict(MECHANISMS_OFF)
CONFIGS = {
    "off": OFF,
    "tilted contact": dict(OFF, **{"mechanisms.tilted_contact": True}),
    "enveloping": dict(OFF, **{"mechanisms.enveloping": True}),
    "isotropic tracks": dict(OFF, **{"road.coherence": "isotropic"}),
    "load-dependent radius": dict(OFF, **{"mechanisms.load_dependent_radius": True}),
    "anti-squat links": dict(OFF, **{"mechanisms.anti_squat": True}),
    "links + wind-up": dict(OFF, **{"mechanisms.anti_squat": True, "mechanisms.axle_windup": True}),
    "all (preset)": {},
}


def measure(ds, wheel: int = 2) -> tuple[float, float, float]:
    """(torque amplitude N·m, F_x RMS N, motor-torque PSD peak Hz) of one run."""
    t = ds["time"].values
    fs = 1.0 / float(np.median(np.diff(t)))
    fx = band_pass(ds["fx"].values[:, wheel], (3.0, 15.0), fs)[t > t[0] + 1.0]
    m = ds["motor_torque"].values[:, 0][t > t[0] + 2.0]
    f, p = welch(m - m.mean(), fs=fs, nperseg=min(m.size, 1024))
    sel = (f >= 2.0) & (f <= 25.0)
    return float(band_amplitude(ds, (3.0, 15.0), 1.0)[wheel]), float(fx.std()), float(f[sel][np.argmax(p[sel])])


def main(scenarios: list[str]) -> None:
    print("scenario | mechanisms | torque amplitude [N·m] | F_x RMS [N] | motor-torque peak [Hz]")
    for sid in scenarios:
        for name, overrides in CONFIGS.items():
            values = [measure(BusTwin.from_scenario(sid, overrides=dict(overrides, **{"road.seed": seed})).run())
                      for seed in (1, 2, 3, 4)]
            amp, rms, peak = np.median(np.array(values), axis=0)
            print(f"{sid} | {name} | {amp:.0f} | {rms:.0f} | {peak:.2f}", flush=True)


if __name__ == "__main__":
    main(sys.argv[1:] or ["straight-accel-dry", "turn-accel-dry"])
