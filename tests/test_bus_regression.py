"""The twin's results pinned: a change of its structure must not change its physics.

``tests/reference/bus_regression.json`` was written by ``tests/reference/make_bus_regression.py`` from the
twin before it was made of composable parts (issue 10). For the same parameters every shipped scenario
must give the same §6.2 claims, modal table and power balance. The reference has the traction control of that
time, the static torque cut above a slip threshold; issue 11 made a PI slip controller the default, so the
pin runs with ``traction_control.method = "threshold"`` (the PI's own figures are asserted by
``tests/test_suppression.py``), with every mechanism of issue 24 off (:data:`MECHANISMS_OFF`: the preset has
them on since; with them off the twin is the one pinned here), and without the driver's pedal response lag in
speed mode (``driver.response_time = 0``: issue 25 gave the speed-following driver of ``urban-route`` a 0.2 s
lag, a change of the model, not of its structure). Tolerances, and why:

* modal table at t = 0 (a linearisation, no integration): every oscillatory mode's frequency 1e-6 relative and
  damping ratio 1e-6 absolute, its dominant state the same up to the side (a left/right pair of equal
  frequency may be split either way), every real eigenvalue 1e-6 relative; eigenvalues at the level of the
  finite-difference noise (below 1e-7 of the largest) are not physics and are not compared;
* power balance: work and dissipation 1e-4 relative (reordered floating-point sums change the adaptive steps
  a little), the residual below the twin's limit 1e-4; ``turn-accel-ice`` 5e-4 (:data:`BALANCE_REL`): the bus
  slides and its dissipation is only as accurate as the solver — it moves 3.6e-4 between rtol 1e-5 and 7e-6
  (1,266,247 J against 1,265,788 J), and a rounding-level change of the tyre kernel (``sin 2 atan x`` written
  as ``2x/(1 + x²)``) moved it 1.3e-4; ``turn-regen-ice`` 1e-3: it ends at standstill, and whether the stop falls
  on the sample at 11.290 s or at 11.295 s moves its dissipation by about 1,000 J (4.9e-4) — the twin before
  the four-wheel Magic Formula gave 2,098,810 J at rtol 1e-5 and 2,097,674 J at 7e-6, after it 2,097,728 J;
* end time: exact, except for a run that ends at standstill: within one sample, and its end state within
  5e-3 of the scale below (one 5 ms sample of braking at 1 g: 0.05 m/s, 0.1 rad/s at a wheel, 2.2 at a rotor);
* end state, means: 1e-3 of the quantity's scale (at least its scale in these runs: 10 m/s, 10 m, 20 rad/s
  for a wheel, 450 rad/s for a rotor; a run that ends in a skid on ice comes to rest a mm/s differently);
* oscillation metric and §6.2 numbers: 1 % (band RMS over 1 s windows of runs that slide, where a step
  taken elsewhere moves a sample), zones: same count, ends within 20 ms; verdicts identical.
"""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import numpy as np
import pytest

from tractionosc.studies import paper
from tractionosc.params.schema import MECHANISMS_OFF
from tractionosc.bus.scenario import load_scenario

REFERENCE = json.loads((Path(__file__).parent / "reference" / "bus_regression.json").read_text())
pytestmark = pytest.mark.slow
BALANCE_REL = {"turn-accel-ice": 5e-4, "turn-regen-ice": 1e-3}
END_SCALE = {"vx": 10.0, "X": 10.0, "Y": 10.0, "yaw": 1.0, "wheel_speed": 20.0, "rotor_speed": 450.0}
#: The twin the reference was made of (module docstring).
PINNED = {"traction_control.method": "threshold", "driver.response_time": 0.0, **MECHANISMS_OFF}


