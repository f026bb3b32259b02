"""A road test of the paper's bus made by the twin itself, with known hidden values (the calibration's truth).

The values the drive line "really" has are hidden in it (:data:`HIDDEN`: shaft stiffness 1.6e5 N·m/rad instead of
the preset's 1.2e5, tyre longitudinal stiffness 0.9e6 N/m instead of 1.2e6), on another road (ISO 8608 class C,
seed 7), logged as a logger writes: jittered time stamps around 200 Hz, noise, torque offsets, the rotor speed
in rpm and a wheel speed as a circumferential speed in km/h. :data:`CHANNEL_MAP` is the map that reads it.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

HIDDEN = {"drive.shaft_stiffness": 1.6e5, "tire.longitudinal_stiffness": 0.9e6, "road.seed": 7}
SCENARIO = "straight-accel-dry"
T_END = 12.0
CHANNEL_MAP = """# Channel map of a road test written by tractionosc.bus.road_test (roles of tractionosc.signals.channelmap).
[wheel_torque.RL]
channel = "T_RL"
[wheel_torque.RR]
channel = "T_RR"
[rotor_speed.RL]
channel = "n_RL"
[wheel_speed.RR]
channel = "v_RR"
"""


def write(out: str | Path, *, fs: float = 200.0, seed: int = 1) -> Path:
    """Run the twin with :data:`HIDDEN` and write its log as CSV to ``out`` (see the module docstring)."""
    from .twin import BusTwin

    out = Path(out)
    twin = BusTwin.from_scenario(SCENARIO, overrides=HIDDEN, t_end=T_END)
    ds = twin.run()
    t = ds["time"].values
    rng = np.random.default_rng(seed)
    stamps = np.cumsum(np.r_[0.0, (1 / fs) * (1 + 0.15 * rng.standard_normal(int(T_END * fs)))])
    stamps = stamps[stamps < t[-1]]

    def at(x):
        return np.interp(stamps, t, x)

    noise = rng.standard_normal
    r_e = twin.params.values.tire.rolling_radius
    columns = {
        "T_RL[Nm]": at(ds["wheel_torque"].sel(wheel="RL").values) + 35.0 + 15.0 * noise(stamps.size),
        "T_RR[Nm]": at(ds["wheel_torque"].sel(wheel="RR").values) - 20.0 + 15.0 * noise(stamps.size),
        "n_RL[rpm]": at(ds["rotor_speed"].sel(motor="RL").values) * 60 / (2 * np.pi) + 2.0 * noise(stamps.size),
        "v_RR[km/h]": at(ds["wheel_speed"].sel(wheel="RR").values) * r_e * 3.6 + 0.02 * noise(stamps.size),
    }
    from ..io_utils import write_text_atomic

    lines = ["time[s]," + ",".join(columns)]
    lines += [f"{stamps[k]:.6f}," + ",".join(f"{v[k]:.4f}" for v in columns.values()) for k in range(stamps.size)]
    return write_text_atomic(out, "\n".join(lines) + "\n")


def write_map(out: str | Path) -> Path:
    """Write :data:`CHANNEL_MAP` to ``out``."""
    from ..io_utils import write_text_atomic

    return write_text_atomic(Path(out), CHANNEL_MAP)
