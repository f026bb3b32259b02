"""Models: symbolic definitions (one per model) and their generated compiled forms."""

from .base import CompiledModel, Contact, EventSpec, OutputSpec, StateSpec, SymbolicModel
from .oscillators import belt_oscillator, drive_model, locked_wheel

__all__ = ["CompiledModel", "Contact", "EventSpec", "OutputSpec", "StateSpec", "SymbolicModel",
           "belt_oscillator", "drive_model", "locked_wheel"]
