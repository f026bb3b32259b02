"""tractionosc: friction-induced auto-oscillations in per-wheel electric traction drives.

Public surface (everything else is internal)::

    from tractionosc import make_law, MagicFormulaTire, load_parameters, parse_expression, run_reproduce
"""

from importlib.metadata import PackageNotFoundError, version as _version

try:
    __version__ = _version("tractionosc")
except PackageNotFoundError:  # running from a source tree without installation
    __version__ = "0.0.0+unknown"

from .errors import LawDomainError, TractionoscError, UserInputError
from .laws import LAWS, Law, MagicFormulaTire, make_law, read_tir
from .params import load_parameters
from .symbolic import parse_expression


def run_reproduce(*args, **kwargs):
    """Run the main job (see :func:`tractionosc.reproduce.run_reproduce`)."""
    from .reproduce import run_reproduce as _run

    return _run(*args, **kwargs)


__all__ = ["LAWS", "Law", "LawDomainError", "MagicFormulaTire", "TractionoscError", "UserInputError",
           "__version__", "load_parameters", "make_law", "parse_expression", "read_tir", "run_reproduce"]
