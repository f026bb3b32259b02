"""Every TOML file a user gives is parsed here, with one bound on nesting and one on array length.

``tomllib`` parses nested inline arrays and tables by recursion, and every reader after it walks the
data recursively too (provenance, units, merging): a file nested a few thousand levels deep made about
twenty entry points end in ``RecursionError``. No file of tractionosc's needs more than a handful of
levels or a list longer than a sweep's largest grid, so both are refused when the file is read, before
any reader sees the data, with one line naming the file and the key.
"""

from __future__ import annotations

import tomllib
from typing import Any

from .errors import UserInputError

#: Deepest nesting of tables and arrays a file may have (the deepest shipped file: 4).
MAX_DEPTH = 32
#: Longest array (a sweep's grid of 100,000 cases is the largest list a file holds).
MAX_ARRAY = 100_000


def check_structure(data: Any, source: str) -> None:
    """Walk ``data`` without recursion; refuse nesting beyond :data:`MAX_DEPTH`, arrays beyond :data:`MAX_ARRAY`."""
    stack: list[tuple[Any, int, str]] = [(data, 0, "")]
    while stack:
        value, depth, key = stack.pop()
        if isinstance(value, dict):
            children = ((v, f"{key}.{k}" if key else str(k)) for k, v in value.items())
        elif isinstance(value, list):
            if len(value) > MAX_ARRAY:
                raise UserInputError(f"an array of {len(value):,} values", source=source, field=key or None,
                                     allowed=f"at most {MAX_ARRAY:,}")
            children = ((v, f"{key}[{i}]") for i, v in enumerate(value))
        else:
            continue
        if depth >= MAX_DEPTH:
            raise UserInputError(f"nested more than {MAX_DEPTH} levels deep", source=source, field=key or None,
                                 allowed=f"at most {MAX_DEPTH} levels of tables and arrays")
        stack.extend((v, depth + 1, k) for v, k in children)


def parse_toml(text: str, source: str) -> dict[str, Any]:
    """``text`` parsed and bounded (see the module docstring); every problem one :class:`UserInputError`."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise UserInputError(f"TOML syntax error: {exc}", source=source) from None
    except RecursionError:  # inline arrays or tables nested past the interpreter's stack
        raise UserInputError(f"nested more than {MAX_DEPTH} levels deep", source=source,
                             allowed=f"at most {MAX_DEPTH} levels of tables and arrays") from None
    check_structure(data, source)
    return data
