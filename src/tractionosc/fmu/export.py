"""``tractionosc export-fmu``: a run file or system file as an FMI 2.0 FMU compiled to native code.

The FMU holds ``modelDescription.xml`` (:mod:`.description`), the shared library built by the machine's C
compiler from the generated C (:mod:`.ccode`) and :file:`runtime.c` in ``binaries/<platform>/``, and the C
sources with the FMI headers and their licence in ``sources/`` so that it can be rebuilt for another platform.
Where the FMU runs, nothing but the C library and libm is needed.

The stick-slip switch: a run file with ``stick_slip = "exact"`` (the default) and a law with stiction
exports the engine's exact switch as state events (two event indicators; ``stuck`` an Integer output), so
the FMU's trajectory is the engine's, with no regularisation; ``stick_slip = "regularised"`` exports the
smooth law and no switch (stiff where ε is small: the importer's solver pays for it, not accuracy). Measured
agreement and cost: ``docs/validation.md``, "FMU export".
"""

from __future__ import annotations

import dataclasses
import hashlib
import os
import platform
import re
import shutil
import subprocess
import tempfile
import uuid
import zipfile
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

from ..errors import UserInputError
from ..io_utils import atomic_path, check_output
from .ccode import model_source
from .description import model_description

HEADERS = ("fmi2Functions.h", "fmi2FunctionTypes.h", "fmi2TypesPlatform.h")


def fmi_platform() -> str:
    """The FMI 2.0 binaries folder of this machine (``linux64``, ``win64``, ``darwin64``; else ``<arch>-<os>``)."""
    system, machine = platform.system().lower(), platform.machine().lower()
    bits = "64" if machine in ("x86_64", "amd64") else "32" if machine in ("i386", "i686", "x86") else None
    names = {"linux": "linux", "windows": "win", "darwin": "darwin"}
    if bits and system in names:
        return f"{names[system]}{bits}"
    return f"{machine}-{system}"


def compiler() -> str:
    """The C compiler: ``$CC``, else ``cc``/``gcc``/``clang`` on the PATH."""
    named = os.environ.get("CC")
    found = shutil.which(named) if named else (shutil.which("cc") or shutil.which("gcc") or shutil.which("clang"))
    if not found:
        raise UserInputError("no C compiler found to build the FMU's binary" + (f" (CC={named!r})" if named else ""),
                             field="CC", allowed="a C99 compiler on the PATH (Debian: apt-get install gcc) or CC=...")
    return found


def identifier_of(name: str) -> str:
    """A C identifier for the model (the FMU's ``modelIdentifier`` and library name)."""
    ident = re.sub(r"[^A-Za-z0-9_]", "_", name, flags=re.ASCII).strip("_")[:64] or "model"  # ASCII: C and file names
    return ident if not ident[0].isdigit() else f"m_{ident}"


@dataclass(frozen=True)
class ExportResult:
    """What was written."""

    path: Path
    identifier: str
    platform: str
    exact: bool
    states: tuple[str, ...]
    outputs: tuple[str, ...]
    parameters: tuple[str, ...]
    event_indicators: int
    library_bytes: int

    def summary(self) -> dict[str, Any]:
        """The JSON summary of ``export-fmu --json``."""
        return {"out": str(self.path), "model_identifier": self.identifier, "platform": self.platform,
                "fmi_version": "2.0", "interfaces": ["ModelExchange", "CoSimulation"],
                "stick_slip": "exact (state events)" if self.exact else "smooth law", "states": list(self.states),
                "outputs": list(self.outputs) + (["stuck"] if self.exact else []), "parameters": list(self.parameters),
                "event_indicators": self.event_indicators, "library_bytes": self.library_bytes}


def export_fmu(config: str | Path, out: str | Path) -> ExportResult:
    """Export the model of run or system file ``config`` to ``out`` (``.fmu``); nothing is written on failure."""
    from .. import __version__
    from ..simulate.config import load_simulation

    out = check_output(out, suffixes=(".fmu",))
    cfg = load_simulation(config)
    model, settings = cfg.model, cfg.settings
    exact = model.has_stiction and settings.stick_slip == "exact"
    x0 = model.initial_vector(cfg.initial, source=cfg.source)
    p0 = model.parameter_vector()
    ident = identifier_of(model.name)
    gen = model_source(model, exact=exact, guid="", x0=x0, p0=p0)
    # the GUID is the hash of the source without it, then written into the source's one #define of it
    guid = "{" + str(uuid.UUID(hashlib.md5(gen.source.encode()).hexdigest())) + "}"
    gen = dataclasses.replace(gen, source=gen.source.replace('#define MODEL_GUID ""', f'#define MODEL_GUID "{guid}"', 1))
    n_indicators = (2 if exact else 0) + gen.n_events
    xml = model_description(model, identifier=ident, guid=guid, x0=x0, p0=p0, exact=exact, n_indicators=n_indicators,
                            t_end=settings.t_end, tolerance=settings.rtol, step=1.0 / settings.sample_rate,
                            tool=f"tractionosc {__version__}")
    plat = fmi_platform()
    suffix = {"win": ".dll", "dar": ".dylib"}.get(plat[:3], ".so")
    package = resources.files("tractionosc.fmu")
    with tempfile.TemporaryDirectory(prefix="tractionosc-fmu-") as tmp:
        build = Path(tmp)
        (build / "model.c").write_text(gen.source, encoding="utf-8")
        (build / "runtime.c").write_bytes(package.joinpath("runtime.c").read_bytes())
        for name in HEADERS + ("LICENSE.txt",):
            (build / name).write_bytes(package.joinpath("include", name).read_bytes())
        library = build / f"{ident}{suffix}"
        cmd = [compiler(), "-shared", "-fPIC", "-O2", "-std=c99", "-fvisibility=default", f"-I{build}",
               "-o", str(library), str(build / "model.c"), "-lm"]
        proc = subprocess.run(cmd, capture_output=True, text=True)
        if proc.returncode != 0:
            first = next((l for l in proc.stderr.splitlines() if "error" in l), proc.stderr.strip()[:300])
            raise UserInputError(f"the C compiler {cmd[0]!r} failed on the generated model: {first}", field="CC",
                                 allowed="a C99 compiler (gcc or clang)")
        with atomic_path(out) as tmp_out:
            with zipfile.ZipFile(tmp_out, "w", zipfile.ZIP_DEFLATED) as z:
                z.writestr("modelDescription.xml", xml)
                z.write(library, f"binaries/{plat}/{library.name}")
                for name in ("model.c", "runtime.c", *HEADERS, "LICENSE.txt"):
                    z.write(build / name, f"sources/{name}")
        size = library.stat().st_size
    return ExportResult(path=Path(out), identifier=ident, platform=plat, exact=exact, states=model.state_names,
                        outputs=tuple(o.name for o in model.outputs), parameters=model.parameter_names,
                        event_indicators=n_indicators, library_bytes=size)
