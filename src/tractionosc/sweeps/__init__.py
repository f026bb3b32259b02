"""Sweeps and design maps: studies of a bus scenario or run file over cases, on local processes or Dask, into a
store that loses nothing (see :mod:`.study`, :mod:`.executors`, :mod:`.store`, :mod:`.maps`)."""

from .run import run_study
from .study import Study, bus_study, evaluate_case, run_file_study

__all__ = ["Study", "bus_study", "evaluate_case", "run_file_study", "run_study"]
