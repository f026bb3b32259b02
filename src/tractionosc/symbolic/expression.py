"""Safe parser for user expressions (friction laws written in a file, later user ODE systems).

The text is parsed by :func:`ast.parse` in ``eval`` mode and the tree is walked with a whitelist;
each allowed node is turned into the corresponding SymPy object directly. Nothing is ever passed to
``eval``, ``exec``, ``compile`` of user text, or ``sympy.sympify``.

Allowed: numbers (int, float), the names the caller declares (variables and parameters) plus ``pi``,
the operators ``+ - * / **`` (binary and unary ``+ -``), parentheses, and the functions
``sin cos tan exp log sqrt abs sign tanh atan atan2 min max`` (positional arguments only).
Refused with a message: attribute access, subscripts, any other call, keyword arguments, lambdas,
comprehensions, strings, comparisons, boolean operators, ``%``, ``//``, ``^`` (with a hint to use
``**``), unknown names, dunders, input longer than :data:`MAX_LENGTH` characters or deeper than
:data:`MAX_DEPTH`, and numeric powers with huge exponents (which would make SymPy compute giant
integers).
"""

from __future__ import annotations

import ast
import keyword
import math
import unicodedata
from dataclasses import dataclass, field
from typing import Iterable, Mapping

import sympy as sp

from ..errors import UserInputError

MAX_LENGTH = 2000
MAX_DEPTH = 60
MAX_NODES = 1000
MAX_NUMERIC_EXPONENT = 1000

#: function name → (SymPy constructor, allowed argument counts)
FUNCTIONS: dict[str, tuple[object, tuple[int, ...]]] = {
    "sin": (sp.sin, (1,)), "cos": (sp.cos, (1,)), "tan": (sp.tan, (1,)),
    "exp": (sp.exp, (1,)), "log": (sp.log, (1,)), "sqrt": (sp.sqrt, (1,)),
    "abs": (sp.Abs, (1,)), "sign": (sp.sign, (1,)), "tanh": (sp.tanh, (1,)),
    "atan": (sp.atan, (1,)), "atan2": (sp.atan2, (2,)),
    "min": (sp.Min, tuple(range(2, 9))), "max": (sp.Max, tuple(range(2, 9))),
}
CONSTANTS = {"pi": sp.pi}

_ALLOWED_SUMMARY = ("numbers, declared names, + - * / **, parentheses and the functions "
                    + " ".join(FUNCTIONS))

_BINOPS = {ast.Add: "+", ast.Sub: "-", ast.Mult: "*", ast.Div: "/", ast.Pow: "**"}
_REFUSED_BINOPS = {ast.Mod: "'%'", ast.FloorDiv: "'//'", ast.BitXor: "'^' (use ** for powers)",
                   ast.BitAnd: "'&'", ast.BitOr: "'|'", ast.LShift: "'<<'", ast.RShift: "'>>'",
                   ast.MatMult: "'@'"}


def check_name(name: str, *, what: str = "name", source: str | None = None) -> str:
    """Validate a user-chosen identifier (state, parameter or variable name).

    Python reads identifiers in Unicode normal form NFKC (``ｘ`` and ``x`` are one name to its parser, so an
    equation written with either reads the same state): a name not in that form is refused, so that two
    declared names can never be one name to the expression parser or to generated code."""
    if isinstance(name, str) and name.isidentifier() and unicodedata.normalize("NFKC", name) != name:
        raise UserInputError(f"{what} {name!r} reads as {unicodedata.normalize('NFKC', name)!r} in expressions "
                             "(Unicode NFKC)", source=source, allowed="the name in that form")
    if (not isinstance(name, str) or not name.isidentifier() or keyword.iskeyword(name)
            or name.startswith("_") or name in FUNCTIONS or name in CONSTANTS or len(name) > 64):
        raise UserInputError(
            f"{what} {name!r} is not a valid identifier", source=source,
            allowed="letters, digits and '_', starting with a letter, at most 64 characters, "
                    "not a function name or 'pi'")
    return name


@dataclass(frozen=True)
class ParsedExpression:
    """A user expression turned into SymPy, with the names it uses."""

    text: str
    expr: sp.Expr
    symbols: Mapping[str, sp.Symbol] = field(repr=False)

    @property
    def names_used(self) -> frozenset[str]:
        return frozenset(s.name for s in self.expr.free_symbols)


