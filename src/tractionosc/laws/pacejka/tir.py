"""Reader for ADAMS/TNO tyre property files (``.tir``, TeimOrbit format).

Layout: ``[SECTION]`` headers; ``KEY = value`` lines where value is a number or a quoted string;
``$`` starts a trailing comment, ``!`` a comment line; some sections (``[SHAPE]``,
``[BOTTOMING_CURVE]``…) hold tables of numbers, optionally after a ``{col col}`` header line.
The reader keeps every section; :class:`TirFile` then checks that the file is one this package can
evaluate (PAC2002, MF-Tyre 5.x / ``MF_05``, SI units) and names the file, line and key on any error.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ...errors import UserInputError

SUPPORTED_FORMATS = {"PAC2002": "PAC2002", "MF_05": "MF 5.x", "MF_52": "MF 5.2", "MF_5.2": "MF 5.2",
                     "MF-TYRE 5.2": "MF 5.2"}
REQUIRED = {"DIMENSION": ("UNLOADED_RADIUS",), "VERTICAL": ("FNOMIN",),
            "LONGITUDINAL_COEFFICIENTS": ("PCX1", "PDX1", "PKX1"),
            "LATERAL_COEFFICIENTS": ("PCY1", "PDY1", "PKY1", "PKY2")}
_SI_UNITS = {"LENGTH": {"meter", "metre", "m"}, "FORCE": {"newton", "n"},
             "ANGLE": {"radian", "radians", "rad"}, "MASS": {"kg", "kilogram"}, "TIME": {"second", "s", "sec"}}
_KEY = re.compile(r"^([A-Za-z_][A-Za-z0-9_]*)\s*=\s*(.*)$")


@dataclass(frozen=True)
class TirFile:
    """A parsed ``.tir`` file: ``sections[NAME][KEY]`` (floats or strings) and numeric tables."""

    path: str
    sections: dict[str, dict[str, Any]]
    tables: dict[str, list[tuple[float, ...]]] = field(default_factory=dict)

    def get(self, section: str, key: str, default: Any = None) -> Any:
        return self.sections.get(section, {}).get(key, default)

    @property
    def format(self) -> str:
        return str(self.get("MODEL", "PROPERTY_FILE_FORMAT", "")).upper()

    @property
    def format_label(self) -> str:
        return SUPPORTED_FORMATS.get(self.format, self.format)

    def coefficients(self) -> dict[str, float]:
        """All numeric entries of every section in one flat dict (keys are unique across MF sections)."""
        flat: dict[str, float] = {}
        for entries in self.sections.values():
            for key, value in entries.items():
                if isinstance(value, float):
                    flat[key] = value
        return flat


def read_tir(path: str | Path) -> TirFile:
    """Read and check a ``.tir`` file; raise :class:`UserInputError` naming file and line on problems."""
    path = Path(path)
    src = str(path)
    from ...io_utils import read_input

    raw = read_input(path, "tir")
    if b"\0" in raw:
        raise UserInputError("binary data: not a .tir tyre property file", source=src)
    text = raw.decode("utf-8", errors="replace")
    sections: dict[str, dict[str, Any]] = {}
    tables: dict[str, list[tuple[float, ...]]] = {}
    current: str | None = None
    for lineno, line in enumerate(text.splitlines(), start=1):
        stripped = line.strip()
        if not stripped or stripped[0] in "!$":
            continue
        if stripped.startswith("["):
            end = stripped.find("]")
            if end < 0:
                raise UserInputError(f"line {lineno}: unterminated section header {stripped[:40]!r}", source=src)
            current = stripped[1:end].strip().upper()
            sections.setdefault(current, {})
            continue
        if stripped.startswith("{"):
            continue  # column header of a table section
        body = stripped.split("$", 1)[0].strip()
        if not body:
            continue
        if current is None:
            raise UserInputError(f"line {lineno}: data before the first [SECTION] header", source=src)
        match = _KEY.match(body)
        if match:
            key, value_text = match.group(1).upper(), match.group(2).strip()
            sections[current][key] = _parse_value(value_text, src, lineno, key)
            continue
        parts = body.split()
        try:
            row = tuple(float(p) for p in parts)
            if not all(math.isfinite(v) for v in row):
                raise ValueError
        except ValueError:
            raise UserInputError(f"line {lineno}: cannot read {body[:60]!r} (expected KEY = value or a table row)",
                                 source=src) from None
        tables.setdefault(current, []).append(row)
    tir = TirFile(path=src, sections=sections, tables=tables)
    _check(tir)
    return tir


def _parse_value(text: str, src: str, lineno: int, key: str) -> Any:
    if text.startswith(("'", '"')):
        quote = text[0]
        end = text.find(quote, 1)
        if end < 0:
            raise UserInputError(f"line {lineno}: unterminated string for {key}", source=src)
        return text[1:end].strip()
    try:
        value = float(text.replace("D", "E").replace("d", "e"))
    except ValueError:
        raise UserInputError(f"line {lineno}: value of {key} is not a number: {text[:40]!r}",
                             source=src) from None
    if not math.isfinite(value):
        raise UserInputError(f"line {lineno}: value of {key} is not finite: {text[:40]!r}", source=src,
                             allowed="finite numbers")
    return value


def _check(tir: TirFile) -> None:
    src = tir.path
    if "MODEL" not in tir.sections:
        raise UserInputError("no [MODEL] section: not an ADAMS .tir tyre property file", source=src)
    fmt = tir.format
    if not fmt:
        raise UserInputError("[MODEL] has no PROPERTY_FILE_FORMAT", source=src, field="PROPERTY_FILE_FORMAT")
    if fmt not in SUPPORTED_FORMATS:
        raise UserInputError(f"property file format {fmt!r} is not supported", source=src,
                             field="PROPERTY_FILE_FORMAT", allowed=", ".join(SUPPORTED_FORMATS))
    for key, allowed in _SI_UNITS.items():
        unit = tir.get("UNITS", key)
        if unit is not None and str(unit).lower() not in allowed:
            raise UserInputError(f"unit {unit!r} is not supported (only SI files are read)", source=src,
                                 field=f"UNITS.{key}", allowed=", ".join(sorted(allowed)))
    for section, keys in REQUIRED.items():
        for key in keys:
            value = tir.get(section, key)
            if not isinstance(value, float):
                raise UserInputError("missing or non-numeric required coefficient", source=src,
                                     field=f"[{section}] {key}")
    for section, key in (("VERTICAL", "FNOMIN"), ("DIMENSION", "UNLOADED_RADIUS")):
        if not tir.get(section, key) > 0:
            raise UserInputError(f"must be > 0, got {tir.get(section, key)}", source=src, field=f"[{section}] {key}")
    side = str(tir.get("MODEL", "TYRESIDE", "LEFT")).upper()
    if side not in ("LEFT", "RIGHT", "UNKNOWN", "SYMMETRIC"):
        raise UserInputError(f"TYRESIDE {side!r} not understood", source=src, field="[MODEL] TYRESIDE",
                             allowed="LEFT, RIGHT, UNKNOWN, SYMMETRIC")
