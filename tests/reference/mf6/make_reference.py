"""Make the stored MFeval reference values of tests/test_mf6_reference.py.

Independent implementation: MFeval (Marco Furlan, BSD-3; the version with the LF/CRLF reader and the
secant MF 6.2 radius, 4.3.x), run unmodified under GNU Octave 7.3 (Debian's ``octave`` package) with the two
shims and the driver in ``octave/`` (``coder.extrinsic`` and ``contains`` do not exist in Octave; a function
named like the package shadows it). MFeval itself is not in this repository: point ``MFEVAL_DIR`` at a folder
holding its ``+mfeval`` package (Solver.m, readTIR.m) and run

    MFEVAL_DIR=/path/to/MFeval python tests/reference/mf6/make_reference.py

Each ``<tyre>_<useMode>.npz`` holds ``inputs`` (MFeval's inputsMF: Fz, kappa, alpha, gamma, phit, Vx[, P]),
``outputs`` (MFeval's 30 columns) and the provenance. useMode: 111 limit checks on, 211 off; the units digit
2 turns turn slip on. A file without FITTYP (PAC2002) is given FITTYP = 6, the MF 5.2 it is.
"""

from __future__ import annotations

import hashlib
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

HERE = Path(__file__).parent
ROOT = HERE.parents[2]
TYRES = {
    "bus_mf61": ROOT / "src/tractionosc/data/tires/bus_mf61.tir",
    "bus_mf62": ROOT / "src/tractionosc/data/tires/bus_mf62.tir",
    "CityBus_Pac02Tire": ROOT / "src/tractionosc/data/tires/CityBus_Pac02Tire.tir",
    "mf_185_80R14": ROOT / "src/tractionosc/data/tires/mf_185_80R14.tir",
}
# not 335_65R22_5_G275MSA_95psi.tir: MFeval's readTIR stops on its lines without "=" outside [SHAPE]
# ("temp_equal(1): out of bound"); this package reads it (tests/test_pacejka.py)
MODES = {"bus_mf61": (111, 211, 112, 212), "bus_mf62": (111, 211, 112, 212)}
#: MFeval's output columns (1-based in its documentation) that the tests compare, by our output name
COLUMNS = {"fx": 0, "fy": 1, "mx": 3, "my": 4, "mz": 5, "effective_radius": 12, "deflection": 13,
           "contact_length": 14, "trail": 15, "mu_x": 16, "mu_y": 17, "omega": 18, "loaded_radius": 19,
           "contact_width": 20, "residual_moment": 21, "vertical_stiffness": 24, "kya": 25, "sigma_x": 26,
           "sigma_y": 27, "kxk": 29}


def grid(fnom: float, mf6: bool) -> np.ndarray:
    """Loads 0.2–1.5 F_z0, slip −0.5…0.6, slip angle −0.3…0.12 rad, camber −1.7…3°, V_x 16.7 m/s;
    MF 6.x also pressure nominal and +20 % and turn slip 0, 0.01 and −0.05 1/m."""
    rows = []
    for fz in (0.2 * fnom, 0.6 * fnom, fnom, 1.5 * fnom):
        for k in (-0.5, -0.1, -0.02, 0.0, 0.03, 0.15, 0.6):
            for a in (-0.3, -0.05, 0.0, 0.02, 0.12):
                for g in (0.0, 0.02, 0.0524, -0.03):
                    if not mf6:
                        rows.append((fz, k, a, g, 0.0, 16.7))
                        continue
                    for p in (800000.0, 960000.0):
                        for phit in (0.0, 0.01, -0.05):
                            rows.append((fz, k, a, g, phit, 16.7, p))
    return np.array(rows)


def run(mfeval: Path, tir: Path, inputs: np.ndarray, use_mode: int, fittyp: int) -> np.ndarray:
    with tempfile.TemporaryDirectory() as tmp:
        src, dst = Path(tmp) / "in.csv", Path(tmp) / "out.csv"
        np.savetxt(src, inputs, delimiter=",", fmt="%.17g")
        script = (f"addpath('{HERE / 'octave'}'); addpath('{mfeval}'); "
                  f"ref_run('{tir}', '{src}', '{dst}', {use_mode}, {fittyp})")
        subprocess.run(["octave", "--no-gui", "-q", "--eval", script], check=True, capture_output=True)
        return np.loadtxt(dst, delimiter=",")


def main() -> None:
    mfeval = Path(os.environ.get("MFEVAL_DIR", ""))
    solver = mfeval / "+mfeval" / "Solver.m"
    if not solver.exists():
        sys.exit("set MFEVAL_DIR to a folder holding MFeval's +mfeval package")
    from tractionosc.laws import MagicFormulaTire

    octave = subprocess.run(["octave", "--version"], capture_output=True, text=True).stdout.splitlines()[0]
    for name, tir in TYRES.items():
        tire = MagicFormulaTire(tir)
        mf6 = tire.fittyp in (61, 62)
        inputs = grid(tire.nominal_load, mf6)
        for mode in MODES.get(name, (111, 211)):
            out = run(mfeval, tir, inputs, mode, 0 if mf6 else 6)
            np.savez_compressed(HERE / f"{name}_{mode}.npz", inputs=inputs, outputs=out,
                                provenance=np.array(f"MFeval Solver.m md5 {hashlib.md5(solver.read_bytes()).hexdigest()}, "
                                                    f"{octave}, useMode {mode}, {tir.name}"))
            print(name, mode, out.shape)


if __name__ == "__main__":
    main()
