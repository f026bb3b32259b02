"""Sweeps and design maps: studies of a bus scenario, run file or sweep file over cases, on local processes or
Dask, into a store that loses nothing or into one table (see :mod:`.study`, :mod:`.executors`, :mod:`.store`,
:mod:`.table`, :mod:`.maps`)."""

from .run import run_study, run_sweep, run_to_table
from .study import Study, bus_study, evaluate_case, run_file_study
from .table import export_table, read_summary

__all__ = ["Study", "bus_study", "evaluate_case", "export_table", "read_summary", "run_file_study", "run_study",
           "run_sweep", "run_to_table"]
