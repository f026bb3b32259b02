"""The compiled-code cache stamp: found from the sources, so it cannot go stale like a hand-kept list."""

from pathlib import Path

from tractionosc.codegen import source_stamp


def _tree(root: Path, files: dict[str, str]) -> Path:
    pkg = root / "tractionosc"
    for name, text in files.items():
        path = pkg / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    return pkg


def test_stamp_follows_module_level_imports_and_nothing_else(tmp_path):
    pkg = _tree(tmp_path, {
        "__init__.py": "from . import report\n",
        "report.py": "X = 1\n",
        "sub/__init__.py": "from .. import report\n",
        "sub/model.py": "from . import part\nfrom .layout import P\nfrom ..errors import E\n"
                        "def f():\n    from .. import report  # inside a function: not compiled code\n",
        "sub/part.py": "from .layout import P\n",
        "sub/layout.py": "P = 1\n",
        "errors.py": "class E(Exception): pass\n",
    })
    first = source_stamp("tractionosc.sub.model", pkg)
    (pkg / "report.py").write_text("X = 2\n")  # imported only inside a function and by __init__ files
    assert source_stamp("tractionosc.sub.model", pkg) == first
    (pkg / "sub" / "layout.py").write_text("P = 2\n")  # imported by an imported module
    second = source_stamp("tractionosc.sub.model", pkg)
    assert second != first
    (pkg / "errors.py").write_text("class E(ValueError): pass\n")  # a relative import two levels up
    assert source_stamp("tractionosc.sub.model", pkg) != second


def test_the_twin_stamp_covers_every_module_its_compiled_code_uses():
    """The former hand-kept list, and what it missed (the Magic Formula kernel)."""
    from tractionosc import codegen

    root = Path(codegen.__file__).parent
    seen, todo = set(), ["tractionosc.bus.plant", "tractionosc.bus.controllers.driver",
                         "tractionosc.bus.controllers.traction_control", "tractionosc.bus.controllers.powertrain"]
    while todo:
        name = todo.pop()
        if name not in seen:
            seen.add(name)
            todo += list(codegen._imports(codegen._module_file(name, root), name, root))
    former = {f"tractionosc.bus.{m}" for m in ("plant", "chassis", "suspension", "tire", "drive", "brakes",
                                               "road", "road_kernel", "layout")}
    # the kernel's shipped text; that it is what the formulas print is test_the_shipped_magic_formula_kernel...
    assert former <= seen and "tractionosc.laws.pacejka.mf_kernel" in seen
    assert not any(m.startswith(("tractionosc.report", "tractionosc.cli", "tractionosc.signals")) for m in seen)


def test_the_shipped_magic_formula_kernel_is_what_the_formulas_print():
    """laws/pacejka/mf_kernel.py is generated text kept in the package (no code generation at import); it must be
    what the SymPy formulas print today — regenerate with `python -m tractionosc.laws.pacejka.kernel`."""
    from tractionosc.laws.pacejka.kernel import SHIPPED, kernel_source

    assert SHIPPED.read_text() == kernel_source(), "run: python -m tractionosc.laws.pacejka.kernel"


def test_importing_the_twin_generates_and_writes_nothing(tmp_path):
    import os
    import subprocess
    import sys

    cache, numba_cache = tmp_path / "gen", tmp_path / "numba"
    cache.mkdir()
    numba_cache.mkdir()
    env = {**os.environ, "TRACTIONOSC_CACHE": str(cache), "NUMBA_CACHE_DIR": str(numba_cache)}
    code = "import tractionosc.bus.twin, tractionosc.bus.plant, tractionosc.cli\n"
    subprocess.run([sys.executable, "-c", code], env=env, check=True)
    # numba makes its (empty) cache folders when a cache=True function is decorated; no file is written
    assert not [f for f in cache.rglob("*") if f.is_file()] and not [f for f in numba_cache.rglob("*") if f.is_file()]


def test_the_shipped_mf6_kernel_is_what_the_equations_print():
    """laws/pacejka/mf6_kernel.py is generated text kept in the package; two of its variants (an MF 6.x combined
    one, an MF 5.2 pure one with turn slip) and the vertical model must be what laws/pacejka/steady_state.py
    prints today (the whole module takes ~100 s to print: `python -m tractionosc.laws.pacejka.kernel6`)."""
    from tractionosc.laws.pacejka import kernel6
    from tractionosc.laws.pacejka.steady_state import Modes

    shipped = kernel6.SHIPPED.read_text()
    for fittyp, modes in ((61.0, Modes(combined=True)), (6.0, Modes(combined=False, turn_slip=True))):
        assert kernel6.variant_source(fittyp, modes) in shipped, "run: python -m tractionosc.laws.pacejka.kernel6"
    assert kernel6.vertical_source() in shipped
    assert shipped.count("\ndef points_") == 8
