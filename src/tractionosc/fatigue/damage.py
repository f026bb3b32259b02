"""Damage of one torque history against one component, fed in chunks with bounded memory.

:class:`DamageAccumulator` takes chunks of (torque at the wheel, wheel rotation speed, time step) and
keeps only fixed-size histograms and sums between them: the rainflow matrix (range × mean), the load
duration distribution (revolutions per torque bin), Σ n ΔT^m for the damage-equivalent load, and the
Miner sums. Exact values, not the bins, enter every sum: a cycle or a sample outside the histograms'
edges is drawn in the end bin but counted at its own load. Counting a history in chunks gives exactly the
whole count (the rainflow residue is carried, see :mod:`.rainflow`; the revolutions of the interval
between two chunks are counted once).

Sign convention: torque at the wheel as the drive applies it (positive driving, negative braking or
regenerating). The load duration distribution keeps both signs: for a gear they load opposite flanks,
so :attr:`DamageResult.damage_by_sign` gives each flank's Miner sum; ``damage`` is their sum (the worse
flank decides the life, and both are reported).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .rainflow import Cycles, RainflowCounter
from .sn import equivalent_range, goodman, inverse_life

TWO_PI = 2.0 * math.pi


def aligned_edges(low: float, high: float, bins: int) -> np.ndarray:
    """About ``bins`` equal bins over [low, high] with an edge at zero (the two signs never share a bin)."""
    span = max(high - low, abs(high), abs(low), 1e-12)
    width = span / bins
    lo = math.floor(low / width) * width  # multiples of the width: zero is an edge wherever the range crosses it
    hi = math.ceil(high / width) * width
    if hi <= lo:
        hi = lo + width
    n = max(1, int(round((hi - lo) / width)))
    return lo + width * np.arange(n + 1)


@dataclass
class DamageResult:
    """What :meth:`DamageAccumulator.finish` returns (loads in N·m at the wheel)."""

    component: str
    method: str
    exponent: float
    reference_cycles: float
    equivalent_range: float
    damage: float
    damage_by_sign: dict[str, float]
    revolutions: float
    duration: float
    distance: float | None
    cycles_counted: float
    half_cycles: int
    range_edges: np.ndarray
    mean_edges: np.ndarray
    matrix: np.ndarray  # counts, range bins × mean bins
    torque_edges: np.ndarray
    ldd: np.ndarray  # revolutions per torque bin
    ldd_time: np.ndarray  # seconds per torque bin
    cycles: Cycles | None = None  # every cycle, when kept

    @property
    def damage_per_hour(self) -> float:
        return self.damage / (self.duration / 3600.0) if self.duration > 0 else float("nan")

    @property
    def damage_per_km(self) -> float | None:
        if self.distance is None or self.distance <= 0:
            return None
        return self.damage / (self.distance / 1000.0)


@dataclass
class DamageAccumulator:
    """Feed chunks, then :meth:`finish`. ``exponent`` and ``reference_cycles`` are those of the
    damage-equivalent load (the component's own by default)."""

    name: str
    component: object
    range_edges: np.ndarray
    mean_edges: np.ndarray
    torque_edges: np.ndarray
    exponent: float | None = None
    reference_cycles: float | None = None
    keep_cycles: bool = False
    _counter: RainflowCounter = field(default_factory=RainflowCounter)
    _matrix: np.ndarray = None
    _ldd: np.ndarray = None
    _ldd_time: np.ndarray = None
    _powers: float = 0.0
    _rainflow_damage: float = 0.0
    _ldd_damage: dict = None
    _counted: float = 0.0
    _half: int = 0
    _revolutions: float = 0.0
    _duration: float = 0.0
    _distance: float | None = None
    _last: tuple | None = None  # (torque, omega, speed) of the chunk's last sample
    _pending_dt: float = 0.0
    _kept: list = None

    def __post_init__(self) -> None:
        self.exponent = float(self.exponent if self.exponent is not None else self.component.exponent)
        self.reference_cycles = float(self.reference_cycles if self.reference_cycles is not None
                                      else self.component.reference_cycles)
        self._matrix = np.zeros((len(self.range_edges) - 1, len(self.mean_edges) - 1))
        self._ldd = np.zeros(len(self.torque_edges) - 1)
        self._ldd_time = np.zeros(len(self.torque_edges) - 1)
        self._ldd_damage = {"positive": 0.0, "negative": 0.0}
        self._kept = []

    def _cycles(self, cyc: Cycles) -> None:
        if not len(cyc):
            return
        r, m, n = cyc.range, cyc.mean, cyc.count
        self._powers += float(np.sum(n * r ** self.exponent))
        self._counted += float(np.sum(n))
        self._half += int(np.count_nonzero(n < 1.0))
        if self.component.method == "rainflow":
            self._rainflow_damage += float(np.sum(n * inverse_life(self.component, goodman(self.component, r, m))))
        ri = np.clip(np.searchsorted(self.range_edges, r, side="right") - 1, 0, self._matrix.shape[0] - 1)
        mi = np.clip(np.searchsorted(self.mean_edges, m, side="right") - 1, 0, self._matrix.shape[1] - 1)
        cols = self._matrix.shape[1]
        self._matrix += np.bincount(ri * cols + mi, weights=n, minlength=self._matrix.size).reshape(self._matrix.shape)
        if self.keep_cycles:
            self._kept.append(cyc)

    def feed(self, torque: np.ndarray, dt: np.ndarray | float, omega: np.ndarray | None = None,
             speed: np.ndarray | None = None) -> None:
        """One chunk: torque (N·m at the wheel), the step to each next sample (s; a number for uniform
        sampling), the wheel's rotation speed (rad/s) and the vehicle speed (m/s), either optional."""
        torque = np.asarray(torque, dtype=float)
        self._cycles(self._counter.feed(torque))
        # intervals: the one joining the previous chunk to this one, then this chunk's own
        if self._last is not None:
            lt, lo, ls = self._last
            head = lambda a, last: None if a is None else np.concatenate(([last], a))  # noqa: E731
            torque_i = np.concatenate(([lt], torque))
            omega_i, speed_i = head(omega, lo), head(speed, ls)
            dt_i = np.concatenate(([self._pending_dt], np.broadcast_to(dt, torque.shape)[:-1])) if torque.size else None
        else:
            torque_i, omega_i, speed_i = torque, omega, speed
            dt_i = np.broadcast_to(dt, torque.shape)[:-1]
        if torque.size:
            self._pending_dt = float(np.broadcast_to(dt, torque.shape)[-1])
            self._last = (float(torque[-1]), None if omega is None else float(omega[-1]),
                          None if speed is None else float(speed[-1]))
        if torque_i.size < 2:
            return
        mid = 0.5 * (torque_i[1:] + torque_i[:-1])
        self._duration += float(np.sum(dt_i))
        bins = np.clip(np.searchsorted(self.torque_edges, mid, side="right") - 1, 0, self._ldd.size - 1)
        self._ldd_time += np.bincount(bins, weights=dt_i, minlength=self._ldd.size)
        if omega_i is not None:
            revs = np.abs(0.5 * (omega_i[1:] + omega_i[:-1])) * dt_i / TWO_PI
            self._revolutions += float(np.sum(revs))
            self._ldd += np.bincount(bins, weights=revs, minlength=self._ldd.size)
            if self.component.method == "ldd":
                dmg = revs * self.component.speed_ratio * inverse_life(self.component, mid)
                self._ldd_damage["positive"] += float(np.sum(dmg[mid > 0]))
                self._ldd_damage["negative"] += float(np.sum(dmg[mid < 0]))
        if speed_i is not None:
            self._distance = (self._distance or 0.0) + float(np.sum(np.abs(0.5 * (speed_i[1:] + speed_i[:-1])) * dt_i))

    def finish(self) -> DamageResult:
        self._cycles(self._counter.finish())
        if self.component.method == "ldd":
            by_sign = dict(self._ldd_damage)
        else:
            by_sign = {"all": self._rainflow_damage}
        return DamageResult(
            component=self.name, method=self.component.method, exponent=self.exponent,
            reference_cycles=self.reference_cycles,
            equivalent_range=equivalent_range(self._powers, self.exponent, self.reference_cycles),
            damage=float(sum(by_sign.values())), damage_by_sign=by_sign, revolutions=self._revolutions,
            duration=self._duration, distance=self._distance, cycles_counted=self._counted, half_cycles=self._half,
            range_edges=self.range_edges, mean_edges=self.mean_edges, matrix=self._matrix,
            torque_edges=self.torque_edges, ldd=self._ldd, ldd_time=self._ldd_time,
            cycles=Cycles.concatenate(self._kept) if self.keep_cycles else None)


def history_damage(name: str, component, torque: np.ndarray, t: np.ndarray, *, omega=None, speed=None,
                   exponent=None, reference_cycles=None, bins: int = 32, chunk: int = 1 << 20,
                   keep_cycles: bool = False) -> DamageResult:
    """A whole history in memory, counted in chunks of ``chunk`` samples, histogram edges from its extremes."""
    lo, hi = float(np.min(torque)), float(np.max(torque))
    range_edges = np.linspace(0.0, max(hi - lo, 1e-12), bins + 1)
    mean_edges = np.linspace(lo, hi if hi > lo else lo + 1e-12, bins + 1)
    acc = DamageAccumulator(name, component, range_edges, mean_edges, aligned_edges(lo, hi, bins),
                            exponent=exponent, reference_cycles=reference_cycles, keep_cycles=keep_cycles)
    dt = np.diff(t)
    dt = np.append(dt, dt[-1] if dt.size else 0.0)
    for i in range(0, torque.size, chunk):
        s = slice(i, i + chunk)
        acc.feed(torque[s], dt[s], None if omega is None else omega[s], None if speed is None else speed[s])
    return acc.finish()
