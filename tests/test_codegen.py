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
    """The former hand-kept list, and what it missed (the Magic Formula formulas the kernel is made of)."""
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
    assert former <= seen and "tractionosc.laws.pacejka.formulas" in seen
    assert not any(m.startswith(("tractionosc.report", "tractionosc.cli", "tractionosc.signals")) for m in seen)
