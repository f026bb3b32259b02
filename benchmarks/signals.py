"""Signals benchmark: streaming detector throughput and the detection figures of docs/validation.md.

Throughput: the streaming kernel over 10 million samples of noise at 1 kHz (after a warm-up chunk),
fed in chunks of 100,000 and, for the control-loop form, 100,000 single samples through
``StreamingDetector.update``; the baseline is the same band-pass alone through
``scipy.signal.sosfilt`` (C code) on the same data. Medians of 5. Then the onset evaluation
(synthetic onsets, decaying transients, the real car recording). The last line prints the ratio to
the 10 M samples/s target.

Run: ``python benchmarks/signals.py``
"""

from __future__ import annotations

import statistics
import time

import numpy as np
from scipy import signal

from tractionosc.data import recording_path
from tractionosc.signals import read_recording
from tractionosc.signals.detect import StreamingDetector, detect
from tractionosc.signals.evaluation import false_zones_in_transients, simulated_onset, synthetic_onset
from tractionosc.signals.timebase import resample

TARGET = 10e6


def main() -> None:
    fs = 1000.0
    x = np.random.default_rng(0).normal(size=10_000_000)
    times, sos_times = [], []
    for _ in range(5):
        det = StreamingDetector(fs)
        det.process(x[:1000])
        t0 = time.perf_counter()
        for i in range(0, x.size, 100_000):
            det.process(x[i:i + 100_000])
        times.append(time.perf_counter() - t0)
        sos = signal.butter(2, [3.0, 12.0], btype="bandpass", fs=fs, output="sos")
        t0 = time.perf_counter()
        signal.sosfilt(sos, x)
        sos_times.append(time.perf_counter() - t0)
    rate = x.size / statistics.median(times)
    sos_rate = x.size / statistics.median(sos_times)
    det = StreamingDetector(fs)
    t0 = time.perf_counter()
    for v in x[:100_000]:
        det.update(v)
    per_sample = (time.perf_counter() - t0) / 100_000
    print(f"streaming detector: {rate / 1e6:.1f} M samples/s in chunks (median of 5); SciPy sosfilt band-pass "
          f"alone {sos_rate / 1e6:.1f} M samples/s; one sample per Python call {per_sample * 1e6:.2f} µs")
    print("synthetic onsets (6.5 Hz, 200 Hz sampling, noise σ = 1): growth periods, amplitude/σ, start error "
          "[periods], confirmation latency [s]")
    for growth in (0.5, 1.0, 2.0):
        for snr in (5.0, 3.0):
            r = synthetic_onset(growth_periods=growth, amplitude=snr)
            print(f"  {growth:3.1f}  {snr:3.1f}  {r.start_error_periods:5.2f}  {r.latency:5.3f}")
    print("false zones in decaying 8 Hz transients (4 bumps, amplitude 30 σ): " + ", ".join(
        f"ζ = {z}: {false_zones_in_transients(zeta=z)}" for z in (0.3, 0.1, 0.05, 0.02, 0.01)))
    rec = read_recording(recording_path("wheel_speeds.csv"))
    counts = {}
    for name in rec.names:
        t, y, rate_car = resample(rec.channel(name))
        counts[name] = len(detect(y, rate_car, t0=t[0], channel=name))
    print(f"false zones on the real car recording (default threshold): {counts}")
    zones, t_switch, period = simulated_onset()
    z = zones[0]
    print(f"simulated onset (belt oscillator switched unstable at {t_switch} s): start {z.start:.2f} s "
          f"({(z.start - t_switch) / period:.2f} periods late), confirmed {z.confirmed_at:.2f} s, {z.frequency_hz:.3f} Hz")
    print(f"RATIO throughput {rate / 1e6:.1f} M samples/s / target 10 M = {rate / TARGET:.1f}")


if __name__ == "__main__":
    main()
