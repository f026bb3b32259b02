"""Onset detection on signals shaped like real logs: kN·m means, jittered time stamps, noise, units as
loggers write them, oscillation from the first sample, slow growth, bumps, the shipped car recording,
and simulation results read as recordings."""

import json
import math
from dataclasses import replace
import subprocess
import sys

import numpy as np
import pytest
from scipy import signal

from tractionosc.data import recording_path
from tractionosc.errors import UserInputError
from tractionosc.signals.detect import (DetectorSettings, StreamingDetector, band_filter, detect, minimum_bias,
                                        spectral_floor)
from tractionosc.signals.evaluation import car_recording_false_zones, evaluation_table, realistic_cases
from tractionosc.signals.synthetic import SyntheticLog
from tractionosc.signals.timebase import resample

from .conftest import assert_one_line_error

CAR = recording_path("wheel_speeds.csv")
TRUCK = recording_path("FCBF0606-00000001.MF4")
DBC = recording_path("CSS-Electronics-SAE-J1939-DEMO.dbc")


def _noise_ms(sos, fs, sigma):
    """Mean square of white noise of σ through the band-pass: σ² · 2 ∫|H|² df / fs."""
    f, h = signal.sosfreqz(sos, worN=16384, fs=fs)
    return sigma**2 * 2 * np.trapezoid(np.abs(h) ** 2, f) / fs


# ---- the reported failures, as reported ----------------------------------------------------------
def test_the_reported_logs_now_give_their_zones():
    """Mean 2 kN·m, noise 40 N·m, jittered 450 Hz: 300 N·m at 6.5 Hz for the last 18 s of 30 s, and a
    growth from 2 N·m to 400 N·m: no zone before, at any threshold."""
    for log in (SyntheticLog(onset=12.0, duration=30.0, seed=1),
                SyntheticLog(kind="growing", onset=5.0, tau=1.0, amplitude=400.0, duration=20.0, seed=2)):
        t, x, fs = resample(log.recording().channel("torque"))
        zones = detect(x, fs, t0=t[0])
        assert len(zones) == 1
        assert zones[0].mean == pytest.approx(2000.0, abs=10.0)
        assert zones[0].frequency_hz == pytest.approx(6.5, abs=0.1)


def test_the_filter_starts_in_steady_state_so_a_mean_changes_nothing():
    rng = np.random.default_rng(0)
    fs = 450.0
    x = rng.normal(0, 40, 20_000) + 300 * np.sin(2 * np.pi * 6.5 * np.arange(20_000) / fs) * (np.arange(20_000) > 9000)
    with_mean = detect(x + 2000.0, fs, floor=1.0)
    without = detect(x, fs, floor=1.0)
    assert len(with_mean) == len(without) == 1
    assert with_mean[0].start == without[0].start and with_mean[0].confirmed_at == without[0].confirmed_at
    assert with_mean[0].amplitude == pytest.approx(without[0].amplitude, rel=1e-9)
    assert with_mean[0].mean - without[0].mean == pytest.approx(2000.0, rel=1e-9)
    # the learnt floor of an offset: the same as without it (no start-up ringing enters it)
    a, b = StreamingDetector(fs), StreamingDetector(fs)
    a.process(x[:8000] + 2500.0)
    b.process(x[:8000])
    assert a.floor == pytest.approx(b.floor, rel=1e-6)


# ---- the floor: known statistics -----------------------------------------------------------------
@pytest.mark.parametrize("band,fs", [((3.0, 12.0), 450.0), ((3.0, 12.0), 100.0), ((1.0, 4.0), 200.0),
                                     ((8.0, 20.0), 1000.0)])
