"""Data: parameter presets, friction laws, tyre files."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any, List, Optional

import typer

from ..errors import UserInputError
from .common import params_app, laws_app, tire_app, JSON_HELP, print_json, key_values, figure_out


@params_app.command("show")
def params_show(name: str = typer.Argument(..., help="Preset name (e.g. ebus-18t) or path of a parameter TOML file."),
                set_: List[str] = typer.Option([], "--set", help="Override KEY=VALUE (units allowed), repeatable."),
                as_json: bool = typer.Option(False, "--json", help=JSON_HELP)) -> None:
    """Print a parameter set with units and sources."""
    from ..params import load_parameters

    pset = load_parameters(name, key_values(set_, "--set"))
    if as_json:
        print_json(pset.to_dict())
        return
    from rich.console import Console
    from rich.table import Table

    table = Table(title=f"{pset.values.name}: {pset.values.description}", show_lines=False)
    for col in ("key", "value", "unit", "source"):
        table.add_column(col, overflow="fold")
    for row in pset.rows():
        value = row["value"]
        text = f"{value:.6g}" if isinstance(value, float) else str(value)
        table.add_row(row["key"], text, row["unit"], row["source"])
    Console(width=160).print(table)


# ---- laws -----------------------------------------------------------------------------------------
@laws_app.command("list")
def laws_list(as_json: bool = typer.Option(False, "--json", help=JSON_HELP)) -> None:
    """List the law families with their formulas and parameters."""
    import dataclasses

    from ..laws import LAWS

    rows = [{"family": name, "summary": cls.summary, "variables": list(cls.variables),
             "parameters": [f.name for f in dataclasses.fields(cls) if f.init and f.name != "source"],
             "example": cls.example} for name, cls in sorted(LAWS.items())]
    if as_json:
        print_json(rows)
        return
    for row in rows:
        typer.echo(f"{row['family']:<14} {row['summary']}")
        typer.echo(f"{'':<14} parameters: {', '.join(row['parameters'])}")


@laws_app.command("plot")
def laws_plot(family: str = typer.Argument(..., help="Law family (see `tractionosc laws list`)."),
              param: List[str] = typer.Option([], "--param", "-p",
                                              help="Parameter KEY=VALUE, units allowed (e.g. V21='0.5 m/s'); "
                                                   "for the expression law also parameters.NAME=VALUE. "
                                                   "Missing parameters take the family's example values."),
              range_: Optional[tuple[float, float]] = typer.Option(None, "--range", help="Variable range LOW HIGH."),
              out: Optional[Path] = typer.Option(None, "--out", help="PNG file (default law-FAMILY.png).")) -> None:
    """Draw a law's curve as a PNG figure."""
    from ..laws import make_law
    from ..laws.base import law_class
    from ..report.figures import plot_law

    cls = law_class(family, field="FAMILY")
    out = figure_out(out or Path(f"law-{family}.png"), "--out")
    given = key_values(param, "--param")
    nested: dict[str, Any] = {}
    for key, value in given.items():
        if key.startswith("parameters."):
            nested.setdefault("parameters", {})[key.split(".", 1)[1]] = value
        else:
            nested[key] = value
    own_form = any(key in nested for key in cls.example_replaced_by)
    values = nested if own_form else {**cls.example, **nested}
    law = make_law(family, values, prefix="--param")
    low, high = range_ if range_ else (None, None)
    path = plot_law(law, out, low, high)
    typer.echo(str(path))


# ---- tire -----------------------------------------------------------------------------------------
MU_HELP = ("Road peak friction coefficient at the nominal load: LMUX and LMUY are rescaled so that "
           "|PDX1*LMUX| and |PDY1*LMUY| become MU. Default: the file as it is.")


def _tire(file: str, mu_road: Optional[float]):
    from ..data import tire_path
    from ..laws import MagicFormulaTire

    return MagicFormulaTire(tire_path(file), mu_road=mu_road)