def parse_expression(text: str, names: Iterable[str], *, source: str | None = None,
                     field_name: str | None = None,
                     symbols: Mapping[str, sp.Symbol] | None = None) -> ParsedExpression:
    """Parse ``text`` into a SymPy expression over the declared ``names``.

    ``symbols`` may supply the SymPy symbols to use for some names (so that the caller's symbols,
    with their assumptions, appear in the result); the others get plain real symbols.
    Raises :class:`UserInputError` naming ``source`` and ``field_name`` for anything not allowed.
    """
    def fail(message: str, node: ast.AST | None = None) -> UserInputError:
        where = f" at column {node.col_offset + 1}" if node is not None and hasattr(node, "col_offset") else ""
        return UserInputError(f"expression {_clip(text)!r}: {message}{where}", source=source,
                              field=field_name, allowed=_ALLOWED_SUMMARY)

    if not isinstance(text, str):
        raise UserInputError(f"expected an expression string, got {type(text).__name__}",
                             source=source, field=field_name)
    if len(text) > MAX_LENGTH:
        raise fail(f"longer than {MAX_LENGTH} characters")
    if not text.strip():
        raise fail("empty expression")
    declared = {check_name(n, source=source) for n in names}
    table = dict(symbols or {})
    for n in declared:
        table.setdefault(n, sp.Symbol(n, real=True))
    try:
        tree = ast.parse(text.strip(), mode="eval")
    except SyntaxError as exc:
        raise fail(f"syntax error ({exc.msg})") from None
    except (MemoryError, RecursionError, ValueError):
        raise fail("too deeply nested or malformed") from None

    count = 0

    def build(node: ast.AST, depth: int) -> sp.Expr:
        nonlocal count
        count += 1
        if count > MAX_NODES:
            raise fail(f"more than {MAX_NODES} elements")
        if depth > MAX_DEPTH:
            raise fail(f"nested deeper than {MAX_DEPTH}")
        if isinstance(node, ast.Expression):
            return build(node.body, depth + 1)
        if isinstance(node, ast.Constant):
            value = node.value
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise fail(f"{type(value).__name__} literals are not allowed", node)
            if isinstance(value, int):
                return sp.Integer(value) if abs(value) <= 10**15 else sp.Float(value)
            return sp.Float(value)
        if isinstance(node, ast.Name):
            if node.id in table:
                return table[node.id]
            if node.id in CONSTANTS:
                return CONSTANTS[node.id]
            if node.id.startswith("__"):
                raise fail(f"dunder name {node.id!r} is not allowed", node)
            known = ", ".join(sorted(declared)) or "none"
            raise fail(f"unknown name {node.id!r} (declared names: {known})", node)
        if isinstance(node, ast.UnaryOp):
            if isinstance(node.op, ast.USub):
                return -build(node.operand, depth + 1)
            if isinstance(node.op, ast.UAdd):
                return build(node.operand, depth + 1)
            raise fail(f"operator {type(node.op).__name__} is not allowed", node)
        if isinstance(node, ast.BinOp):
            op = type(node.op)
            if op in _REFUSED_BINOPS:
                raise fail(f"operator {_REFUSED_BINOPS[op]} is not allowed", node)
            if op not in _BINOPS:
                raise fail(f"operator {op.__name__} is not allowed", node)
            left = build(node.left, depth + 1)
            right = build(node.right, depth + 1)
            if op is ast.Add:
                return left + right
            if op is ast.Sub:
                return left - right
            if op is ast.Mult:
                return left * right
            if op is ast.Div:
                if right.is_number and right == 0:
                    raise fail("division by the constant zero", node)
                return left / right
            if right.is_number and (not right.is_finite or abs(complex(right)) > MAX_NUMERIC_EXPONENT):
                raise fail(f"numeric exponent larger than {MAX_NUMERIC_EXPONENT}", node)
            if left.is_number and left == 0 and right.is_number and right.is_negative:
                raise fail("zero raised to a negative power", node)
            return left ** right
        if isinstance(node, ast.Call):
            if not isinstance(node.func, ast.Name):
                raise fail("only calls of the whitelisted functions by name are allowed", node)
            name = node.func.id
            if name not in FUNCTIONS:
                raise fail(f"function {name!r} is not allowed", node)
            if node.keywords:
                raise fail("keyword arguments are not allowed", node)
            if any(isinstance(a, ast.Starred) for a in node.args):
                raise fail("starred arguments are not allowed", node)
            ctor, arities = FUNCTIONS[name]
            if len(node.args) not in arities:
                raise fail(f"{name}() takes {' or '.join(map(str, arities[:2]))}"
                           f"{'+' if len(arities) > 2 else ''} arguments, got {len(node.args)}", node)
            return ctor(*(build(a, depth + 1) for a in node.args))
        kind = {ast.Attribute: "attribute access", ast.Subscript: "subscripts", ast.Lambda: "lambdas",
                ast.ListComp: "comprehensions", ast.GeneratorExp: "comprehensions",
                ast.SetComp: "comprehensions", ast.DictComp: "comprehensions",
                ast.Compare: "comparisons", ast.BoolOp: "boolean operators", ast.IfExp: "conditional expressions",
                ast.JoinedStr: "strings", ast.NamedExpr: "assignments", ast.List: "lists",
                ast.Tuple: "tuples", ast.Dict: "dicts", ast.Set: "sets", ast.Await: "await",
                ast.Yield: "yield", ast.Starred: "starred expressions"}.get(type(node), type(node).__name__)
        raise fail(f"{kind} not allowed", node)

    expr = build(tree, 0)
    if not isinstance(expr, sp.Expr):
        raise fail("does not evaluate to a scalar expression")
    if expr.has(sp.zoo, sp.nan, sp.oo, -sp.oo):
        raise fail("evaluates to an infinite or undefined constant")
    # SymPy's floats have no overflow: 1e308*1e308 is a finite 1e616 to it, an infinite literal in C and in
    # every compiled evaluation
    if any(not math.isfinite(float(n)) for n in expr.atoms(sp.Number) if n.is_real):
        raise fail("holds a constant beyond the range of a double (about 1.8e308)")
    return ParsedExpression(text=text, expr=expr, symbols=table)


def _clip(text: str, limit: int = 60) -> str:
    text = " ".join(text.split())
    return text if len(text) <= limit else text[: limit - 3] + "..."
