"""The nature of an oscillation from the signal alone (issue 24, item 3): the statistic against its closed
forms (Rice, Rayleigh, the logarithmic decrement of a ring), verdicts on logs shaped like real ones (kN·m
means, jittered stamps, noise, a logger's units), zones and records through the API and the CLI, and a
self-excited system simulated by the engine."""

import json
import math

import numpy as np
import pytest

from tractionosc.errors import UserInputError
from tractionosc.signals.detect import DetectorSettings, StreamingDetector, detect
from tractionosc.signals.nature import (CONTRAST_LIMIT, classify, classify_envelope, classify_record,
                                        decaying_episodes)
from tractionosc.signals.nature_evaluation import error_rates
from tractionosc.signals.synthetic import SyntheticLog
from tractionosc.signals.timebase import resample

from .conftest import assert_one_line_error


def _uniform(log: SyntheticLog):
    t, x, fs = resample(log.recording().channel("torque"))
    return t, x, fs


@pytest.mark.parametrize("k", [1.0, 3.0, 10.0, 30.0])
def test_contrast_of_a_sinusoid_in_noise_is_the_rice_formula(k):
    """|A₀ + n|, n complex Gaussian of mean square 2σ²: S = (1 + 2K)/(1 + K)² with K = A₀²/(2σ²)."""
    rng = np.random.default_rng(int(k))
    sigma = 1.0
    a0 = math.sqrt(2.0 * k) * sigma
    n = 400_000
    a = np.abs(a0 + sigma * (rng.standard_normal(n) + 1j * rng.standard_normal(n)))
    got = classify_envelope(a, 1000.0, 7.0).evidence["contrast"]
    assert got == pytest.approx((1 + 2 * k) / (1 + k) ** 2, rel=0.03)


def test_contrast_of_a_gaussian_narrow_band_process_is_one():
    log = SyntheticLog(kind="forced", onset=0.0, zeta=0.1, duration=600.0, fs=500.0, jitter=0.0, noise=1e-6, seed=3)
    _, x, fs = _uniform(log)
    verdict = classify_record(x, fs)
    assert verdict.nature == "forced"
    assert verdict.evidence["contrast"] == pytest.approx(1.0, abs=0.08)
    assert verdict.evidence["frequency_hz"] == pytest.approx(6.5, abs=0.3)


@pytest.mark.parametrize("zeta", [0.005, 0.02, 0.05])
def test_a_ring_is_transient_with_its_logarithmic_decrement(zeta):
    """A·e^{−ζωt} sin ω_d t: log A falls by 2πζ/√(1 − ζ²) per period of ω_d (ζω/f over the
    natural frequency's period, which the decrement is measured in)."""
    fs, f = 1000.0, 7.0
    t = np.arange(int(min(6.0, 3.0 / (zeta * 2 * math.pi * f)) * fs)) / fs
    x = 2000.0 + 400.0 * np.exp(-zeta * 2 * math.pi * f * t) * np.sin(2 * math.pi * f * math.sqrt(1 - zeta**2) * t)
    verdict = classify(x, fs, f)
    assert verdict.nature == "transient"
    assert verdict.evidence["decrement"] == pytest.approx(2 * math.pi * zeta, rel=0.05)


def test_rings_are_found_by_their_time_asymmetry():
    fs, f, zeta = 500.0, 8.0, 0.03
    t = np.arange(int(30 * fs)) / fs
    x = np.zeros_like(t)
    for tb in (2.0, 9.0, 17.0, 24.0):
        s = np.clip(t - tb, 0.0, None)
        x += np.where(t >= tb, 500.0 * np.exp(-zeta * 2 * math.pi * f * s) * np.sin(2 * math.pi * f * s), 0.0)
    x += 30.0 * np.random.default_rng(1).standard_normal(t.size)
    from tractionosc.signals.nature import envelope

    episodes = decaying_episodes(envelope(x, fs, f, causal=True), fs, f)
    assert sorted(round(e["peak_s"]) for e in episodes) == [2, 9, 17, 24]
    assert all(e["rise_s"] < 0.5 * e["fall_to_half_s"] for e in episodes)
    assert classify_record(x, fs).nature == "transient"


@pytest.mark.parametrize("log", [
    SyntheticLog(kind="from_start", onset=20.0, duration=20.0, mean=2500.0, noise=60.0, amplitude=180.0, seed=1),
    SyntheticLog(kind="step", onset=8.0, duration=25.0, mean=1200.0, noise=60.0, amplitude=250.0, fs=220.0, seed=2),
    SyntheticLog(kind="growing", onset=1.0, tau=1.5, duration=20.0, amplitude=500.0, seed=3),
], ids=["from-first-sample", "step", "growing"])
def test_limit_cycles_on_a_kNm_mean_are_self_excited(log):
    t, x, fs = _uniform(log)
    assert classify_record(x, fs).nature == "self-excited"
    zones = detect(x, fs, t0=float(t[0]))
    assert zones and all(z.nature == "self-excited" for z in zones)
    assert all(z.nature_evidence["contrast"] < CONTRAST_LIMIT for z in zones if z.nature_evidence["trend_r"] < 0.8)


