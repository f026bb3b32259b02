"""What every verb group shares: the typer apps, the common help texts and the small parsing helpers."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any, List, Optional

import typer

from ..errors import UserInputError

app = typer.Typer(name="tractionosc", no_args_is_help=True, add_completion=False, pretty_exceptions_enable=False,
                  rich_markup_mode=None,
                  help="Predict, simulate, detect and suppress friction-induced auto-oscillations in per-wheel "
                       "electric traction drives (reference vehicle: an 18 t electric city bus).")
params_app = typer.Typer(no_args_is_help=True, help="Parameter presets and files.")
laws_app = typer.Typer(no_args_is_help=True, help="Friction and tyre laws of SPEC §2.")
tire_app = typer.Typer(no_args_is_help=True, help="Magic Formula tyres from .tir files.")
app.add_typer(params_app, name="params")
app.add_typer(laws_app, name="laws")
scenarios_app = typer.Typer(no_args_is_help=True, help="Scenarios of the bus digital twin (SPEC §6.1).")
rig_app = typer.Typer(no_args_is_help=True, help="One subsystem of the bus twin on its test rig, against its "
                      "known answer (measured, expected, relative error).")
app.add_typer(rig_app, name="rig")
app.add_typer(tire_app, name="tire")
app.add_typer(scenarios_app, name="scenarios")

JSON_HELP = "Print machine-readable JSON on stdout."


def print_json(data: Any) -> None:
    """``data`` as strict JSON on stdout (NaN and infinities as null)."""
    from ..io_utils import strict_json

    typer.echo(json.dumps(strict_json(data), indent=2, allow_nan=False))


def _version_callback(value: bool) -> None:
    if value:
        from .. import __version__

        typer.echo(f"tractionosc {__version__}")
        raise typer.Exit()


@app.callback()
def _root(version: bool = typer.Option(False, "--version", callback=_version_callback, is_eager=True,
                                       help="Print the version and exit.")) -> None:
    """tractionosc command line."""


def key_values(items: List[str], option: str) -> dict[str, Any]:
    """``["a=1", "b=2 m/s"]`` → ``{"a": 1.0, "b": "2 m/s"}`` (numbers parsed, other text kept)."""
    out: dict[str, Any] = {}
    for item in items:
        key, sep, value = item.partition("=")
        key, value = key.strip(), value.strip()
        if not sep or not key:
            raise UserInputError(f"expected KEY=VALUE, got {item!r}", field=option)
        lowered = value.lower()
        if lowered in ("true", "false"):
            out[key] = lowered == "true"
            continue
        try:
            out[key] = int(value) if value.lstrip("+-").isdigit() else float(value)
        except ValueError:
            out[key] = value.strip("'\"")
    return out


def figure_out(path: Optional[Path], field: str) -> Optional[Path]:
    """A figure path checked before any work (folder writable, target replaceable, a suffix matplotlib writes)."""
    from ..io_utils import FIGURE_SUFFIXES, check_output

    return None if path is None else check_output(path, suffixes=FIGURE_SUFFIXES, field=field)


PARAMS_HELP = ("Parameter file (TOML) laid over the scenario's preset: a full preset or a partial one (its [axles] "
               "and [motors] replace the preset's whole); the scenario's [parameters] and --set apply on top.")