TIRE_FRAME = ("Frame and signs: ISO-W (TYDEX W-axis: x forward, z up, y to the left), SI units, angles in rad; "
              "kappa = -V_sx/|V_x|, alpha = atan(V_sy/|V_x|), turn slip phit in 1/m (as MFeval's input).")


@tire_app.command("show")
def tire_show(file: str = typer.Argument(..., help="A .tir file (or the name of a shipped one)."),
              mu_road: Optional[float] = typer.Option(None, "--mu-road", help=MU_HELP),
              as_json: bool = typer.Option(False, "--json", help=JSON_HELP)) -> None:
    """The file's version and model, what it contains, keys the model does not know; nominal load, peak μx and μy,
    slip stiffnesses, radius and relaxation lengths."""
    summary = _tire(file, mu_road).summary()
    if as_json:
        print_json(summary)
        return
    for key, value in summary.items():
        if isinstance(value, list):
            typer.echo(f"{key:<32} {'; '.join(map(str, value)) if value else '-'}")
        else:
            typer.echo(f"{key:<32} {value:.6g}" if isinstance(value, float) else f"{key:<32} {value}")


def _quantity_grid(text: Optional[str], kind: Optional[str], option: str) -> Optional[list[float]]:
    """``VALUE`` or ``START:STOP:COUNT``, with an optional unit after a space (``"700:900:3 kPa"``) where the
    input has a physical kind; the units' factors are linear (no offsets), so the grid is scaled once."""
    from ..units import to_si

    if text is None:
        return None
    tokens = text.split()
    if len(tokens) not in (1, 2) or (len(tokens) == 2 and kind is None):
        raise UserInputError(f"cannot read {text!r}", field=option,
                             allowed="VALUE or START:STOP:COUNT" + (" with an optional unit" if kind else ""))
    values = _grid_values(tokens[0], option)
    if len(tokens) == 2:
        factor = to_si(f"1 {tokens[1]}", kind, field=option)
        values = [v * factor for v in values]
    return values


