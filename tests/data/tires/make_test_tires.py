"""Write the MF 6.1 and MF 6.2 files of a city-bus tyre shipped with the package: ``bus_mf61.tir`` (LF) and
``bus_mf62.tir`` (CRLF), in src/tractionosc/data/tires/.

Synthetic data for trying and testing the MF 6 model, not a measured tyre. The force coefficients are the shipped PAC2002 truck tyre's
(``CityBus_Pac02Tire.tir``, 315/80 R22.5, the Pacejka book's example as Chrono ships it); every
coefficient MF 6.x adds (pressure, the MF 6 camber terms, moments, turn slip, the MF 6.2 vertical model,
the carcass stiffness fit) is given a non-zero value of the size such files carry, so that every term of
the model is exercised by the comparison with the independent reference (tests/reference/mf6/).
Run ``python tests/data/tires/make_test_tires.py`` to write them again (they are derived from a Chrono file and
carry its BSD-3 licence, LICENSE-chrono beside them).
"""

from __future__ import annotations

from pathlib import Path

from tractionosc.data import tire_path
from tractionosc.laws.pacejka.tir import MF52_ONLY, read_tir

HERE = Path(__file__).parents[3] / "src" / "tractionosc" / "data" / "tires"

MF6 = {
    "OPERATING_CONDITIONS": {"INFLPRES": 850000, "NOMPRES": 800000},
    "INFLATION_PRESSURE_RANGE": {"PRESMIN": 500000, "PRESMAX": 1100000},
    "SCALING_COEFFICIENTS": {"LKYC": 1.05, "LKZC": 0.95, "LMP": 1.1, "LTR": 0.97, "LRES": 1.02, "LVMX": 1.1,
                             "LMX": 0.9, "LMY": 1.05, "LS": 1.03},
    "LONGITUDINAL_COEFFICIENTS": {"PPX1": -0.35, "PPX2": 0.12, "PPX3": -0.08, "PPX4": 0.21, "RBX3": 40.0,
                                  "PDX3": 4.5, "PVX1": 0.015, "PVX2": -0.012, "PHX1": 0.0012, "PHX2": -0.0007},
    "OVERTURNING_COEFFICIENTS": {"QSX1": -0.002, "QSX2": 0.9, "QSX3": 0.06, "QSX4": 0.35, "QSX5": 1.2,
                                 "QSX6": 8.0, "QSX7": 0.7, "QSX8": -0.4, "QSX9": 0.3, "QSX10": 0.5,
                                 "QSX11": 1.4, "QSX12": 0.1, "QSX13": 0.05, "QSX14": -0.1, "PPMX1": 0.45},
    "LATERAL_COEFFICIENTS": {"PEY5": -0.6, "PKY4": 1.85, "PKY5": 0.4, "PKY6": -0.9, "PKY7": -0.25,
                             "PPY1": 0.45, "PPY2": 0.6, "PPY3": -0.12, "PPY4": 0.18, "PPY5": 0.3,
                             "PVY3": -0.3, "PVY4": 0.2, "PDY3": 3.0, "PEY3": 0.08, "PEY4": -2.0},
    "ROLLING_COEFFICIENTS": {"QSY1": 0.008, "QSY2": 0.002, "QSY3": 0.0006, "QSY4": 0.00004, "QSY5": 0.2,
                             "QSY6": 0.05, "QSY7": 0.85, "QSY8": -0.4},
    "ALIGNING_COEFFICIENTS": {"QBZ4": 0.4, "QBZ5": -0.3, "QDZ3": 1.2, "QDZ4": -3.0, "QDZ8": -0.09,
                              "QDZ9": 0.02, "QDZ10": 0.15, "QDZ11": -0.1, "QEZ4": 0.3, "QEZ5": -1.5,
                              "QHZ3": 0.05, "QHZ4": -0.03, "SSZ2": 0.01, "SSZ3": 0.4, "SSZ4": -0.2,
                              "PPZ1": 0.5, "PPZ2": -0.15, "QBZ10": 0.2, "QDZ6": 0.003, "QDZ7": -0.002},
    "TURNSLIP_COEFFICIENTS": {"PDXP1": 0.4, "PDXP2": 0.1, "PDXP3": 1.5, "PKYP1": 1.2, "PDYP1": 0.4,
                              "PDYP2": 0.05, "PDYP3": 0.6, "PDYP4": 0.3, "PHYP1": 1.0, "PHYP2": 0.15,
                              "PHYP3": 0.05, "PHYP4": -4.0, "PECP1": 0.5, "PECP2": 0.1, "QDTP1": 10.0,
                              "QCRP1": 0.2, "QCRP2": 0.1, "QBRP1": 0.1, "QDRP1": 1.0},
    "STRUCTURAL": {"LONGITUDINAL_STIFFNESS": 1.2e6, "LATERAL_STIFFNESS": 6.5e5, "PCFX1": 0.15, "PCFX2": -0.05,
                   "PCFX3": 0.3, "PCFY1": 0.25, "PCFY2": -0.08, "PCFY3": 0.4, "PCMZ1": 0.0},
    "CONTACT_PATCH": {"Q_RA1": 0.55, "Q_RA2": 1.2, "Q_RB1": 1.1, "Q_RB2": -0.9},
    "VERTICAL": {"Q_RE0": 1.002, "Q_V1": 0.0007, "Q_V2": 0.04, "Q_FZ2": 12.0, "Q_FCX": 0.1, "Q_FCY": 0.2,
                 "PFZ1": 0.7, "BREFF": 8.0, "DREFF": 0.25, "FREFF": 0.07, "BOTTOM_OFFST": 0.01,
                 "BOTTOM_STIFF": 5e6},
}
MF62 = {"VERTICAL": {"Q_FCY2": -0.5, "Q_CAM1": 80.0, "Q_CAM2": 200.0, "Q_CAM3": 0.5, "Q_FYS1": -2000.0,
                     "Q_FYS2": 3000.0, "Q_FYS3": 1500.0}}
