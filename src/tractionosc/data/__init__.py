"""Data shipped with the package: tyre property files (Project Chrono, BSD-3, see tires/LICENSE-chrono)."""

from __future__ import annotations

from importlib import resources
from pathlib import Path

from ..errors import UserInputError


def shipped_tires() -> list[str]:
    return sorted(p.name for p in resources.files(__name__).joinpath("tires").iterdir() if p.name.endswith(".tir"))


def tire_path(name: str | Path) -> Path:
    """A ``.tir`` path as given, or the shipped file of that name if no such path exists."""
    path = Path(name)
    if path.exists():
        return path
    if path.name in shipped_tires() and len(path.parts) == 1:
        return Path(str(resources.files(__name__).joinpath("tires", path.name)))
    raise UserInputError("file not found", source=str(name),
                         allowed="a path to a .tir file or a shipped one: " + ", ".join(shipped_tires()))
