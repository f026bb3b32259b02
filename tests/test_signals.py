"""Recordings, time bases, spectra, detection: against known signals and the real shipped recordings."""

import json

import numpy as np
import pytest

from tractionosc.data import recording_path
from tractionosc.errors import UserInputError
from tractionosc.signals import read_recording
from tractionosc.signals.channelmap import apply_map, load_map
from tractionosc.signals.recording import Channel, split_unit
from tractionosc.signals.spectra import campbell, coherence, dominant_frequency, esd, welch
from tractionosc.signals.timebase import inspect, resample

from .conftest import assert_one_line_error

CAR = recording_path("wheel_speeds.csv")
TRUCK = recording_path("FCBF0606-00000001.MF4")
DBC = recording_path("CSS-Electronics-SAE-J1939-DEMO.dbc")


def test_real_recordings_load():
    car = read_recording(CAR)
    assert car.names == ["FL", "FR", "RL", "RR"] and car.channel("FL").unit == "m/s" and len(car.channel("RR")) == 4974
    truck = read_recording(TRUCK, dbc=DBC)
    assert set(truck.names) == {"EngineSpeed", "WheelBasedVehicleSpeed"}
    assert len(truck.channel("EngineSpeed")) == 577 and truck.channel("EngineSpeed").unit == "rpm"
    raw = read_recording(TRUCK)  # without a DBC: the raw frame fields
    assert "CAN_DataFrame.ID" in raw.names


def test_car_timebase_reported_and_resampled():
    ch = read_recording(CAR).channel("FL")
    rep = inspect(ch)
    assert rep.median_step == pytest.approx(0.011211, rel=1e-3)
    assert rep.min_step == pytest.approx(0.000176, rel=1e-2) and rep.max_step == pytest.approx(0.026462, rel=1e-3)
    assert rep.jitter > 0.3 and rep.duplicates == rep.backward == rep.gaps == rep.nans == 0
    t, x, fs = resample(ch)
    assert fs == pytest.approx(1 / rep.median_step) and np.allclose(np.diff(t), 1 / fs)
    # linear resampling: every grid value lies between the two original samples around it
    idx = np.searchsorted(ch.time, t[1:-1])
    lo = np.minimum(ch.values[idx - 1], ch.values[idx])
    hi = np.maximum(ch.values[idx - 1], ch.values[idx])
    assert np.all((x[1:-1] >= lo - 1e-12) & (x[1:-1] <= hi + 1e-12))


def test_resampling_methods_are_exact_on_their_own_terms():
    t = np.array([0.0, 0.1, 0.25, 0.3, 0.4])
    ch = Channel("c", t, 2 * t + 1)
    grid, y, fs = resample(ch, fs=20.0)
    assert y == pytest.approx(2 * grid + 1)  # linear data, linear interpolation: exact
    grid, y, _ = resample(ch, fs=20.0, method="hold")
    assert y[3] == pytest.approx(2 * 0.1 + 1)  # at 0.15 s the last sample is the one at 0.1 s


@pytest.mark.parametrize("time, values, kwargs, needle", [
    ([0, 1, 1, 2, 3], [1, 2, 3, 4, 5], {}, "duplicate"),
    ([0, 2, 1, 3, 4], [1, 2, 3, 4, 5], {}, "backwards"),
    ([0, 0.1, 0.2, 5.0, 5.1], [1, 2, 3, 4, 5], {}, "gap of"),
    ([0, 0.1, 0.2, 0.3, 0.4], [1, np.nan, 3, 4, 5], {}, "NaN"),
    ([0, 0.1, 0.2, 0.3, 0.4], [1, 2, 3, 4, 5], {"method": "cubic"}, "resampling method"),
])
def test_timebase_problems_refused_not_papered_over(time, values, kwargs, needle):
    with pytest.raises(UserInputError, match=needle):
        resample(Channel("c", np.array(time, float), np.array(values, float), source="f.csv"), **kwargs)


def test_timebase_policies_when_chosen():
    ch = Channel("c", np.array([0, 0.1, 0.1, 0.2, 0.3]), np.array([1.0, 2.0, 4.0, 5.0, 6.0]))
    _, y, _ = resample(ch, fs=10.0, duplicates="mean")
    assert y[1] == pytest.approx(3.0)
    ch = Channel("c", np.array([0, 0.2, 0.1, 0.3, 0.4]), np.array([0.0, 2.0, 1.0, 3.0, 4.0]))
    _, y, _ = resample(ch, fs=10.0, disorder="sort")
    assert y == pytest.approx([0, 1, 2, 3, 4])
    ch = Channel("c", np.array([0, 0.1, 0.2, 0.3, 0.4]), np.array([0.0, np.nan, 2.0, 3.0, 4.0]))
    _, y, _ = resample(ch, fs=10.0, nans="interpolate")
    assert y[1] == pytest.approx(1.0)