def test_learnt_floor_is_the_noise_mean_square(band, fs):
    """Minimum statistics with the χ² bias factor: the floor of white noise is its band mean square
    (on average: one floor, a minimum of 12–33 blocks, scatters by ±20–40 % in mean square)."""
    settings = DetectorSettings(band=band)
    ratios = []
    for seed in range(40):
        x = 2000.0 + np.random.default_rng(seed).normal(0, 3.0, int(4 * settings.baseline_seconds * fs))
        det = StreamingDetector(fs, settings)
        det.process(x)
        ratios.append(det.state[1] / _noise_ms(band_filter(band, fs), fs, 3.0))
    assert np.mean(ratios) == pytest.approx(1.0, abs=0.08)
    assert 0.4 < min(ratios) and max(ratios) < 2.0  # mean squares: ±25 % or so in amplitude


def test_minimum_bias_against_monte_carlo():
    rng = np.random.default_rng(1)
    dof, count = 10.0, 30
    samples = rng.chisquare(dof, size=(20_000, count)) / dof
    assert minimum_bias(dof, count)[count] == pytest.approx(1 / samples.min(axis=1).mean(), rel=0.02)
    assert minimum_bias(dof, 1)[1] == 1.0


def test_spectral_floor_ignores_a_line_and_follows_coloured_noise():
    fs, n = 450.0, 9000
    settings = DetectorSettings()
    rng = np.random.default_rng(2)
    noise = rng.normal(0, 40, n)
    truth = _noise_ms(band_filter(settings.band, fs), fs, 40.0)
    line = 300 * np.sin(2 * np.pi * 6.5 * np.arange(n) / fs)
    assert spectral_floor(noise + 2000, fs, settings) == pytest.approx(truth, rel=0.25)
    assert spectral_floor(noise + line + 2000, fs, settings) == pytest.approx(truth, rel=0.25)  # 700× the noise
    red = signal.lfilter([1.0], [1.0, -0.97], noise)  # AR(1): a red spectrum, steep across the band
    v = signal.sosfilt(band_filter(settings.band, fs), red)[2000:]
    assert spectral_floor(red, fs, settings) == pytest.approx(np.mean(v**2), rel=0.3)
    # a narrow band over a short baseline cannot be resolved: no seed, the floor is learnt
    assert spectral_floor(noise, 50.0, DetectorSettings(band=(0.1, 0.3), baseline=20.0)) is None


# ---- the evaluation: every realistic case meets its target ----------------------------------------
@pytest.fixture(scope="module")
def table():
    return {r.case: r for r in evaluation_table()}


def test_every_realistic_case_is_in_the_table(table):
    assert set(table) == set(realistic_cases())
    kinds = {r.kind for r in table.values()}
    assert kinds == {"step", "from_start", "growing", "bumps", "none"}


def test_step_onsets_within_two_periods_confirmed_within_a_second(table):
    for r in table.values():
        if r.kind == "step":
            assert r.detected, r.case
            assert 0 <= r.start_latency_periods <= 2.0, r
            assert r.confirmation_delay_s <= 1.0, r
            assert r.false_zones == 0, r


def test_oscillation_from_the_first_sample_starts_the_zone_at_the_start(table):
    for r in table.values():
        if r.kind == "from_start":
            assert r.detected and r.start <= 0.5, r
            assert r.confirmation_delay_s <= 1.0 and r.false_zones == 0, r


def test_growing_onsets_start_when_they_leave_the_noise(table):
    """The detector's own latency after the growth reaches its levels; the growth time itself is physics."""
    for r in table.values():
        if r.kind == "growing":
            assert r.detected, r
            assert abs(r.detector_start_latency_periods) <= 2.0, r
            assert r.detector_confirmation_delay_s <= 1.0, r
            assert r.false_zones == 0, r


def test_no_false_zone_on_bumps_or_noise(table):
    for r in table.values():
        if r.kind in ("bumps", "none"):
            assert r.false_zones == 0, r


def test_no_false_zone_on_the_real_car_recording():
    """Its road events (impulse pairs, front then rear axle, up to 20× the quiet floor) are not zones."""
    assert car_recording_false_zones() == {"FL": 0, "FR": 0, "RL": 0, "RR": 0}