@pytest.fixture(scope="module")
def recorded():
    import importlib.util

    spec = importlib.util.spec_from_file_location("make_bus_regression",
                                                  Path(__file__).parent / "reference" / "make_bus_regression.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.record(paper.run_all(overrides=PINNED))


def _close(actual, expected, rel, where):
    if expected is None:
        assert actual is None, where
    elif isinstance(expected, str):
        assert actual == expected, where
    elif isinstance(expected, list):
        assert len(actual) == len(expected), where
        for i, (a, e) in enumerate(zip(actual, expected)):
            _close(a, e, rel, f"{where}[{i}]")
    elif isinstance(expected, dict):
        assert set(actual) == set(expected), where
        for k in expected:
            _close(actual[k], expected[k], rel, f"{where}.{k}")
    else:
        assert actual == pytest.approx(expected, rel=rel, abs=rel * 1e-3), where


def _family(state: str) -> str:
    """A state's name without its wheel or motor suffix (rotor_RL → rotor)."""
    return re.sub(r"_(FL|FR|RL|RR)$", "", state)


def _split_modes(modes):
    scale = max(math.hypot(*m["eigenvalue"]) for m in modes)
    physical = [m for m in modes if math.hypot(*m["eigenvalue"]) > 1e-7 * scale]
    oscillatory = sorted((m for m in physical if m["frequency_hz"] > 1e-3), key=lambda m: m["frequency_hz"])
    real = sorted(m["eigenvalue"][0] for m in physical if m["frequency_hz"] <= 1e-3)
    return oscillatory, real


@pytest.mark.parametrize("sid", sorted(REFERENCE["scenarios"]))
def test_modal_table_is_unchanged(recorded, sid):
    got, got_real = _split_modes(recorded["scenarios"][sid]["modes"])
    ref, ref_real = _split_modes(REFERENCE["scenarios"][sid]["modes"])
    assert len(got) == len(ref)
    for g, r in zip(got, ref):
        assert g["frequency_hz"] == pytest.approx(r["frequency_hz"], rel=1e-6)
        assert g["damping_ratio"] == pytest.approx(r["damping_ratio"], abs=1e-6)
        assert _family(g["dominant"]) == _family(r["dominant"])
    assert got_real == pytest.approx(ref_real, rel=1e-6)


@pytest.mark.parametrize("sid", sorted(REFERENCE["scenarios"]))
def test_power_balance_and_end_state_are_unchanged(recorded, sid):
    got, ref = recorded["scenarios"][sid], REFERENCE["scenarios"][sid]
    for key in ("work_J", "dissipated_J"):
        assert got["balance"][key] == pytest.approx(ref["balance"][key], rel=BALANCE_REL.get(sid, 1e-4), abs=1.0), key
    assert got["balance"]["power_balance_residual"] < 1e-4
    sc = load_scenario(sid)
    # a run that ends at standstill (its event before t_end) may end one sample earlier or later
    stops = ref["t_final"] < sc.t_end - 1e-9
    assert got["t_final"] == pytest.approx(ref["t_final"], abs=1.0 / sc.sample_rate + 1e-9 if stops else 1e-9)
    end_tol = 5e-3 if stops else 1e-3  # a stop a sample apart: one 5 ms sample of braking at 1 g, 0.05 m/s
    for key, value in ref["final"].items():
        scale = max(END_SCALE[key], float(np.max(np.abs(value))))
        assert np.allclose(got["final"][key], value, rtol=0, atol=end_tol * scale), key
    for key, value in ref["mean"].items():
        scale = max(1.0, float(np.max(np.abs(value))))
        assert np.allclose(got["mean"][key], value, rtol=0, atol=1e-3 * scale), key


@pytest.mark.parametrize("sid", sorted(REFERENCE["scenarios"]))
def test_oscillation_metric_is_unchanged(recorded, sid):
    got, ref = recorded["scenarios"][sid]["metric"], REFERENCE["scenarios"][sid]["metric"]
    _close(got["band_hz"], ref["band_hz"], 1e-6, "band")
    for key in ("max_torque_rms_Nm", "max_torque_p2p_Nm", "max_speed_rms_rad_s"):
        _close(got[key], ref[key], 0.01, key)
    assert len(got["zones"]) == len(ref["zones"])
    for g, r in zip(got["zones"], ref["zones"]):
        assert g["wheel"] == r["wheel"]
        assert g["start_s"] == pytest.approx(r["start_s"], abs=0.02)
        assert g["end_s"] == pytest.approx(r["end_s"], abs=0.02)
        assert g["peak_torque_rms_Nm"] == pytest.approx(r["peak_torque_rms_Nm"], rel=0.01)


def test_section_6_2_claims_are_unchanged(recorded):
    # every pinned claim keeps its verdict and numbers; claims added since (constant-pedal) are not pinned here
    got = {(c["scenario"], c["paper"]): c for c in recorded["claims"]}
    for r in REFERENCE["claims"]:
        g = got[(r["scenario"], r["paper"])]
        assert g["verdict"] == r["verdict"], (r["scenario"], r["paper"])
        _close(g["numbers"], r["numbers"], 0.01, f"{r['scenario']}: {r['paper']}")
