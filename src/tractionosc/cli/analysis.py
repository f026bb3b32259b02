"""The paper's analysis, Hopf points and limit cycles of a user's system."""

from __future__ import annotations

from pathlib import Path
from typing import List, Optional

import typer

from .. import checks
from ..errors import UserInputError
from .common import app, JSON_HELP, print_json


@app.command()
def analyze(preset: str = typer.Option("ebus-18t", "--preset", help="Parameter preset of the wheel analysed."),
            corner: bool = typer.Option(False, "--corner", help="Instead: one rear corner of the preset with its "
                                        "tyre file, at frozen speeds: Hopf points and l1 on its steady-slip branch "
                                        "through the adhesion peak (issue 24: does the bus's drive line self-excite?)."),
            mu: List[float] = typer.Option([], "--mu", help="--corner: road mu (repeatable; default 0.8, 0.35, 0.2)."),
            speed: List[float] = typer.Option([], "--speed", help="--corner: frozen vehicle speed in m/s "
                                              "(repeatable; default 3, 8, 15)."),
            plot: Optional[Path] = typer.Option(None, "--plot", help="--corner: draw the stability map (least "
                                                "damping ratio over speed and slip, zeta = 0 marked) to this file."),
            as_json: bool = typer.Option(False, "--json", help=JSON_HELP)) -> None:
    """The paper's ten conclusions (SPEC §4.6): its Bendixson/eq. (3) reading beside Hopf analysis and simulation;
    with --corner, the paper's §2 question asked of the bus's own drive line and tyre file."""
    from ..analysis.conclusions import conclusions_table

    if corner:
        from ..analysis.corner import corner_analysis, critical_speed

        mus = mu or (0.8, 0.35, 0.2)
        rows = corner_analysis(preset, mus=mus, speeds=speed or (3.0, 8.0, 15.0))
        critical = [critical_speed(preset, m) for m in mus]
        if plot is not None:
            from ..analysis.corner import corner_map
            from ..report.corner_figures import plot_corner_map

            plot_corner_map([corner_map(preset, m) for m in mus], plot, title=f"{preset}: one rear corner, .tir tyre")
        if as_json:
            print_json({"corners": rows, "critical_speeds": critical})
            return
        for r in rows:
            hopf = "; ".join(f"{h['criticality']} Hopf ({h['excitation']} excitation) at {h['frequency_hz']:.2f} Hz, "
                             f"slip {h['slip']:.3f}, l1 {h['l1']:.3g}" for h in r["hopf"]) or "no Hopf point"
            growth = r["largest_real_eigenvalue_falling"]
            typer.echo(f"mu {r['mu']:g}, {r['speed_m_s']:g} m/s: {hopf}; least damping ratio rising branch "
                       f"{r['least_damping_rising']:+.3f}, falling {r['least_damping_falling']:+.3f}; slip runaway "
                       f"on the falling branch {growth:+.3g} 1/s")
        for c in critical:
            v = c["critical_speed_m_s"]
            typer.echo(f"mu {c['mu']:g}: " + ("the drive line is damped on the whole branch from 0.5 m/s" if v is None
                       else f"undamped somewhere past the adhesion peak below {v:.2f} m/s ({v * 3.6:.0f} km/h), "
                            "damped above (the zeta = 0 boundary in speed)"))
        return
    if mu or speed or plot is not None:
        raise UserInputError("--mu, --speed and --plot belong to --corner", field="--corner")

    if as_json:
        print_json(conclusions_table(preset))
        return
    from rich.progress import Progress

    with Progress(transient=True) as bar:
        task = bar.add_task("rows", total=10)
        rows = conclusions_table(preset, progress=lambda d, n: bar.update(task, completed=d))
    for r in rows:
        hopf = "; ".join(f"{h['criticality']} at {h['param']} = {h['value']:.4g}" for h in r["hopf"]) or "none"
        typer.echo(f"{r['row']:>2}. {r['mode']}, {r['sliding']} sliding, {r['slice']}: Q {r['classification']}; "
                   f"paper {r['paper_excitation']}, rigorous {r['excitation']} (Hopf: {hopf}); "
                   f"{'agrees' if r['agrees'] else 'differs'}")


def _system_and_guess(file: Path):
    from ..models.system import guess_of, load_system

    model, data = load_system(file)
    return model, guess_of(data, model, str(file))


@app.command()
def hopf(file: Path = typer.Argument(..., help="System file (TOML): [system], [parameters], [equations], [guess]."),
         param: str = typer.Option(..., "--param", help="Parameter to vary."),
         range_: tuple[float, float] = typer.Option(..., "--range", help="LOW HIGH of the parameter."),
         as_json: bool = typer.Option(False, "--json", help=JSON_HELP)) -> None:
    """Hopf points of a user system along its equilibrium branch, with l1 and criticality."""
    from ..analysis.hopf import find_hopf

    model, guess = _system_and_guess(file)
    points, _ = find_hopf(model, param, range_[0], range_[1], guess=guess)
    rows = [h.to_dict() for h in points]
    if as_json:
        print_json(rows)
        return
    if not rows:
        typer.echo(f"no Hopf point for {param} in [{range_[0]:g}, {range_[1]:g}]")
    for h in points:
        typer.echo(f"{param} = {h.value:.10g}: ω = {h.omega:.6g} rad/s, l1 = {h.l1:.6g} ({h.criticality}), "
                   f"state {', '.join(f'{k} = {v:.6g}' for k, v in h.state.items())}")


@app.command()
def cycles(file: Path = typer.Argument(..., help="System file (TOML), as for hopf."),
           param: str = typer.Option(..., "--param", help="Parameter to vary."),
           range_: tuple[float, float] = typer.Option(..., "--range", help="LOW HIGH of the parameter."),
           max_points: int = typer.Option(200, "--max-points", help="Cycles computed per branch."),
           as_json: bool = typer.Option(False, "--json", help=JSON_HELP)) -> None:
    """Continue the limit cycles born at each Hopf point: period, amplitude, stability, folds."""
    from ..analysis.cycles import continue_cycles
    from ..analysis.hopf import find_hopf

    from ..analysis.hopf import check_continuation

    model, guess = _system_and_guess(file)
    check_continuation(model, param, *range_)
    checks.count(max_points, "--max-points")  # before the Hopf points are found: continue_cycles checks it too
    points, _ = find_hopf(model, param, range_[0], range_[1], guess=guess)
    out = []
    for h in points:
        branch = continue_cycles(model, h, range_[0], range_[1], max_points=max_points)
        out.append({"hopf": h.to_dict(), "folds": branch.folds, "stop": branch.stop_reason,
                    "cycles": [c.to_dict() for c in branch.cycles]})
    if as_json:
        print_json(out)
        return
    for b in out:
        h = b["hopf"]
        typer.echo(f"from the {h['criticality']} Hopf point at {param} = {h['value']:.6g}: {len(b['cycles'])} cycles, "
                   f"folds at {b['folds'] or 'none'} ({b['stop']})")
        for c in b["cycles"][:: max(1, len(b["cycles"]) // 10)]:
            amp = ", ".join(f"{k} {v:.4g}" for k, v in c["amplitude"].items())
            typer.echo(f"  {param} = {c['value']:.6g}: T = {c['period']:.6g}, amplitude {amp}, "
                       f"{'stable' if c['stable'] else 'unstable'}")
