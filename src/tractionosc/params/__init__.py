"""Parameter files: schemas, TOML loading with units and sources, shipped presets."""

from .loader import ParameterSet, build_parameters, load_parameters, preset_names, read_toml
from .schema import BusParameters

__all__ = ["BusParameters", "ParameterSet", "build_parameters", "load_parameters", "preset_names", "read_toml"]