def test_welch_parameters_and_parseval():
    fs = 100.0
    t = np.arange(0, 100, 1 / fs)
    x = 2.0 * np.sin(2 * np.pi * 6.5 * t) + np.random.default_rng(2).normal(0, 0.5, t.size)
    p = welch(x, fs, df=0.25)
    assert p.df == pytest.approx(fs / p.nperseg) and p.nperseg == 512 and p.averages == 2 * len(x) // 512 - 1
    assert p.window == "hann" and p.overlap == 0.5
    assert np.trapezoid(p.p, p.f) == pytest.approx(np.var(x), rel=0.05)  # Parseval: PSD integrates to variance
    peak = dominant_frequency(x, fs, (3, 12), psd=p)
    assert abs(peak.frequency - 6.5) < 3 * peak.uncertainty and peak.uncertainty < 0.05


def test_dominant_frequency_uncertainty_is_honest():
    fs = 200.0
    misses = 0
    for seed in range(20):
        rng = np.random.default_rng(seed)
        t = np.arange(0, 30, 1 / fs)
        f0 = 6.3 + 0.4 * rng.random()
        x = np.sin(2 * np.pi * f0 * t) + rng.normal(0, 1.0, t.size)
        peak = dominant_frequency(x, fs, (3, 12))
        misses += abs(peak.frequency - f0) > 3 * peak.uncertainty
    assert misses <= 2  # a 3-sigma interval holds ~99 % of the time


def test_esd_energy_and_coherence():
    fs = 100.0
    t = np.arange(0, 10, 1 / fs)
    burst = np.exp(-t) * np.sin(2 * np.pi * 7 * t)
    f, e = esd(burst, fs)
    assert np.trapezoid(e, f) == pytest.approx(np.sum((burst - burst.mean()) ** 2) / fs, rel=0.02)  # energy
    rng = np.random.default_rng(0)
    drive = rng.normal(size=20000)
    response = np.convolve(drive, np.exp(-np.arange(50) / 10.0), mode="same") + 0.1 * rng.normal(size=20000)
    f, c, nper, k = coherence(drive, response, fs)
    assert np.median(c[(f > 1) & (f < 10)]) > 0.8
    f, c, _, _ = coherence(drive, rng.normal(size=20000), fs)
    assert np.median(c) < 0.05


def test_campbell_tells_a_fixed_mode_from_an_order():
    fs = 200.0
    t = np.arange(0, 60, 1 / fs)
    speed = 5 + 0.25 * t  # 5 → 20 (units of speed)
    mode = np.sin(2 * np.pi * 6.5 * t)
    order = np.sin(2 * np.pi * np.cumsum(0.5 * speed) / fs)  # frequency 0.5 × speed
    assert campbell(mode, speed, fs, (2, 15)).kind == "fixed mode"
    res = campbell(order, speed, fs, (1, 15))
    assert res.kind == "speed order" and res.slope == pytest.approx(0.5, rel=0.1)


def test_channel_map(tmp_path):
    path = tmp_path / "map.toml"
    path.write_text('[wheel_speed.RL]\nchannel = "RL"\n[wheel_speed.RR]\nchannel = "RR"\nunit = "km/h"\nscale = 3.6\n')
    rec = apply_map(read_recording(CAR), load_map(path))
    assert rec.names == ["wheel_speed.RL", "wheel_speed.RR"]
    raw = read_recording(CAR)
    assert rec.channel("wheel_speed.RR").values == pytest.approx(raw.channel("RR").values)  # 3.6 × value km/h = m/s
    assert rec.channel("wheel_speed.RL").unit == "m/s"
    bad = tmp_path / "bad.toml"
    for text, needle in [('[torque.RL]\nchannel = "RL"\n', "unknown role"), ('[wheel_speed.XX]\nchannel = "RL"\n', "wheel"),
                         ('[wheel_speed.RL]\nchan = "RL"\n', "unknown key"), ('[wheel_speed.RL]\nchannel = "RL"\nunit = "kg"\n', "unit")]:
        bad.write_text(text)
        with pytest.raises(UserInputError, match=needle):
            apply_map(read_recording(CAR), load_map(bad))


def test_parquet_and_csv_chunks_agree(tmp_path):
    pytest.importorskip("pyarrow")
    import pandas as pd

    rec = read_recording(CAR, chunk_rows=500)
    assert len(rec.channel("FL")) == 4974
    frame = pd.read_csv(CAR)
    frame.to_parquet(tmp_path / "w.parquet", row_group_size=1000)
    pq = read_recording(tmp_path / "w.parquet")
    assert pq.channel("RR").values == pytest.approx(rec.channel("RR").values)


BAD_FILES = {
    "empty.csv": b"",
    "binary.csv": bytes(range(256)) * 10,
    "notime.csv": b"a,b\n1,2\n3,4\n",
    "text.csv": b"time,a\n0,x\n1,y\n",
    "foreign.mf4": b"this is not an MDF file at all" * 10,
    "truncated.mf4": None,
    "foreign.parquet": b"PAR1 not really",
    "nodbc.blf": b"\x00" * 100,
}


