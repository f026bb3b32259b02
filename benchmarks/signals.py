"""Signals benchmark: streaming detector throughput and the detector's evaluation on realistic logs.

Throughput: the streaming kernel on one core over 10 million samples of a torque-like signal at 1 kHz
(mean 2 kN·m, noise 40 N·m, after a warm-up chunk), fed in chunks of 100,000; medians of 5. The
baseline, measured in the same run on the same data, is the band-pass alone through
``scipy.signal.sosfilt`` (compiled C), so the ratio says what the detector's logic costs above
filtering. Also: one sample per Python call (``StreamingDetector.update``, the control-loop form),
the per-case evaluation table of docs/validation.md (realistic logs), false zones on the shipped car
recording, and the belt-oscillator onset. The last line prints the throughput against the 50 M
samples/s target.

Run: ``python benchmarks/signals.py`` (pinned to one core where ``os.sched_setaffinity`` exists).
"""

from __future__ import annotations

import os
import statistics
import time

import numpy as np
from scipy import signal

from tractionosc.studies.detector_checks import belt_onset
from tractionosc.signals.detect import StreamingDetector, band_filter
from tractionosc.signals.evaluation import car_recording_false_zones, evaluation_table, format_table

TARGET = 50e6


def throughput(x: np.ndarray, fs: float, repeats: int = 5) -> tuple[float, float]:
    times, sos_times = [], []
    sos = band_filter((3.0, 12.0), fs)
    for _ in range(repeats):
        det = StreamingDetector(fs, floor=1000.0)
        det.process(x[:1000])
        t0 = time.perf_counter()
        for i in range(0, x.size, 100_000):
            det.process(x[i:i + 100_000])
        times.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        signal.sosfilt(sos, x)
        sos_times.append(time.perf_counter() - t0)
    return x.size / statistics.median(times), x.size / statistics.median(sos_times)


def main() -> None:
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})
    fs = 1000.0
    x = 2000.0 + 40.0 * np.random.default_rng(0).normal(size=10_000_000)
    rate, sos_rate = throughput(x, fs)
    det = StreamingDetector(fs)
    t0 = time.perf_counter()
    for v in x[:100_000]:
        det.update(v)
    per_sample = (time.perf_counter() - t0) / 100_000
    print(f"streaming detector: {rate / 1e6:.1f} M samples/s in chunks of 100,000 on one core (median of 5); "
          f"SciPy sosfilt band-pass alone {sos_rate / 1e6:.1f} M samples/s (ratio {rate / sos_rate:.2f}); "
          f"one sample per Python call {per_sample * 1e6:.2f} µs")
    print("\nrealistic logs (mean kN·m, noise, jittered 400–500 Hz time stamps), default settings:")
    print("\n".join(format_table(evaluation_table())))
    print(f"\nfalse zones on the shipped car recording: {car_recording_false_zones()}")
    _, _, zones, t_switch, period = belt_onset()
    z = zones[0]
    print(f"simulated onset (belt oscillator switched unstable at {t_switch} s): start {z.start:.2f} s "
          f"({(z.start - t_switch) / period:.2f} periods late), confirmed {z.confirmed_at:.2f} s, {z.frequency_hz:.3f} Hz")
    print(f"RATIO throughput {rate / 1e6:.1f} M samples/s / target 50 M = {rate / TARGET:.2f}")


if __name__ == "__main__":
    main()
