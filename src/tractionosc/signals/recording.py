"""A recording: named channels, each with its own time base, values and unit (SI after reading)."""

from __future__ import annotations

import re
from dataclasses import dataclass, field

import numpy as np

from ..errors import UserInputError

_UNIT = re.compile(r"^(?P<name>.*?)\s*\[(?P<unit>[^\]]*)\]\s*$")


def split_unit(header: str) -> tuple[str, str]:
    """``"torque[N*m]"`` → ``("torque", "N*m")``; no brackets → ``(header, "")``."""
    m = _UNIT.match(header.strip())
    if m:
        return m.group("name").strip(), m.group("unit").strip()
    return header.strip(), ""


@dataclass
class Channel:
    name: str
    time: np.ndarray
    values: np.ndarray
    unit: str = ""
    source: str = ""

    def __post_init__(self) -> None:
        self.time = np.asarray(self.time, dtype=float)
        self.values = np.asarray(self.values, dtype=float)
        if self.time.shape != self.values.shape or self.time.ndim != 1:
            raise UserInputError(f"channel {self.name!r}: time and values differ in length", source=self.source)

    def __len__(self) -> int:
        return int(self.values.size)


@dataclass
class Recording:
    """Channels read from one file. ``skipped`` says what the reader left out and why (one line each)."""

    source: str
    format: str
    channels: dict[str, Channel] = field(default_factory=dict)
    skipped: list[str] = field(default_factory=list)

    def channel(self, name: str) -> Channel:
        if name not in self.channels:
            raise UserInputError(f"no channel {name!r}", source=self.source,
                                 allowed=", ".join(sorted(self.channels)) or "none (the file has no channels)")
        return self.channels[name]

    @property
    def names(self) -> list[str]:
        return list(self.channels)

    def select(self, names: list[str] | None) -> "Recording":
        if not names:
            return self
        return Recording(self.source, self.format, {n: self.channel(n) for n in names}, list(self.skipped))