@pytest.mark.parametrize("name", sorted(BAD_FILES))
def test_bad_files_one_line_exit_2(cli, tmp_path, name):
    path = tmp_path / name
    data = BAD_FILES[name]
    path.write_bytes(TRUCK.read_bytes()[:5000] if data is None else data)
    result = cli("psd", path)
    assert_one_line_error(result)
    assert not list(tmp_path.glob("*.png"))


def test_cli_errors(cli, tmp_path):
    assert_one_line_error(cli("psd", CAR, "--channel", "nope"))
    assert_one_line_error(cli("psd", TRUCK, "--dbc", DBC, "--max-gap", "200"))  # constant signals
    assert_one_line_error(cli("psd", TRUCK, "--dbc", tmp_path / "none.dbc"))
    wrong = tmp_path / "wrong.dbc"
    wrong.write_text('VERSION ""\n\nBU_:\n\nBO_ 1 X: 8 Vector__XXX\n SG_ S : 0|8@1+ (1,0) [0|255] "" Vector__XXX\n')
    assert_one_line_error(cli("psd", TRUCK, "--dbc", wrong))  # decodes nothing
    assert_one_line_error(cli("detect", CAR, "--band", "10", "60"))
    assert_one_line_error(cli("psd", CAR, "--band", "5", "1"))


def test_cli_psd_detect_json(cli, tmp_path):
    result = cli("psd", CAR, "--channel", "RL", "--band", "1", "20", "--json", "--plot", tmp_path / "p.png")
    assert result.code == 0, result.err
    row = json.loads(result.out)[0]
    assert {"channel", "fs", "df", "window", "averages", "peak_hz", "peak_hz_uncertainty"} <= set(row)
    assert (tmp_path / "p.png").exists()
    out = json.loads(cli("detect", CAR, "--json").out)
    assert out["zones"] == []  # the car has road events (impulse pairs), no auto-oscillation
    assert [r["nature"] for r in out["records"]] == ["transient"] * 4  # bursts: envelope contrast far above 1


def test_cli_compare(cli, tmp_path):
    from tractionosc.laws import make_law
    from tractionosc.models import belt_oscillator
    from tractionosc.simulate import RunSettings, simulate, write_netcdf

    law = make_law("stribeck-poly", {"k": 3.0, "V21": 1.0, "V22": 2.0})
    model = belt_oscillator(law, mass=1.0, stiffness=1.0, belt_speed=1.5)
    ds = simulate(model, {"x": float(law(1.5)) + 0.5}, RunSettings(t_end=200.0, sample_rate=20.0))
    nc = write_netcdf(ds, tmp_path / "sim.nc")
    csv = tmp_path / "rec.csv"
    rows = ["time[s],v[m/s]"] + [f"{t:.4f},{v:.6f}" for t, v in zip(ds.time.values, ds.v.values)]
    csv.write_text("\n".join(rows))
    result = cli("compare", csv, nc, "--pair", "v=v", "--band", "0.05", "0.5", "--df", "0.01", "--json")
    assert result.code == 0, result.err
    out = json.loads(result.out)[0]
    assert out["peak_difference_hz"] == pytest.approx(0.0, abs=1e-9) and out["spectral_similarity"] == pytest.approx(1.0)
    assert_one_line_error(cli("compare", csv, nc, "--pair", "v=nothing"))
    assert_one_line_error(cli("compare", csv, tmp_path / "missing.nc", "--pair", "v=v"))


def test_split_unit():
    assert split_unit("torque[N*m]") == ("torque", "N*m") and split_unit("time [s]") == ("time", "s")
    assert split_unit("plain") == ("plain", "")


@pytest.mark.parametrize("suffix", [".asc", ".blf"])
def test_can_log_round_trip(tmp_path, suffix):
    """A CAN log written by python-can from frames encoded with the shipped DBC decodes back exactly."""
    can = pytest.importorskip("can")
    cantools = pytest.importorskip("cantools")
    db = cantools.database.load_file(str(DBC))
    eec1 = db.get_message_by_name("EEC1")
    path = tmp_path / f"log{suffix}"
    writer = can.Logger(str(path))
    speeds = [800.0 + 10 * k for k in range(50)]
    for k, rpm in enumerate(speeds):
        data = eec1.encode({s.name: (rpm if s.name == "EngineSpeed" else 0) for s in eec1.signals})
        writer.on_message_received(can.Message(timestamp=1000.0 + 0.1 * k, arbitration_id=eec1.frame_id & 0x1FFFFFFF,
                                               is_extended_id=True, data=data))
    writer.stop()
    rec = read_recording(path, dbc=DBC, channels=["EngineSpeed"])
    ch = rec.channel("EngineSpeed")
    assert ch.values == pytest.approx(speeds) and ch.unit == "rpm"
    assert np.diff(ch.time) == pytest.approx(0.1)
    with pytest.raises(UserInputError, match="needs a DBC"):
        read_recording(path)
