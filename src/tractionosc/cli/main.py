"""The entry point: run the app; user errors and solver failures become one line and exit status 2."""

from __future__ import annotations

import sys
from typing import Optional

import typer

from typer.exceptions import TyperException

from ..errors import AnalysisError, UserInputError
from .common import app


def _interrupt_in(exc: BaseException) -> BaseException | None:
    """The KeyboardInterrupt or Terminated in ``exc``'s chain of causes, if there is one."""
    from ..interrupts import Terminated

    seen = set()
    while exc is not None and id(exc) not in seen:
        if isinstance(exc, (KeyboardInterrupt, Terminated)):
            return exc
        seen.add(id(exc))
        exc = exc.__cause__ or exc.__context__
    return None


def main(argv: Optional[list[str]] = None) -> int:
    """Entry point: run the app; user errors and solver failures become one line and exit status 2;
    Ctrl-C exits 130, SIGTERM 143, each after removing any temporary file."""
    import signal
    import threading

    from ..interrupts import Terminated, ended_by, raise_terminated, report
    from ..errors import SolverError

    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGTERM, raise_terminated)
    # numpy's overflow and invalid-value warnings are lines on stderr before the one line of a refusal (a user's
    # system overflowing on its way to "no equilibrium"): every result is checked for finiteness instead
    import warnings

    warnings.filterwarnings("ignore", category=RuntimeWarning)
    try:  # noqa: SIM105
        result = app(args=argv, prog_name="tractionosc", standalone_mode=False)
        if result == 130:  # typer returns Ctrl-C as 130 (no command of ours returns a number)
            report("interrupted")
        return int(result) if isinstance(result, int) else 0
    except typer.Exit as exc:
        return exc.exit_code
    except typer.Abort:
        typer.echo("tractionosc: aborted", err=True)
        return 130
    except TyperException as exc:  # usage errors: unknown option, bad value, missing argument
        if type(exc).__name__ == "NoArgsIsHelpError":  # a group called bare: show its help (typer tests by name too)
            typer.echo(exc.format_message())
            return 0
        typer.echo(f"tractionosc: error: {' '.join(exc.format_message().split())}", err=True)
        return 2
    except UserInputError as exc:
        typer.echo(f"tractionosc: error: {exc.one_line()}", err=True)
        return 2
    except AnalysisError as exc:  # no equilibrium, a singular point: the user's system or guess
        typer.echo(f"tractionosc: error: analysis failed: {' '.join(str(exc).split())}", err=True)
        return 2
    except SolverError as exc:  # from the user's data (parameters, equations, limits): a user error too
        typer.echo(f"tractionosc: error: solver failed: {' '.join(str(exc).split())}", err=True)
        return 2
    except (KeyboardInterrupt, Terminated) as exc:
        return ended_by(exc)
    except SystemError as exc:
        # a signal that arrives while numba-compiled code calls back into Python comes out wrapped as
        # "returned a result with an exception set": it is still the user's Ctrl-C or SIGTERM
        cause = _interrupt_in(exc)
        if cause is None:
            raise
        return ended_by(cause)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