def test_resolution_of_the_decay_test():
    """A transient decaying by more than 15 % per T is never a zone; one that hardly decays (ζ = 0.002:
    800 N·m halves in 7 s) is one oscillation from the first bump on, the next bumps riding on it."""
    for zeta in (0.02, 0.002):
        log = SyntheticLog(kind="bumps", zeta=zeta, frequency=8.0, amplitude=800.0, seed=5)
        t, x, fs = resample(log.recording().channel("torque"))
        zones = detect(x, fs, t0=t[0])
        if zeta == 0.02:
            assert zones == []
        else:
            assert len(zones) == 1 and zones[0].start == pytest.approx(log.bumps[0], abs=0.05)


# ---- streaming = offline --------------------------------------------------------------------------
def test_streaming_equals_offline_however_chunked():
    log = SyntheticLog(onset=12.0, duration=30.0, seed=7)
    t, x, fs = resample(log.recording().channel("torque"))
    x = np.where((t > 22.0), x - log.envelope(t) * np.sin(2 * np.pi * 6.5 * t + 0.7), x)  # it ends at 22 s
    offline = detect(x, fs, t0=t[0])
    floor = spectral_floor(x, fs)
    chunked = StreamingDetector(fs, floor=floor, t0=t[0])
    for i in range(0, x.size, 37):
        chunked.process(x[i:i + 37])
    chunked.finish()
    single = StreamingDetector(fs, floor=floor, t0=t[0])
    for v in x[:3000]:
        single.update(v)
    single.process(x[3000:])
    single.finish()
    # the same zones; offline adds the nature, which needs the samples a streaming detector does not keep
    bare = [replace(z, nature=None, nature_evidence=None) for z in offline]
    assert chunked.zones == bare == single.zones and len(offline) == 1 and offline[0].nature == "self-excited"
    # the end lags by the envelope's fall to the start level: τ_env ln((300/(2.5 × 13))²) ≈ 0.75 s
    assert 22.0 <= offline[0].end <= 22.9
    assert offline[0].mean == pytest.approx(2000.0, abs=5.0)
    assert chunked.state.size == 26 and chunked.ring.size == chunked.n_period  # constant memory


def test_in_zone_says_what_a_controller_acts_on():
    log = SyntheticLog(onset=5.0, duration=12.0, seed=8)
    t, x, fs = resample(log.recording().channel("torque"))
    det = StreamingDetector(fs, floor=spectral_floor(x[: int(4 * fs)], fs))
    flags = []
    for i in range(0, x.size, 45):
        det.process(x[i:i + 45])
        flags.append((t[min(i + 44, t.size - 1)], det.in_zone))
    first = next(tt for tt, f in flags if f)
    assert 5.0 < first < 6.0


def test_refuses_constant_short_and_bad_settings():
    with pytest.raises(UserInputError, match="constant"):
        detect(np.ones(1000), 100.0)
    with pytest.raises(UserInputError, match="band"):
        detect(np.random.default_rng(0).normal(size=1000), 100.0, settings=DetectorSettings(band=(10, 60)))
    with pytest.raises(UserInputError, match="periods"):
        detect(np.random.default_rng(0).normal(size=50), 100.0)
    with pytest.raises(UserInputError, match="threshold"):
        DetectorSettings(threshold=None).check(100.0)
    with pytest.raises(UserInputError, match="min-amplitude"):
        DetectorSettings(min_amplitude=-1.0).check(100.0)


