"""The ``tractionosc`` command. It parses arguments, calls the Python API and prints; no work of its own.

One module per verb group (``run``, ``rigs``, ``bus``, ``studies``, ``analysis``, ``recordings``, ``calibrate``,
``data``), each registering its commands on the apps of :mod:`.common`; :func:`.main.main` runs them. Every user
error (bad file, key, value or argument, and a solver failure the user's data causes) ends as one line on stderr,
``tractionosc: error: ...``, and exit status 2, never a traceback.
"""

from __future__ import annotations

# the verb groups register their commands on import, in the order `tractionosc --help` lists them
from . import run, rigs, bus, studies, analysis, recordings, calibrate, data  # noqa: F401,E401
from .common import app
from .main import main

__all__ = ["app", "main"]
