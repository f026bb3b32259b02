"""Write ``bus_regression.json``: what the twin gives today for every shipped scenario.

Run it only when a change of the twin's physics is intended (the regression test,
``tests/test_bus_regression.py``, exists to show that a refactor changed nothing)::

    python tests/reference/make_bus_regression.py

Recorded per scenario: the power balance, the end state, the oscillation metric's per-wheel maxima and
zones, the modal table at t = 0; over all runs: the §6.2 claims' numbers and verdicts.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from tractionosc.studies import paper
from tractionosc.params.schema import MECHANISMS_OFF

OUT = Path(__file__).with_name("bus_regression.json")


def _clean(x):
    if isinstance(x, dict):
        return {str(k): _clean(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_clean(v) for v in x]
    if isinstance(x, (float, np.floating)):
        return None if not math.isfinite(float(x)) else float(x)
    if isinstance(x, (np.integer,)):
        return int(x)
    return x


def record(runs: dict) -> dict:
    """The reference numbers of ``runs`` (``paper.run_all()``)."""
    scenarios = {}
    for sid, run in runs.items():
        ds = run.ds
        scenarios[sid] = {
            "balance": {k: ds.attrs[k] for k in ("work_J", "dissipated_J", "mechanical_energy_change_J",
                                                 "power_balance_residual")},
            "t_final": ds.attrs["t_final"],
            "final": {"vx": float(ds["vx"].values[-1]), "X": float(ds["X"].values[-1]),
                      "Y": float(ds["Y"].values[-1]), "yaw": float(ds["yaw"].values[-1]),
                      "wheel_speed": ds["wheel_speed"].values[-1].tolist(),
                      "rotor_speed": ds["rotor_speed"].values[-1].tolist()},
            "mean": {name: ds[name].values.mean(axis=0).tolist() for name in
                     ("wheel_torque", "fx", "fz", "motor_torque")},
            "metric": run.metric.summary(),
            "modes": [{"frequency_hz": m.frequency_hz, "damping_ratio": m.damping_ratio,
                       "eigenvalue": [m.eigenvalue.real, m.eigenvalue.imag],
                       "dominant": m.dominant_states[0]} for m in run.modal],
        }
    claims = [{"scenario": c.scenario, "paper": c.paper, "verdict": c.verdict, "numbers": c.numbers}
              for c in paper.claims(runs)]
    return _clean({"scenarios": scenarios, "claims": claims})


if __name__ == "__main__":
    OUT.write_text(json.dumps(record(paper.run_all(progress=print, overrides={"traction_control.method": "threshold", "driver.response_time": 0.0, **MECHANISMS_OFF})), indent=1) + "\n")
    print(f"wrote {OUT}")