@tire_app.command("eval", epilog=TIRE_FRAME)
def tire_eval(file: str = typer.Argument(..., help="A .tir file (or the name of a shipped one)."),
              fz: Optional[str] = typer.Option(None, "--fz", help="Vertical load: N, or START:STOP:COUNT "
                                                                   "(default FNOMIN). A unit may follow: '30 kN'."),
              kappa: Optional[str] = typer.Option(None, "--kappa", help="Longitudinal slip, or START:STOP:COUNT (default 0)."),
              alpha: Optional[str] = typer.Option(None, "--alpha", help="Slip angle in rad, or START:STOP:COUNT (default 0)."),
              gamma: Optional[str] = typer.Option(None, "--gamma", help="Inclination (camber) in rad, or START:STOP:COUNT."),
              pressure: Optional[str] = typer.Option(None, "--pressure", help="Inflation pressure, e.g. '850 kPa' or "
                                                                             "'700:900:3 kPa' (MF 6.x; default INFLPRES)."),
              speed: Optional[str] = typer.Option(None, "--speed", help="Forward speed, e.g. '16.7 m/s' (default LONGVL)."),
              phit: Optional[str] = typer.Option(None, "--phit", help="Turn slip in 1/m, or START:STOP:COUNT (default 0)."),
              no_turn_slip: bool = typer.Option(False, "--no-turn-slip", help="Turn slip off (default: on where the file "
                                                                              "has [TURNSLIP_COEFFICIENTS])."),
              pure: bool = typer.Option(False, "--pure", help="Pure slip: no combined-slip weighting (default: the "
                                                              "file's USE_MODE)."),
              no_limits: bool = typer.Option(False, "--no-limit-checks", help="Do not clamp the inputs to the file's "
                                                                              "ranges nor apply the low-speed model."),
              mu_road: Optional[float] = typer.Option(None, "--mu-road", help=MU_HELP),
              out: Optional[Path] = typer.Option(None, "--out", help="Write the table to FILE (.csv, .npz or .nc) "
                                                                    "instead of printing it."),
              as_json: bool = typer.Option(False, "--json", help=JSON_HELP)) -> None:
    """Steady-state forces, moments, radii, contact patch, stiffnesses and friction of a tyre on the outer product of
    the inputs (F_z outermost, then κ, α, γ, p, V_x, φ_t): rows with the inputs and fx, fy, mx, my, mz, trail,
    residual_moment, loaded_radius, effective_radius, deflection, vertical_stiffness, contact_length,
    contact_width, kxk, kya, sigma_x, sigma_y, mu_x, mu_y, omega."""
    from ..laws.pacejka.api import modes_used, table_rows, tire_table, write_table

    if out is not None:
        from ..io_utils import check_output

        out = check_output(out, suffixes=(".csv", ".npz", ".nc"), field="--out")
    values = {"fz": _quantity_grid(fz, "force", "--fz"), "kappa": _quantity_grid(kappa, None, "--kappa"),
              "alpha": _quantity_grid(alpha, None, "--alpha"), "gamma": _quantity_grid(gamma, None, "--gamma"),
              "pressure": _quantity_grid(pressure, "pressure", "--pressure"),
              "vx": _quantity_grid(speed, "speed", "--speed"), "phit": _quantity_grid(phit, None, "--phit")}
    tire = _tire(file, mu_road)
    modes = dict(turn_slip=False if no_turn_slip else None, combined=False if pure else None, limit_checks=not no_limits)
    table = tire_table(tire, **values, **modes)
    stated = modes_used(tire, **modes)
    if out is not None:
        typer.echo(str(write_table(table, out, attrs=stated)))
        return
    if as_json:
        print_json(table_rows(table))
        return
    cols = ("fz", "kappa", "alpha", "gamma", "fx", "fy", "mx", "my", "mz", "loaded_radius")
    typer.echo(f"# {stated['model']}, {stated['slip']} slip, turn slip {'on' if stated['turn_slip'] else 'off'}, "
               f"limit checks {'on' if stated['limit_checks'] else 'off'}; {stated['frame']} (--json: every output)")
    typer.echo(" ".join(f"{c:>13}" for c in cols))
    for row in table_rows(table, cols):
        typer.echo(" ".join(f"{row[c]:13.6g}" for c in cols))


@tire_app.command("plot")
def tire_plot(file: str = typer.Argument(..., help="A .tir file (or the name of a shipped one)."),
              load: List[float] = typer.Option([], "--load", help="Vertical load in N, repeatable "
                                                                   "(default 0.5, 1, 1.5 × FNOMIN)."),
              mu_road: Optional[float] = typer.Option(None, "--mu-road", help=MU_HELP),
              out: Optional[Path] = typer.Option(None, "--out", help="PNG file (default tire-NAME.png).")) -> None:
    """Draw Fx–κ and Fy–α curves at several loads."""
    from ..report.figures import plot_tire

    out = figure_out(out or Path(f"tire-{Path(file).stem}.png"), "--out")
    tire = _tire(file, mu_road)
    path = plot_tire(tire, out, load or None)
    typer.echo(str(path))


def _grid_values(text: Optional[str], option: str) -> list[float]:
    import numpy as np

    if text is None:
        return [0.0]
    parts = text.split(":")
    try:
        if len(parts) == 1:
            if not math.isfinite(float(parts[0])):
                raise ValueError
            return [float(parts[0])]
        if len(parts) != 3:
            raise ValueError
        start, stop, count = float(parts[0]), float(parts[1]), int(parts[2])
    except ValueError:
        raise UserInputError(f"cannot read {text!r}", field=option,
                             allowed="START:STOP:COUNT with numbers and an integer COUNT >= 1, or one number") from None
    if count < 1 or count > 100000 or not (np.isfinite(start) and np.isfinite(stop)):
        raise UserInputError(f"bad range {text!r}", field=option, allowed="finite START, STOP and 1 <= COUNT <= 100000")
    return [float(x) for x in np.linspace(start, stop, count)]
