"""FMI 2.0 export (Model Exchange and Co-Simulation, native code) of the oscillator and user-system models."""

from .export import ExportResult, export_fmu

__all__ = ["ExportResult", "export_fmu"]
