"""SymPy helpers: the safe expression parser and the generic math namespaces laws are written in."""

from .expression import ParsedExpression, parse_expression
from .namespaces import NUMPY, SYMPY

__all__ = ["NUMPY", "SYMPY", "ParsedExpression", "parse_expression"]
