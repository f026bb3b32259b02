"""Write examples/road-test-straight-accel.csv: a road test of the paper's bus made by the twin itself.

The values the drive line really has are hidden in it (shaft stiffness 1.6e5 N*m/rad instead of the preset's
1.2e5, tyre longitudinal stiffness 0.9e6 N/m instead of 1.2e6), on another road (ISO 8608 class C, seed 7),
logged as a logger writes: 200 Hz with jittered time stamps, noise, a torque offset, the rotor speed in rpm and
a wheel speed as a circumferential speed in km/h. `tractionosc calibrate` should find the hidden values:

    python examples/make_road_test.py
    tractionosc calibrate examples/road-test-straight-accel.csv --scenario straight-accel-dry --t-end 12 \\
        --map examples/road-test-map.toml --free drive.shaft_stiffness --free tire.longitudinal_stiffness
"""

from pathlib import Path

import numpy as np

from tractionosc.bus.twin import BusTwin

HIDDEN = {"drive.shaft_stiffness": 1.6e5, "tire.longitudinal_stiffness": 0.9e6, "road.seed": 7}
HERE = Path(__file__).parent


def main(out: Path = HERE / "road-test-straight-accel.csv", fs: float = 200.0, seed: int = 1) -> Path:
    """Run the hidden twin and write its log (see the module docstring)."""
    ds = BusTwin.from_scenario("straight-accel-dry", overrides=HIDDEN, t_end=12.0).run()
    t = ds["time"].values
    rng = np.random.default_rng(seed)
    stamps = np.cumsum(np.r_[0.0, (1 / fs) * (1 + 0.15 * rng.standard_normal(int(12 * fs)))])
    stamps = stamps[stamps < t[-1]]

    def at(x):
        return np.interp(stamps, t, x)

    noise = rng.standard_normal
    columns = {
        "T_RL[Nm]": at(ds["wheel_torque"].sel(wheel="RL").values) + 35.0 + 15.0 * noise(stamps.size),
        "T_RR[Nm]": at(ds["wheel_torque"].sel(wheel="RR").values) - 20.0 + 15.0 * noise(stamps.size),
        "n_RL[rpm]": at(ds["rotor_speed"].sel(motor="RL").values) * 60 / (2 * np.pi) + 2.0 * noise(stamps.size),
        "v_RR[km/h]": at(ds["wheel_speed"].sel(wheel="RR").values) * 0.466 * 3.6 + 0.02 * noise(stamps.size),
    }
    with open(out, "w", encoding="utf-8") as fh:
        fh.write("time[s]," + ",".join(columns) + "\n")
        for k in range(stamps.size):
            fh.write(f"{stamps[k]:.6f}," + ",".join(f"{v[k]:.4f}" for v in columns.values()) + "\n")
    return out


if __name__ == "__main__":
    print(main())
