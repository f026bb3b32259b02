"""Data shipped with the package: tyre property files (Project Chrono, BSD-3, tires/LICENSE-chrono) and two
real recordings (comma2k19 and CSS Electronics, MIT, recordings/README.md)."""

from __future__ import annotations

from importlib import resources
from pathlib import Path

from ..errors import UserInputError


def shipped_tires() -> list[str]:
    """Names of the .tir files shipped with the package."""
    return sorted(p.name for p in resources.files(__name__).joinpath("tires").iterdir() if p.name.endswith(".tir"))


def tire_path(name: str | Path) -> Path:
    """A ``.tir`` path as given, or the shipped file of that name if no such path exists."""
    from ..io_utils import path_exists

    path = Path(name)
    if path_exists(path):
        return path
    if path.name in shipped_tires() and len(path.parts) == 1:
        return Path(str(resources.files(__name__).joinpath("tires", path.name)))
    raise UserInputError("file not found", source=str(name),
                         allowed="a path to a .tir file or a shipped one: " + ", ".join(shipped_tires()))


def recording_path(name: str) -> Path:
    """Path of a shipped recording (``wheel_speeds.csv``, ``FCBF0606-00000001.MF4``, the DBC)."""
    path = Path(str(resources.files(__name__).joinpath("recordings", name)))
    if not path.exists():
        raise UserInputError(f"no shipped recording {name!r}")
    return path
