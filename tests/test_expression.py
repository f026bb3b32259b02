"""The safe expression parser: valid input gives the right SymPy tree, hostile input a clear refusal."""

import math

import pytest
import sympy as sp

from tractionosc.errors import UserInputError
from tractionosc.symbolic import parse_expression

NAMES = ["v", "a", "b"]


@pytest.mark.parametrize("text, value", [
    ("a + b*v", 1 + 2 * 3),
    ("a - b / v", 1 - 2 / 3),
    ("-v**2 + +a", -9 + 1),
    ("(a + b) * (v - a)", 3 * 2),
    ("sin(v) + cos(a) + tan(b)", math.sin(3) + math.cos(1) + math.tan(2)),
    ("exp(a) * log(b) / sqrt(v)", math.exp(1) * math.log(2) / math.sqrt(3)),
    ("abs(a - v) + sign(a - v) + tanh(b)", 2 - 1 + math.tanh(2)),
    ("atan(v) + atan2(a, b)", math.atan(3) + math.atan2(1, 2)),
    ("min(a, b, v) + max(a, b)", 1 + 2),
    ("2.5e-1 * pi", 0.25 * math.pi),
    ("v**-2", 1 / 9),
])
def test_valid_expressions_evaluate(text, value):
    parsed = parse_expression(text, NAMES)
    s = parsed.symbols
    got = float(parsed.expr.subs({s["v"]: 3, s["a"]: 1, s["b"]: 2}))
    assert got == pytest.approx(value, rel=1e-12)


def test_result_is_differentiable_sympy():
    parsed = parse_expression("a*v**3", NAMES)
    v = parsed.symbols["v"]
    assert sp.diff(parsed.expr, v, 3) == 6 * parsed.symbols["a"]


HOSTILE = [
    "__import__('os').system('echo pwned')",
    "().__class__.__bases__[0].__subclasses__()",
    "v.__class__",
    "a.real",
    "open('/etc/passwd')",
    "eval('1+1')",
    "exec('x=1')",
    "getattr(v, 'x')",
    "lambda x: x",
    "[x for x in range(10)]",
    "(x for x in (1,))",
    "{1: 2}",
    "'string'",
    "b'bytes'",
    "f'{v}'",
    "v if a else b",
    "a < b",
    "a and b",
    "not a",
    "v[0]",
    "(a, b)",
    "[a]",
    "a % b",
    "a // b",
    "a ^ b",
    "a @ b",
    "~a",
    "sin(v, a)",
    "sin(x=v)",
    "min(*[a, b])",
    "unknown(v)",
    "w + 1",
    "__builtins__",
    "1j * v",
    "None",
    "True + v",
    "(a := 3)",
    "9**9**9**9",
    "10**100000",
    "1/0",
    "0**-1",
    "v" + "+v" * 2000,
    "(" * 500 + "v" + ")" * 500,
    "",
    "   ",
    "a +",
    "print",
    "v; import os",
    "import os",
    "sp.sin(v)",
    "log(v).evalf()",
]


@pytest.mark.parametrize("text", HOSTILE)
def test_hostile_inputs_are_refused_with_a_clear_message(text):
    with pytest.raises(UserInputError) as info:
        parse_expression(text, NAMES, source="law.toml", field_name="friction.kinetic")
    message = info.value.one_line()
    assert message.startswith("law.toml: friction.kinetic: ")
    assert "\n" not in message
    assert len(message) < 600


def test_declared_names_must_be_identifiers():
    for bad in ["1v", "__x", "sin", "pi", "lambda", "a b"]:
        with pytest.raises(UserInputError):
            parse_expression("1", [bad])


def test_non_string_input_refused():
    with pytest.raises(UserInputError):
        parse_expression(42, NAMES)  # type: ignore[arg-type]
