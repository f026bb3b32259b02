"""The simulation engine: compiled solvers, events, exact stick-slip, results as xarray."""

from .engine import RunSettings, run, simulate
from .results import write_netcdf
from .solvers import SOLVERS, SolverError

__all__ = ["SOLVERS", "RunSettings", "SolverError", "run", "simulate", "write_netcdf"]
