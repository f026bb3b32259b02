"""Pacejka Magic Formula: ``.tir`` reader, MF 5.2 / PAC2002 equations, tyre object and friction law."""

from .magic_formula import MagicFormulaTire, Pacejka
from .tir import TirFile, read_tir

__all__ = ["MagicFormulaTire", "Pacejka", "TirFile", "read_tir"]
