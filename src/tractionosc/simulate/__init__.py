"""The simulation engine: compiled solvers, events, exact stick-slip, results as xarray."""

from .engine import RunSettings, run, simulate
from .results import write_netcdf
from .solvers import SolverError, solver_names

__all__ = ["RunSettings", "SolverError", "run", "simulate", "solver_names", "write_netcdf"]
