"""tractionosc: friction-induced auto-oscillations in per-wheel electric traction drives.

Public surface (everything else is internal)::

    from tractionosc import make_law, MagicFormulaTire, load_parameters, parse_expression, run_reproduce
"""

from importlib.metadata import PackageNotFoundError, version as _version

try:
    __version__ = _version("tractionosc")
except PackageNotFoundError:  # running from a source tree without installation
    __version__ = "0.0.0+unknown"

# Lazy (PEP 562): `import tractionosc` costs nothing, so that the command line installs its signal
# handlers (tractionosc.console) before SymPy and numba are imported, and a library user pays only
# for what they use.
_EXPORTS = {
    "LawDomainError": "errors", "TractionoscError": "errors", "UserInputError": "errors",
    "LAWS": "laws", "Law": "laws", "MagicFormulaTire": "laws", "make_law": "laws", "read_tir": "laws",
    "load_parameters": "params", "parse_expression": "symbolic",
}


def __getattr__(name: str):
    if name in _EXPORTS:
        from importlib import import_module

        value = getattr(import_module(f".{_EXPORTS[name]}", __name__), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def run_reproduce(*args, **kwargs):
    """Run the main job (see :func:`tractionosc.reproduce.run_reproduce`)."""
    from .reproduce import run_reproduce as _run

    return _run(*args, **kwargs)


__all__ = ["LAWS", "Law", "LawDomainError", "MagicFormulaTire", "TractionoscError", "UserInputError",
           "__version__", "load_parameters", "make_law", "parse_expression", "read_tir", "run_reproduce"]