DROP = MF52_ONLY | {"IP", "IP_NOM", "BOTTOMING_RADIUS", "DYNAMIC_STIFFNESS", "DYNAMIC_DAMPING", "LKG", "LCZ",
                    "LIP", "PTX4", "QPX1", "PTY3", "QPZ1", "QPZ2", "PROPERTY_FILE_FORMAT"}
ORDER = ["MDI_HEADER", "UNITS", "MODEL", "DIMENSION", "OPERATING_CONDITIONS", "INERTIA", "VERTICAL", "STRUCTURAL",
         "CONTACT_PATCH", "INFLATION_PRESSURE_RANGE", "VERTICAL_FORCE_RANGE", "LONG_SLIP_RANGE", "SLIP_ANGLE_RANGE",
         "INCLINATION_ANGLE_RANGE", "SCALING_COEFFICIENTS", "LONGITUDINAL_COEFFICIENTS", "OVERTURNING_COEFFICIENTS",
         "LATERAL_COEFFICIENTS", "ROLLING_COEFFICIENTS", "ALIGNING_COEFFICIENTS", "TURNSLIP_COEFFICIENTS"]


def sections(fittyp: int) -> dict[str, dict[str, object]]:
    base = read_tir(tire_path("CityBus_Pac02Tire.tir")).sections
    out: dict[str, dict[str, object]] = {"MDI_HEADER": {"FILE_TYPE": "tir", "FILE_VERSION": 3.0, "FILE_FORMAT": "ASCII"}}
    for name, entries in base.items():
        kept = {k: v for k, v in entries.items() if k not in DROP}
        if kept and name not in ("TIRE_CONDITIONS",):
            out.setdefault(name, {}).update(kept)
    out["MODEL"] = {"FITTYP": float(fittyp), "TYRESIDE": "LEFT", "LONGVL": 16.7, "VXLOW": 1.0, "USE_MODE": 14.0,
                    "PROPERTY_FILE_FORMAT": "USER"}
    for extra in (MF6, MF62) if fittyp == 62 else (MF6,):
        for name, entries in extra.items():
            out.setdefault(name, {}).update(entries)
    return out


def write(path: Path, fittyp: int, newline: str) -> None:
    secs = sections(fittyp)
    lines = [f"! city-bus tyre, MF {fittyp / 10:.1f}: SYNTHETIC (not measured), written by tests/data/tires/make_test_tires.py",
             "! force coefficients of CityBus_Pac02Tire.tir (Project Chrono, BSD-3, LICENSE-chrono); MF 6 terms chosen"]
    for name in ORDER + [n for n in secs if n not in ORDER]:
        if name not in secs:
            continue
        lines += [f"${'-' * 60}{name.lower()}", f"[{name}]"]
        for key, value in secs[name].items():
            text = f"'{value}'" if isinstance(value, str) else f"{value:.10g}"
            lines.append(f"{key:<25s}\t = {text:<16s}\t $")
    path.write_bytes((newline.join(lines) + newline).encode())


if __name__ == "__main__":
    write(HERE / "bus_mf61.tir", 61, "\n")
    write(HERE / "bus_mf62.tir", 62, "\r\n")
    for name in ("bus_mf61.tir", "bus_mf62.tir"):
        tir = read_tir(HERE / name)
        print(name, tir.version_label, "unknown:", tir.unknown)