# ---- absolute levels ------------------------------------------------------------------------------
def test_min_amplitude_ignores_a_harmless_tone_and_both_criteria_hold():
    fs = 450.0
    small = SyntheticLog(onset=5.0, amplitude=60.0, noise=10.0, duration=20.0, seed=9)
    t, x, fs = resample(small.recording().channel("torque"))
    assert len(detect(x, fs, t0=t[0])) == 1  # relative: 60 N·m is far above a 10 N·m noise
    assert detect(x, fs, t0=t[0], settings=DetectorSettings(min_amplitude=200.0)) == []
    assert detect(x, fs, t0=t[0], settings=DetectorSettings(threshold=None, min_amplitude=200.0)) == []
    big = SyntheticLog(onset=5.0, amplitude=300.0, noise=10.0, duration=20.0, seed=9)
    t, x, fs = resample(big.recording().channel("torque"))
    zones = detect(x, fs, t0=t[0], settings=DetectorSettings(min_amplitude=200.0))
    assert len(zones) == 1 and zones[0].amplitude >= 200.0
    # a large absolute level on a noisy signal: the relative one still holds
    noisy = SyntheticLog(onset=5.0, amplitude=300.0, noise=400.0, duration=20.0, seed=9)
    t, x, fs = resample(noisy.recording().channel("torque"))
    assert detect(x, fs, t0=t[0], settings=DetectorSettings(min_amplitude=200.0)) == []


def _log_csv(tmp_path, name="log.csv", unit="Nm", scale=1.0, **kw):
    path = tmp_path / name
    SyntheticLog(**kw).write_csv(path, unit=unit, scale=scale)
    return path


def test_cli_min_amplitude_with_units_as_loggers_write_them(cli, tmp_path):
    path = _log_csv(tmp_path, onset=8.0, duration=20.0, seed=11)
    kn = _log_csv(tmp_path, "kn.csv", unit="kNm", scale=1e-3, onset=8.0, duration=20.0, seed=11)
    for file, level in ((path, "200"), (path, "200 N*m"), (path, "0.2 kN*m"), (kn, "0.2"), (kn, "200 N*m")):
        out = cli("detect", file, "--min-amplitude", level, "--json")
        assert out.code == 0, out.err
        zones = json.loads(out.out)["zones"]
        assert len(zones) == 1, (file, level)
        z = zones[0]
        scale = 1e-3 if file == kn else 1.0
        assert z["mean"] == pytest.approx(2000.0 * scale, rel=0.01)
        assert z["amplitude"] == pytest.approx(300.0 * scale, rel=0.1)
        assert 8.0 <= z["start"] <= 8.35 and z["unit"] in ("Nm", "kNm")
        assert {"start", "end", "frequency_hz", "amplitude", "confirmed_at", "mean", "floor"} <= set(z)
    assert json.loads(cli("detect", path, "--min-amplitude", "400 N*m", "--json").out)["zones"] == []
    text = cli("detect", path, "--min-amplitude", "200 N*m")
    assert "mean 2" in text.out and "Nm" in text.out
    assert_one_line_error(cli("detect", path, "--min-amplitude", "200 kg"))
    assert_one_line_error(cli("detect", path, "--min-amplitude", "-5"))
    assert_one_line_error(cli("detect", path, "--min-amplitude", "9**9**9 N*m"))
    nounit = tmp_path / "nounit.csv"
    nounit.write_text(path.read_text().replace("torque[Nm]", "torque"))
    assert_one_line_error(cli("detect", nounit, "--min-amplitude", "200 N*m"))
    assert cli("detect", nounit, "--min-amplitude", "200").code == 0


def test_cli_detect_from_the_first_sample_and_a_bom(cli, tmp_path):
    path = _log_csv(tmp_path, kind="from_start", onset=27.0, duration=30.0, seed=12)
    path.write_bytes(b"\xef\xbb\xbf" + path.read_bytes())  # Excel writes a UTF-8 byte-order mark
    zones = json.loads(cli("detect", path, "--json").out)["zones"]
    assert len(zones) == 1 and zones[0]["start"] <= 0.5 and 27.0 <= zones[0]["end"] <= 27.9  # lag as above


# ---- simulation results are recordings too --------------------------------------------------------
@pytest.fixture(scope="module")
def belt_run(tmp_path_factory):
    from tractionosc.laws import make_law
    from tractionosc.models import belt_oscillator
    from tractionosc.simulate import RunSettings, simulate, write_netcdf

    law = make_law("stribeck-poly", {"k": 3.0, "V21": 1.0, "V22": 2.0})
    model = belt_oscillator(law, mass=1.0, stiffness=1.0, belt_speed=1.5)
    ds = simulate(model, {"x": float(law(1.5)) + 0.01}, RunSettings(t_end=300.0, sample_rate=20.0))
    return write_netcdf(ds, tmp_path_factory.mktemp("belt") / "belt.nc")


