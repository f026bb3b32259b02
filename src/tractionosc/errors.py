"""Errors a user can cause, carrying where the bad input came from.

Every error raised because of something a user wrote (a file, a key, a CLI value) is a
:class:`UserInputError`. The CLI turns it into one line on stderr and exit status 2; the API lets
it propagate so that callers can catch it. Anything else is a bug and keeps its traceback.
"""

from __future__ import annotations

#: The longest error line, characters: a message that quotes a user's value (a 10⁶-element array, a long
#: chain of file names) is cut in each of its parts, so that the line still names the file, the key and
#: what is allowed.
MAX_PART = 500


def _cut(text: str, limit: int = MAX_PART) -> str:
    text = " ".join(str(text).split())
    return text if len(text) <= limit else text[:limit - 25] + f" … ({len(text):,} characters)"


class TractionoscError(Exception):
    """Base of every error raised on purpose by tractionosc."""


class UserInputError(TractionoscError, ValueError):
    """Bad input: names the source (file, key or argument) and what is allowed.

    ``source`` is a file path or argument name, ``field`` the dotted key or column, ``allowed`` a
    short statement of the allowed values or range.
    """

    def __init__(self, message: str, *, source: str | None = None, field: str | None = None,
                 allowed: str | None = None) -> None:
        self.message = message
        self.source = source
        self.field = field
        self.allowed = allowed
        super().__init__(self.one_line())

    def one_line(self) -> str:
        where = ""
        source, field = (_cut(x) if x else x for x in (self.source, self.field))
        if source and field:
            where = f"{source}: {field}: "
        elif source:
            where = f"{source}: "
        elif field:
            where = f"{field}: "
        text = f"{where}{_cut(self.message, 3 * MAX_PART)}"
        if self.allowed:
            text += f" (allowed: {_cut(self.allowed)})"
        return " ".join(text.split())


class AnalysisError(TractionoscError):
    """An analysis could not be carried out (no equilibrium found, singular point...)."""


class SolverError(TractionoscError):
    """The integration failed; the message says where and why (raised by :mod:`tractionosc.simulate.solvers`;
    defined here so that the command line can catch it without importing the engine)."""


class LawDomainError(UserInputError):
    """A law's parameters violate its validity condition (e.g. V21 < V22 < sqrt(5) V21)."""