@pytest.mark.parametrize("zeta,onset", [(0.05, 0.0), (0.15, 10.0), (0.03, 0.0)])
def test_forced_narrow_band_responses_are_forced(zeta, onset):
    log = SyntheticLog(kind="forced", zeta=zeta, onset=onset, duration=40.0, mean=3000.0, noise=50.0,
                       amplitude=400.0, seed=int(100 * zeta))
    t, x, fs = _uniform(log)
    assert classify_record(x, fs).nature == "forced"
    assert all(z.nature == "forced" for z in detect(x, fs, t0=float(t[0])))


def test_the_verdict_does_not_depend_on_unit_mean_or_gain():
    log = SyntheticLog(kind="forced", onset=0.0, zeta=0.08, duration=20.0, seed=5)
    _, x, fs = _uniform(log)
    a, b = classify_record(x, fs), classify_record(1e-3 * (x - 2000.0) + 7.0, fs)
    assert a.nature == b.nature
    assert a.evidence["contrast"] == pytest.approx(b.evidence["contrast"], rel=1e-6)


def test_error_rates_on_drawn_cases():
    """A few cases of every kind through the whole evaluation (the benchmark draws 100 a nature)."""
    rows = error_rates(6, seed=0)
    for row in rows:
        if row["cases"]:
            assert row["right"] >= 0.8, row
    forced = next(r for r in rows if r["judged"] == "record" and r["truth"] == "forced")
    assert forced["self-excited"] == 0.0


def test_a_streaming_detector_leaves_the_nature_open():
    log = SyntheticLog(onset=5.0, duration=15.0, seed=4)
    _, x, fs = _uniform(log)
    det = StreamingDetector(fs)
    det.process(x)
    zones = det.zones + det.finish()
    assert zones and all(z.nature is None for z in zones)


def test_cli_detect_gives_the_nature_of_zones_and_records(cli, tmp_path):
    step, forced = tmp_path / "step.csv", tmp_path / "forced.csv"
    SyntheticLog(onset=10.0, duration=25.0, seed=6).write_csv(step, unit="kNm", scale=1e-3)
    SyntheticLog(kind="forced", onset=0.0, zeta=0.07, duration=25.0, seed=7).write_csv(forced)
    out = json.loads(cli("detect", step, "--json").out)
    assert [z["nature"] for z in out["zones"]] == ["self-excited"]
    assert {"contrast", "decrement", "rings", "correlation_times"} <= set(out["zones"][0]["nature_evidence"])
    assert out["records"][0]["nature"] == "self-excited"
    out = json.loads(cli("detect", forced, "--json").out)
    assert out["zones"] == [] and out["records"][0]["nature"] == "forced"
    text = cli("detect", forced).out
    assert "whole record: forced" in text


def test_stick_slip_of_the_belt_oscillator_is_self_excited():
    """The engine's belt oscillator on a falling friction branch: a relaxation limit cycle, nothing random."""
    from tractionosc.laws import make_law
    from tractionosc.models import belt_oscillator
    from tractionosc.simulate import RunSettings, simulate

    law = make_law("stribeck-poly", {"k": 3.0, "V21": 1.0, "V22": 2.0})
    model = belt_oscillator(law, mass=1.0, stiffness=1.0, belt_speed=1.5)
    ds = simulate(model, {"x": float(law(1.5)) + 0.01}, RunSettings(t_end=300.0, sample_rate=20.0))
    v = ds["v"].values
    zones = detect(v, 20.0, settings=DetectorSettings(band=(0.05, 0.5)))
    assert zones and all(z.nature == "self-excited" for z in zones)


def test_bad_input_is_one_clear_error():
    x = np.sin(np.arange(1000) / 10.0)
    for call in (lambda: classify(x, 100.0, 80.0), lambda: classify(x, 100.0, 5.0, start=500, end=400),
                 lambda: classify_record(x, 100.0, (20.0, 60.0)), lambda: classify_record(x[:5], 100.0)):
        with pytest.raises(UserInputError):
            call()


def test_the_twin_verdict_follows_its_evidence():
    from tractionosc.studies.zone_nature import verdict

    assert verdict("forced", -0.01, 0.0) == "self-excited"  # an undamped mode at the zone
    assert verdict("self-excited", 0.15, 0.8, periods=40) == "self-excited"  # a limit cycle that needs no road
    assert verdict("self-excited", 0.15, 0.8, periods=5) == "transient"  # no longer than a ring of ζ 0.15
    assert verdict("forced", 0.09, 1.0, periods=4) == "transient"  # the manoeuvre's own step rings the drive line
    assert verdict("self-excited", 0.15, 0.05) == "forced"  # gone with the road's excitation
    assert verdict("transient", 0.15, 0.05) == "transient"
    assert verdict("forced", None, 0.3) == "forced"


def test_the_dry_turn_oscillates_because_of_the_road(cli):
    """The paper's dry turn in the twin: its inner-wheel zone is a forced response — damped drive line,
    nearly nothing left on a flat road (issue 24: the finding that started it)."""
    out = cli("nature", "turn-accel-dry", "--json")
    assert out.code == 0, out.err
    rows = json.loads(out.out)
    assert rows and all(r["nature"] == "forced" for r in rows)
    for r in rows:
        e = r["nature_evidence"]
        assert e["closed_loop_damping"] > 0.05 and e["smooth_road_ratio"] < 0.2
    assert_one_line_error(cli("nature", "no-such-scenario"))