def test_belt_run_as_a_recording(cli, belt_run):
    out = cli("detect", belt_run, "--channel", "v", "--band", "0.05", "0.5", "--json")
    assert out.code == 0, out.err
    zones = json.loads(out.out)["zones"]
    assert len(zones) == 1 and zones[0]["unit"] == "m/s"
    assert zones[0]["frequency_hz"] == pytest.approx(0.14, abs=0.02)
    psd = json.loads(cli("psd", belt_run, "--channel", "x", "--channel", "v", "--json").out)
    assert [r["channel"] for r in psd] == ["x", "v"]
    assert_one_line_error(cli("detect", belt_run, "--channel", "nothing"))


def test_belt_onset_found_near_the_switch():
    from tractionosc.studies.detector_checks import belt_onset

    _, _, zones, t0, period = belt_onset()
    assert len(zones) == 1 and 0 <= zones[0].start - t0 <= 2 * period
    assert zones[0].frequency_hz == pytest.approx(0.14, abs=0.01)


@pytest.fixture(scope="module")
def bus_run(tmp_path_factory):
    from tractionosc.runs.twin_run import run_one
    from tractionosc.simulate import write_netcdf

    run = run_one("turn-regen-ice")
    return run, write_netcdf(run.ds, tmp_path_factory.mktemp("bus") / "bus.nc")


def test_bus_run_as_a_recording_per_wheel_names(cli, bus_run, tmp_path):
    run, path = bus_run
    out = cli("psd", path, "--channel", "wheel_torque.RL", "--channel", "rotor_speed.RR", "--json")
    assert out.code == 0, out.err
    rows = json.loads(out.out)
    assert [r["channel"] for r in rows] == ["wheel_torque.RL", "rotor_speed.RR"]
    assert rows[0]["unit"] == "N*m" and rows[0]["fs"] == pytest.approx(1 / float(np.diff(run.ds.time)[0]))
    detected = cli("detect", path, "--channel", "wheel_torque", "--json")
    assert detected.code == 0 and "wheel_torque.FL is constant" in detected.err  # undriven: a note, no zone
    wheels = {z["channel"] for z in json.loads(detected.out)["zones"]}
    assert wheels == {"wheel_torque.RL", "wheel_torque.RR"}
    for z in json.loads(detected.out)["zones"]:
        assert z["mean"] < -1000.0  # regenerative braking: a negative wheel torque
    # compare: the run against itself, the run read as the recording
    same = json.loads(cli("compare", path, path, "--pair", "wheel_torque.RL=wheel_torque.RL", "--json").out)[0]
    assert same["peak_difference_hz"] == 0.0 and same["spectral_similarity"] == pytest.approx(1.0)
    assert_one_line_error(cli("detect", path, "--channel", "wheel_torque.XX"))


@pytest.mark.parametrize("scenario", ["turn-regen-ice", "tcs-slip", "turn-accel-dry"])
def test_bus_metric_and_detector_agree_on_the_same_run(scenario):
    """The metric's zones (1-s RMS > 300 N·m) and detect --min-amplitude √2·300 N·m in the metric's band:
    the same wheels, each zone found by the other, the same end; the detector starts where the
    oscillation leaves the noise (50 N·m here), so no later than the metric's level is reached."""
    from tractionosc.studies.detector_checks import bus_metric_against_detector, joined

    # tcs-slip with the paper-era traction control, whose 1 Hz limit cycle makes the zone this test is about
    # (the PI slip controller of issue 11 leaves a 1-s burst the metric's 1-s window barely holds)
    overrides = {"traction_control.method": "threshold"} if scenario == "tcs-slip" else None
    pairs = joined(bus_metric_against_detector(scenario, overrides))  # metric zones split by a dip: one
    assert pairs
    for p in pairs:
        assert not math.isnan(p.metric_start) and not math.isnan(p.detector_start), p  # each side finds the other
        assert p.detector_start <= p.metric_start + 0.5, p  # the metric's 1-s window is centred: ±0.5 s
        assert p.detector_confirmed_at <= p.metric_start + 2.5, p
        # tcs-slip's band content comes in bursts at the traction control's 1 Hz limit cycle: the metric's
        # 1-s RMS bridges the gaps, the envelope (one period of memory) ends in the last one that reaches its
        # level (1.5 s early on the twin without the mechanisms of issue 24, 2.0 s with them: two cycles)
        assert abs(p.detector_end - p.metric_end) <= 2.5, p
        assert p.overlap >= 0.5, p


