"""Time bases: what is wrong with them, said out loud, and explicit resampling (SPEC §7).

:func:`inspect` reports the sample count, the median step, the smallest and largest step, the
jitter (standard deviation of the steps over their median), duplicate and backward timestamps,
gaps (steps above ``gap_factor`` × median) and NaN values. :func:`resample` puts a channel on a
uniform grid with a stated method — ``linear`` interpolation (default) or ``hold`` (zero-order,
the last value) — and refuses, with one clear message, what it cannot do honestly: backward time
(unless ``disorder="sort"``), duplicate timestamps (unless ``duplicates="mean"``), NaNs (unless
``nans="drop"`` or ``"interpolate"``), and gaps longer than ``max_gap`` (default 10 median steps),
across which interpolation would invent data.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from ..errors import UserInputError
from .recording import Channel

METHODS = ("linear", "hold")
NAN_POLICIES = ("error", "drop", "interpolate")
DISORDER_POLICIES = ("error", "sort")
DUPLICATE_POLICIES = ("error", "mean")
#: The largest uniform grid resampling makes (8 bytes a sample: 1.6 GB), computed before it is made.
MAX_SAMPLES = 200_000_000


@dataclass(frozen=True)
class TimebaseReport:
    samples: int
    duration: float
    median_step: float
    min_step: float
    max_step: float
    jitter: float
    duplicates: int
    backward: int
    gaps: int
    largest_gap: float
    nans: int

    @property
    def uniform(self) -> bool:
        return self.jitter < 1e-6 and not (self.duplicates or self.backward or self.gaps)

    def to_dict(self) -> dict:
        return asdict(self)


def inspect(channel: Channel, gap_factor: float = 10.0) -> TimebaseReport:
    """What is wrong with a channel's time base: steps, jitter, duplicates, backward steps, gaps, NaNs."""
    t = channel.time
    if t.size < 2:
        raise UserInputError(f"channel {channel.name!r} has {t.size} sample(s)", source=channel.source,
                             allowed="at least 2 samples")
    if not np.all(np.isfinite(t)):
        raise UserInputError(f"channel {channel.name!r}: non-finite timestamps", source=channel.source)
    dt = np.diff(t)
    forward = dt[dt > 0]
    med = float(np.median(forward)) if forward.size else 0.0
    gaps = dt > gap_factor * med if med > 0 else np.zeros_like(dt, bool)
    return TimebaseReport(
        samples=int(t.size), duration=float(t.max() - t.min()), median_step=med,
        min_step=float(forward.min()) if forward.size else 0.0, max_step=float(dt.max()),
        jitter=float(np.std(forward) / med) if med > 0 else 0.0, duplicates=int(np.sum(dt == 0)),
        backward=int(np.sum(dt < 0)), gaps=int(np.sum(gaps)), largest_gap=float(dt[gaps].max()) if gaps.any() else 0.0,
        nans=int(np.sum(~np.isfinite(channel.values))))


def resample(channel: Channel, fs: float | None = None, *, method: str = "linear", max_gap: float | None = None,
             disorder: str = "error", duplicates: str = "error", nans: str = "error") -> tuple[np.ndarray, np.ndarray, float]:
    """``(t, x, fs)`` on a uniform grid from the first to the last sample. See module docstring."""
    if method not in METHODS:
        raise UserInputError(f"unknown resampling method {method!r}", field="--resample", allowed=", ".join(METHODS))
    for value, allowed, option in ((nans, NAN_POLICIES, "--nans"), (disorder, DISORDER_POLICIES, "--disorder"),
                                   (duplicates, DUPLICATE_POLICIES, "--duplicates")):
        if value not in allowed:
            raise UserInputError(f"unknown policy {value!r}", field=option, allowed=", ".join(allowed))
    if fs is not None and not (np.isfinite(fs) and fs > 0):
        raise UserInputError(f"sampling rate {fs!r}", field="--fs", allowed="a finite rate > 0 Hz")
    if max_gap is not None and not (np.isfinite(max_gap) and max_gap > 0):
        raise UserInputError(f"gap {max_gap!r}", field="--max-gap", allowed="a finite time > 0 s")
    report = inspect(channel)
    src = channel.source
    t, x = channel.time.copy(), channel.values.copy()
    if report.nans:
        if nans == "error":
            raise UserInputError(f"channel {channel.name!r} has {report.nans} NaN value(s)", source=src,
                                 allowed="clean data, or --nans drop / interpolate")
        keep = np.isfinite(x)
        t, x = t[keep], x[keep]  # drop and interpolate both remove them; linear resampling bridges the gap
        if t.size < 2:
            raise UserInputError(f"channel {channel.name!r}: fewer than 2 finite samples", source=src)
    if report.backward:
        if disorder != "sort":
            raise UserInputError(f"channel {channel.name!r}: time goes backwards {report.backward} time(s)", source=src,
                                 allowed="monotonic time, or --disorder sort")
        order = np.argsort(t, kind="stable")
        t, x = t[order], x[order]
    dt = np.diff(t)
    if np.any(dt == 0):
        if duplicates != "mean":
            raise UserInputError(f"channel {channel.name!r}: {int(np.sum(dt == 0))} duplicate timestamp(s)", source=src,
                                 allowed="unique timestamps, or --duplicates mean")
        t, inverse = np.unique(t, return_inverse=True)
        x = np.bincount(inverse, weights=x) / np.bincount(inverse)
        dt = np.diff(t)
    med = float(np.median(dt))
    limit = max_gap if max_gap is not None else 10.0 * med
    if np.any(dt > limit):
        k = int(np.argmax(dt))
        raise UserInputError(f"channel {channel.name!r}: gap of {dt[k]:.4g} s at t = {t[k]:.6g} s "
                             f"(median step {med:.4g} s)", source=src,
                             allowed=f"gaps up to {limit:.4g} s, or a larger --max-gap")
    rate = float(fs) if fs is not None else 1.0 / med
    if not (np.isfinite(rate) and rate > 0):
        raise UserInputError(f"median time step {med!r} s gives no sampling rate", source=src, field="--fs",
                             allowed="give --fs")
    span = (t[-1] - t[0]) * rate
    if not span < MAX_SAMPLES:
        raise UserInputError(f"channel {channel.name!r}: {t[-1] - t[0]:.6g} s at {rate:.6g} Hz is {span:.3g} samples",
                             source=src, allowed=f"at most {MAX_SAMPLES:,} samples: a lower --fs or a shorter record")
    n = int(np.floor(span + 1e-9)) + 1
    grid = t[0] + np.arange(n) / rate
    if method == "linear":
        y = np.interp(grid, t, x)
    else:
        idx = np.searchsorted(t, grid, side="right") - 1
        y = x[np.clip(idx, 0, len(x) - 1)]
    return grid, y, rate
