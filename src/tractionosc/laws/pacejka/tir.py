"""Reader for ADAMS/TNO tyre property files (``.tir``, TeimOrbit format).

Layout: ``[SECTION]`` headers; ``KEY = value`` lines where value is a number or a quoted string;
``$`` starts a trailing comment, ``!`` a comment line; some sections (``[SHAPE]``,
``[BOTTOMING_CURVE]``…) hold tables of numbers, optionally after a ``{col col}`` header line.
The reader keeps every section; :class:`TirFile` then checks that the file is one this package can
evaluate and names the file, line and key on any error. Versions: ``FITTYP`` 5, 6 or 21 (MF 5.x / 5.2,
PAC2002), 61 (MF 6.1) and 62 (MF 6.2), ``FILE_VERSION`` 2.x or 3.x, SI units; a file without
``FITTYP`` is placed by its ``PROPERTY_FILE_FORMAT`` (PAC2002, MF_05…). LF, CRLF and CR line ends
are all read (a known trap of other readers). Keys the model does not know are kept and listed in
:attr:`TirFile.unknown`; a coefficient of the other generation (an MF 5.2 key in an MF 6.x file or the
reverse) that is not zero is refused with its key named, as the file's version and its coefficients then
disagree (the model of the stated version would silently ignore it).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ...errors import UserInputError

SUPPORTED_FORMATS = {"PAC2002": "PAC2002", "MF_05": "MF 5.x", "MF_52": "MF 5.2", "MF_5.2": "MF 5.2",
                     "MF-TYRE 5.2": "MF 5.2", "MF_61": "MF 6.1", "MF_62": "MF 6.2", "USER": "USER"}
#: FITTYP → (label, the FITTYP the model evaluates it as)
FITTYPES = {5: ("MF 5.x", 6), 6: ("MF 5.2", 6), 21: ("MF 5.2", 21), 61: ("MF 6.1", 61), 62: ("MF 6.2", 62)}
#: the model's generation of a file without FITTYP, by its PROPERTY_FILE_FORMAT
_FORMAT_FITTYP = {"PAC2002": 6, "MF_05": 6, "MF_52": 6, "MF_5.2": 6, "MF-TYRE 5.2": 6, "MF_61": 61, "MF_62": 62}
#: coefficients only MF 5.x / PAC2002 files have (MF 6 dropped them)
MF52_ONLY = frozenset("PHY3 PTX1 PTX2 PTX3 PTY1 PTY2 LGAX LGAY LGAZ LSGKP LSGAL LGYR QBZ6 QDZ5 QTZ1 MBELT".split())
#: coefficients only MF 6.x files have: pressure, the MF 6 camber and moment terms, the carcass stiffness fit
MF6_ONLY = frozenset(("PPX1 PPX2 PPX3 PPX4 PPY1 PPY2 PPY3 PPY4 PPY5 PPZ1 PPZ2 PPMX1 PKY4 PKY5 PKY6 PKY7 PEY5 "
                      "RBX3 RBY4 QSX12 QSX13 QSX14 QSY5 QSY6 QSY7 QSY8 PCFX1 PCFX2 PCFX3 PCFY1 PCFY2 PCFY3 "
                      "PCMZ1 Q_RA1 Q_RA2 Q_RB1 Q_RB2 LKYC LKZC LMP").split())
#: the value of an entry that leaves the other generation's model unchanged (else 0)
_NEUTRAL = {"LGAX": 1.0, "LGAY": 1.0, "LGAZ": 1.0, "LSGKP": 1.0, "LSGAL": 1.0, "LGYR": 1.0, "LKYC": 1.0,
            "LKZC": 1.0, "LMP": 1.0, "PKY4": 2.0}
#: MF 6.2 only: the vertical model's camber and lateral-force terms
MF62_ONLY = frozenset("Q_FCY2 Q_CAM1 Q_CAM2 Q_CAM3 Q_FYS1 Q_FYS2 Q_FYS3".split())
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
    lines: dict[str, int] = field(default_factory=dict)  # KEY → line number, for errors that name the line

    def _generation(self) -> tuple[str, int]:
        """``(label, FITTYP evaluated as)`` from FITTYP, else from PROPERTY_FILE_FORMAT."""
        value = self.get("MODEL", "FITTYP")
        if isinstance(value, float):
            return FITTYPES[int(value)]
        return SUPPORTED_FORMATS[self.format], _FORMAT_FITTYP[self.format]

    @property
    def fittyp(self) -> int:
        """The Magic Formula generation the model evaluates the file as: 6 or 21 (MF 5.2), 61 or 62."""
        return self._generation()[1]

    @property
    def version_label(self) -> str:
        return self._generation()[0]

    @property
    def unknown(self) -> list[str]:
        """``[SECTION] KEY`` of every numeric entry the model does not read (kept in :attr:`sections`)."""
        from .known_keys import KNOWN

        return [f"[{sec}] {key}" for sec, entries in self.sections.items() for key, v in entries.items()
                if isinstance(v, float) and key not in KNOWN]

    def get(self, section: str, key: str, default: Any = None) -> Any:
        return self.sections.get(section, {}).get(key, default)

    @property
    def format(self) -> str:
        return str(self.get("MODEL", "PROPERTY_FILE_FORMAT", "")).upper()

    @property
    def format_label(self) -> str:
        return self.version_label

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
    text = raw.decode("utf-8", errors="replace").replace("\r\n", "\n").replace("\r", "\n")
    sections: dict[str, dict[str, Any]] = {}
    tables: dict[str, list[tuple[float, ...]]] = {}
    lines: dict[str, int] = {}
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
            if not value_text:
                raise UserInputError(f"line {lineno}: {key} has no value", source=src, field=key,
                                     allowed="KEY = a number or a quoted string")
            sections[current][key] = _parse_value(value_text, src, lineno, key)
            lines.setdefault(key, lineno)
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
    tir = TirFile(path=src, sections=sections, tables=tables, lines=lines)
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
    fittyp = tir.get("MODEL", "FITTYP")
    if fittyp is not None:
        if not (isinstance(fittyp, float) and fittyp.is_integer() and int(fittyp) in FITTYPES):
            raise UserInputError(f"FITTYP = {fittyp!r} is not a Magic Formula version this reader knows",
                                 source=src, field=_where(tir, "MODEL", "FITTYP"),
                                 allowed="5, 6, 21 (MF 5.x/5.2, PAC2002), 61 (MF 6.1), 62 (MF 6.2)")
    elif not fmt:
        raise UserInputError("[MODEL] has neither FITTYP nor PROPERTY_FILE_FORMAT", source=src, field="[MODEL] FITTYP")
    elif fmt not in _FORMAT_FITTYP:
        raise UserInputError(f"property file format {fmt!r} is not supported", source=src,
                             field="PROPERTY_FILE_FORMAT", allowed=", ".join(_FORMAT_FITTYP) + ", or any with FITTYP")
    version = tir.get("MDI_HEADER", "FILE_VERSION")
    if version is not None and not (isinstance(version, float) and 2 <= version < 4):
        raise UserInputError(f"FILE_VERSION = {version!r} is not one this reader knows", source=src,
                             field=_where(tir, "MDI_HEADER", "FILE_VERSION"), allowed="2.x or 3.x")
    _check_generation(tir)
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
    _check_singular(tir)
    side = str(tir.get("MODEL", "TYRESIDE", "LEFT")).upper()
    if side not in ("LEFT", "RIGHT", "UNKNOWN", "SYMMETRIC"):
        raise UserInputError(f"TYRESIDE {side!r} not understood", source=src, field="[MODEL] TYRESIDE",
                             allowed="LEFT, RIGHT, UNKNOWN, SYMMETRIC")


def _where(tir: TirFile, section: str, key: str) -> str:
    line = tir.lines.get(key)
    return f"[{section}] {key}" + (f" (line {line})" if line else "")


def _check_generation(tir: TirFile) -> None:
    """Refuse a file whose FITTYP and coefficients belong to different Magic Formula generations."""
    fittyp = tir.fittyp
    flat = tir.coefficients()
    other = MF6_ONLY | MF62_ONLY if fittyp in (6, 21) else MF52_ONLY
    for section, entries in tir.sections.items():
        for key, value in entries.items():
            # a neutral value (0, a scaling factor's 1, PKY4's implied 2) changes nothing: PAC2002 and converted
            # MF 6.1 files carry such entries of the other generation
            if key in other and isinstance(value, float) and value != _NEUTRAL.get(key, 0.0):
                gen = "MF 6.x" if key in MF6_ONLY | MF62_ONLY else "MF 5.x / PAC2002"
                raise UserInputError(f"{key} is an {gen} coefficient but the file is {tir.version_label}: its version "
                                     "and its coefficients disagree", source=tir.path, field=_where(tir, section, key),
                                     allowed=f"the coefficients of {tir.version_label}, or the FITTYP of the file's generation")
    if fittyp in (61, 62):
        for key in ("NOMPRES",):
            if not flat.get(key, 0.0) > 0:
                raise UserInputError(f"an {tir.version_label} file needs {key} > 0 (the pressure model's reference)",
                                     source=tir.path, field=_where(tir, "OPERATING_CONDITIONS", key), allowed="> 0 Pa")


def _check_singular(tir: TirFile) -> None:
    """Coefficients that make the model divide by zero: named, with the line."""
    flat = tir.coefficients()
    for key, section, why in (("PCX1", "LONGITUDINAL_COEFFICIENTS", "the shape factor C_x (B_x = K_x/(C_x D_x))"),
                              ("PCY1", "LATERAL_COEFFICIENTS", "the shape factor C_y (B_y = K_y/(C_y D_y))"),
                              ("PKY2", "LATERAL_COEFFICIENTS", "the load of peak cornering stiffness (F_z/(PKY2 F_z0))")):
        if flat.get(key, 0.0) == 0:
            raise UserInputError(f"{key} = 0 makes the model singular: it is {why}", source=tir.path,
                                 field=_where(tir, section, key), allowed="a non-zero value")
    if "QDRP1" in flat and flat["QDRP1"] == 0:
        raise UserInputError("QDRP1 = 0 makes the turn-slip residual torque singular (D_Drφ = M_zφ∞/sin(π/2 QDRP1))",
                             source=tir.path, field=_where(tir, "TURNSLIP_COEFFICIENTS", "QDRP1"),
                             allowed="a non-zero value")
    cz, r0, fz0, q2 = (flat.get(k, 0.0) for k in ("VERTICAL_STIFFNESS", "UNLOADED_RADIUS", "FNOMIN", "Q_FZ2"))
    if cz > 0 and (cz * r0 / fz0) ** 2 - 4 * q2 < 0:
        raise UserInputError("Q_FZ2 is too large for VERTICAL_STIFFNESS: Q_FZ1 = sqrt((C_z0 R0/F_z0)^2 - 4 Q_FZ2) "
                             "is not real", source=tir.path, field=_where(tir, "VERTICAL", "Q_FZ2"),
                             allowed=f"Q_FZ2 <= {(cz * r0 / fz0) ** 2 / 4:g}")