# ---- readers ---------------------------------------------------------------------------------------
def test_readers_are_a_registry(tmp_path):
    from tractionosc.signals import readers
    from tractionosc.signals.recording import Channel, Recording

    assert {".csv", ".parquet", ".mf4", ".mdf", ".blf", ".asc", ".nc"} <= set(readers.READERS)

    @readers.register_reader
    class Tsv(readers.Reader):
        suffixes = (".tsv",)

        def read(self, path, wanted, options):
            data = np.loadtxt(path)
            return Recording(str(path), "tsv", {"a": Channel("a", data[:, 0], data[:, 1], "", str(path))})

    try:
        path = tmp_path / "x.tsv"
        path.write_text("0 1\n1 2\n2 3\n")
        assert readers.read_recording(path).channel("a").values.tolist() == [1, 2, 3]
    finally:
        readers.READERS.pop(".tsv")


def test_undecodable_can_frames_are_said(cli, tmp_path):
    can = pytest.importorskip("can")
    cantools = pytest.importorskip("cantools")
    db = cantools.database.load_file(str(DBC))
    eec1 = db.get_message_by_name("EEC1")
    path = tmp_path / "log.asc"
    writer = can.Logger(str(path))
    for k in range(300):
        if k % 50 == 7:
            data = b"\x01"  # a short payload that its message cannot decode
        else:
            data = eec1.encode({s.name: (1000.0 + 200 * math.sin(2 * math.pi * 6.5 * k / 100) if s.name == "EngineSpeed"
                                         else 0) for s in eec1.signals})
        writer.on_message_received(can.Message(timestamp=0.01 * k, arbitration_id=eec1.frame_id & 0x1FFFFFFF,
                                               is_extended_id=True, data=data))
    writer.on_message_received(can.Message(timestamp=3.0, arbitration_id=0x123, is_extended_id=False, data=b"\0"))
    writer.stop()
    out = cli("psd", path, "--dbc", DBC, "--channel", "EngineSpeed", "--max-gap", "1")
    assert out.code == 0, out.err
    assert "6 frame(s) of EEC1" in out.err and "1 frame(s) with IDs the DBC does not describe" in out.err
    assert all(line.startswith("tractionosc: note: ") for line in out.err.splitlines())


@pytest.mark.parametrize("dbc", [False, True])
def test_truncated_mdf_prints_one_line_and_nothing_else(tmp_path, dbc):
    """asammdf prints tracebacks to stdout and its half-built object raises in __del__ at exit:
    only a separate process shows both."""
    pytest.importorskip("asammdf")
    path = tmp_path / "cut.mf4"
    for size in (5000, 20000):
        path.write_bytes(TRUCK.read_bytes()[:size])
        args = [sys.executable, "-m", "tractionosc", "psd", str(path)] + (["--dbc", str(DBC)] if dbc else [])
        proc = subprocess.run(args, capture_output=True, text=True, timeout=120)
        assert proc.returncode == 2, proc
        assert proc.stdout == ""
        lines = proc.stderr.splitlines()
        assert len(lines) == 1 and lines[0].startswith("tractionosc: error: ") and str(path) in lines[0], proc.stderr
