"""HTML report benchmark: Plotly against Bokeh for the report's interactive figures, in headless Chromium.

The same content for both: ``--figures`` figures (default 12, the report's bus scenarios and suppression
cases) of 2×3 panels, two wheel-torque-shaped lines per panel (mean 2 kN·m, 6.5 Hz oscillation, noise,
20 s at 1 kHz, reduced for display to the same points by ``reduce_for_display``). Plotly: the report's
own path (matplotlib figure → ``plotly_spec`` → ``render_html``, Plotly.js inlined). Bokeh: the same
reduced arrays as ``bokeh.plotting`` figures in grid plots, ``file_html`` with inline resources. Measured
for each: page weight, the time to the load event and the time until every figure is drawn (Plotly:
``tractionoscDrawAll()``; Bokeh: until every panel's canvas exists), medians of ``--repeat`` fresh pages.
The last line prints the ratios Bokeh / Plotly.

Then the shipped report if one is given (``--report report/index.html``): its weight, load time, time to
draw every figure by scrolling (as ``tractionosc.report.browser.inspect_page`` does).

Run: ``python benchmarks/html_report.py [--figures 12] [--repeat 3] [--report report/index.html]``
(needs ``pip install -e '.[test,bench]'`` and Debian's chromium).
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np

from tractionosc.report.browser import browser_missing, chromium_page, inspect_page
from tractionosc.report.figures import pyplot
from tractionosc.report.html import render_html
from tractionosc.report.interactive import plotly_spec, reduce_for_display

PANELS = (2, 3)


def signals(seed: int) -> tuple[np.ndarray, list[np.ndarray]]:
    rng = np.random.default_rng(seed)
    t = np.arange(0.0, 20.0, 1e-3)
    lines = [2000 + 300 * np.sin(2 * np.pi * 6.5 * t + k) * (t > 5 + k) + rng.normal(0, 40, t.size) for k in range(2)]
    return t, lines


def plotly_page(n: int, path: Path) -> Path:
    plt = pyplot()
    specs, md = {}, ["# Plotly page", ""]
    for i in range(n):
        t, lines = signals(i)
        fig, axes = plt.subplots(*PANELS, figsize=(14, 7))
        for ax in axes.ravel():
            for k, y in enumerate(lines):
                ax.plot(t, y, lw=0.6, label=f"wheel {k}")
            ax.legend(fontsize=7)
            ax.set_xlabel("t [s]")
        specs[f"f{i}.png"] = plotly_spec(fig)
        plt.close(fig)
        md += [f"![figure {i}](figures/f{i}.png)", ""]
    path.write_text(render_html("\n".join(md), specs), encoding="utf-8")
    return path


def bokeh_page(n: int, path: Path) -> Path:
    from bokeh.embed import file_html
    from bokeh.layouts import column, gridplot
    from bokeh.plotting import figure
    from bokeh.resources import INLINE

    grids = []
    for i in range(n):
        t, lines = signals(i)
        panels = []
        for _ in range(PANELS[0] * PANELS[1]):
            p = figure(width=420, height=250, tools="pan,wheel_zoom,box_zoom,reset,hover,save", x_axis_label="t [s]")
            for k, y in enumerate(lines):
                x, yy = reduce_for_display(t, y)
                p.line(x, yy, line_width=0.8, legend_label=f"wheel {k}", color=("#1f77b4", "#ff7f0e")[k])
            panels.append(p)
        grids.append(gridplot(panels, ncols=PANELS[1]))
    path.write_text(file_html(column(*grids), INLINE, "Bokeh page"), encoding="utf-8")
    return path


_BOKEH_CANVASES = """() => { let n = 0; const walk = root => { root.querySelectorAll("*").forEach(el => {
  if (el.tagName === "CANVAS") n++; if (el.shadowRoot) walk(el.shadowRoot); }); }; walk(document); return n; }"""


def time_page(path: Path, kind: str, n: int, repeat: int) -> tuple[float, float]:
    loads, draws = [], []
    for _ in range(repeat):
        with chromium_page() as page:
            start = time.perf_counter()
            page.goto(path.resolve().as_uri(), wait_until="load")
            loaded = time.perf_counter()
            if kind == "plotly":
                page.evaluate("window.tractionoscDrawAll()")
            else:
                page.wait_for_function(f"() => ({_BOKEH_CANVASES})() >= {n * PANELS[0] * PANELS[1]}", timeout=120_000)
            drawn = time.perf_counter()
            if page.errors:
                raise RuntimeError(f"{kind}: console errors {page.errors[:3]}")
        loads.append(loaded - start)
        draws.append(drawn - start)
    return statistics.median(loads), statistics.median(draws)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--figures", type=int, default=12)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--report", type=Path, default=None, help="a written report/index.html to measure as well")
    args = ap.parse_args()
    missing = browser_missing()
    if missing:
        raise SystemExit(f"cannot run: {missing}")
    with tempfile.TemporaryDirectory() as tmp:
        rows = {}
        for kind, build in (("plotly", plotly_page), ("bokeh", bokeh_page)):
            path = build(args.figures, Path(tmp) / f"{kind}.html")
            load, draw = time_page(path, kind, args.figures, args.repeat)
            rows[kind] = (path.stat().st_size, load, draw)
            print(f"{kind:7s} {args.figures} figures × {PANELS[0] * PANELS[1]} panels: {rows[kind][0] / 1e6:6.2f} MB, "
                  f"load {load:5.2f} s, every figure drawn {draw:5.2f} s (medians of {args.repeat})")
    if args.report:
        r = inspect_page(args.report)
        print(f"report  {args.report}: {r.page_bytes / 1e6:.2f} MB, {len(r.figures)} figures, {len(r.tables)} tables, "
              f"load {r.load_seconds:.2f} s, every figure drawn by scrolling {r.draw_seconds:.2f} s, "
              f"{len(r.errors)} console errors")
    (ps, pl, pd), (bs, bl, bd) = rows["plotly"], rows["bokeh"]
    print(f"Bokeh / Plotly: weight {bs / ps:.2f}×, load {bl / pl:.2f}×, all drawn {bd / pd:.2f}×")


if __name__ == "__main__":
    main()
