"""The HTML report: matplotlib figures carried to Plotly faithfully, the page self-contained, and the page
as a real browser (headless Chromium) shows it."""

from __future__ import annotations

import io
import json
import re

import numpy as np
import pytest

from tractionosc.report.browser import browser_missing, inspect_page
from tractionosc.report.figures import pyplot, save_figure
from tractionosc.report.html import render_html, slug
from tractionosc.report.interactive import collecting, decode, encode, plotly_spec, reduce_for_display

plt = pyplot()
needs_browser = pytest.mark.skipif(browser_missing() is not None, reason=f"no browser here: {browser_missing()}")


def torque_log(seed: int = 0, n: int = 20_001, jitter: bool = True):
    """A wheel-torque-shaped log: mean 2 kN·m, a 6.5 Hz oscillation from 8 s, noise, jittered time stamps."""
    rng = np.random.default_rng(seed)
    t = np.cumsum(rng.uniform(0.8e-3, 1.2e-3, n)) if jitter else np.arange(n) * 1e-3
    y = 2000 + 350 * np.sin(2 * np.pi * 6.5 * t) * (t > 8) + rng.normal(0, 40, n)
    return t, y


# ---- arrays ---------------------------------------------------------------------------------------
def test_encode_round_trip_keeps_a_millionth_of_the_span():
    t, y = torque_log()
    for a in (t, y, np.array([1e6 + 1e-3, 1e6 + 2e-3]), np.array([0.0, 1e-30, -5.0])):
        back = decode(encode(a))
        assert np.all(np.abs(back - a) <= 1e-6 * np.ptp(a) + 1e-300)
    assert np.isnan(decode(encode([1.0, np.inf, np.nan]))[1:]).all()
    assert encode(np.array([1e6 + 1e-3, 1e6 + 2e-3]))["dtype"] == "f8"  # float32 would merge the two


def test_reduction_keeps_every_bucket_extreme_and_the_envelope():
    t, y = torque_log()
    x2, y2 = reduce_for_display(t, y, 2000)
    assert len(y2) <= 2000 and np.all(np.diff(x2) > 0)
    assert y2.max() == y.max() and y2.min() == y.min()
    late = t > 9  # the oscillation's envelope survives: the p2p of the reduced curve over 1 s windows
    for a in np.arange(9.0, 19.0):
        w, w2 = (t >= a) & (t < a + 1), (x2 >= a) & (x2 < a + 1)
        assert np.ptp(y2[w2]) >= 0.97 * np.ptp(y[w])
    assert late.any()
    ring = np.linspace(0, 2 * np.pi, 10_000)  # a closed curve (x not monotonic): a stride, ends kept
    xc, yc = reduce_for_display(np.cos(ring), np.sin(ring), 500)
    assert len(xc) <= 500 and xc[0] == 1.0 and yc[-1] == pytest.approx(0.0, abs=1e-12)
    short = np.arange(10.0)
    assert reduce_for_display(short, short)[0] is short


# ---- the conversion -----------------------------------------------------------------------------------
def test_plotly_spec_carries_lines_spans_scales_legends_and_shared_axes():
    t, y = torque_log()
    fig, (a1, a2) = plt.subplots(2, 1, sharex=True)
    a1.plot(t, y, lw=0.6, color="tab:red", label="RL")
    a1.axvspan(8.0, 12.0, color="orange", alpha=0.2)
    a1.axhline(300.0, ls="--", color="k")
    a1.legend()
    a1.set_title("torque")
    a1.set_ylabel("T [N·m]")
    a2.semilogy(t[:100], np.exp(t[:100]), "o-", label="_hidden")
    a2.scatter([1.0, 2.0], [3.0, 4.0], label="points")
    a2.fill_between([0.0, 1.0], [0.0, 0.0], [1.0, 1.0], alpha=0.3)
    a2.annotate("Hopf", (1.0, 3.0), textcoords="offset points", xytext=(5, 8))
    fig.suptitle("both")
    spec = plotly_spec(fig)
    plt.close(fig)
    data, layout = spec["data"], spec["layout"]
    line = next(d for d in data if d.get("name") == "RL")
    assert line["xaxis"] == "x" and line["line"]["color"] == "rgba(214,39,40,1)" and line["showlegend"]
    xs, ys = decode(line["x"]), decode(line["y"])
    assert len(xs) <= 2400 and ys.max() == pytest.approx(y.max(), rel=1e-6)
    rect = next(s for s in layout["shapes"] if s["type"] == "rect")
    assert (rect["x0"], rect["x1"], rect["yref"]) == (8.0, 12.0, "y domain") and "0.2" in rect["fillcolor"]
    hline = next(s for s in layout["shapes"] if s["type"] == "line")
    assert hline["xref"] == "x domain" and hline["y0"] == hline["y1"] == 300.0 and hline["line"]["dash"] == "dash"
    assert layout["yaxis2"]["type"] == "log" and layout["xaxis2"]["matches"] == "x"
    assert layout["yaxis"]["title"]["text"] == "T [N·m]" and layout["title"]["text"] == "both"
    assert any(a["text"] == "torque" for a in layout["annotations"])
    hopf = next(a for a in layout["annotations"] if a["text"] == "Hopf")
    assert (hopf["x"], hopf["y"], hopf["xref"], hopf["yshift"]) == (1.0, 3.0, "x2", pytest.approx(8 * 96 / 72))
    marked = next(d for d in data if d["xaxis"] == "x2" and d["mode"] == "lines+markers")
    assert marked["showlegend"] is False and marked["marker"]["symbol"] == "circle"
    points = next(d for d in data if d.get("name") == "points")
    assert list(decode(points["x"])) == [1.0, 2.0] and points["mode"] == "markers"
    assert any(d.get("fill") == "toself" for d in data)
    assert layout["yaxis"]["domain"][1] == pytest.approx(1.0) and layout["yaxis2"]["domain"][0] == pytest.approx(0.0)
    assert spec["skipped"] == []
    json.dumps(spec, allow_nan=False)  # the page embeds it as strict JSON


def test_a_map_with_failed_cells_converts_to_strict_json():
    fig, ax = plt.subplots()
    z = np.array([[1.0, np.nan], [np.nan, np.nan]])
    ax.pcolormesh([0.0, 1.0], [0.0, 1.0], z, shading="nearest")
    ax.contour([0.0, 1.0, 2.0], [0.0, 1.0, 2.0], np.arange(9.0).reshape(3, 3) - 4, levels=[0.0])
    spec = plotly_spec(fig)
    plt.close(fig)
    text = json.dumps(spec, allow_nan=False)
    heat = next(d for d in spec["data"] if d["type"] == "heatmap")
    assert heat["z"] == [[1.0, None], [None, None]] and spec["skipped"] == [] and "NaN" not in text
    assert any(d["type"] == "scatter" and d["mode"] == "lines" for d in spec["data"])  # the contour line


def test_save_figure_records_only_inside_collecting(tmp_path):
    fig, ax = plt.subplots()
    ax.plot([0, 1], [1, 2])
    save_figure(fig, tmp_path / "outside.png")
    with collecting() as specs:
        fig, ax = plt.subplots()
        ax.plot([0, 1], [1, 2])
        save_figure(fig, tmp_path / "inside.png")
    assert list(specs) == ["inside.png"] and (tmp_path / "inside.png").stat().st_size > 1000


# ---- the page -----------------------------------------------------------------------------------------
MARKDOWN = """# Report

Intro with a [link to the tables](#tables-and-figures) and `code`.

## Tables and figures

| case | value |
|---|---|
| a | 1 |
| b | 2 |
| c | ![in a cell](figures/law.png) |

![spectra](figures/psd.png)

![static only](figures/static.png)

## Tables and figures

### Zones (SPEC §7)

![zones](figures/zones.png)
"""


def small_report(tmp_path):
    """Three real report figures (a law, spectra, detector panels), one PNG without a spec, a table."""
    from tractionosc.laws import LAWS, make_law
    from tractionosc.report.figures import plot_law
    from tractionosc.report.signal_figures import plot_psds, plot_zone_panels
    from tractionosc.signals.detect import detect
    from tractionosc.signals.spectra import welch

    figdir = tmp_path / "figures"
    figdir.mkdir()
    t, y = torque_log(jitter=False)
    fs = 1000.0
    with collecting() as specs:
        plot_law(make_law("stribeck-poly", LAWS["stribeck-poly"].example), figdir / "law.png")
        plot_psds([("RL", welch(y, fs))], figdir / "psd.png", band=(3.0, 12.0), title="spectra")
        zones = detect(y, fs)
        plot_zone_panels([("RL", t, y, zones, (8.0, t[-1]))], figdir / "zones.png", title="zones")
    fig, ax = plt.subplots()
    ax.plot([0, 1], [0, 1])
    save_figure(fig, figdir / "static.png")
    page = tmp_path / "index.html"
    page.write_text(render_html(MARKDOWN, specs), encoding="utf-8")
    return page, specs


def test_page_is_self_contained_with_ids_toc_and_figures(tmp_path):
    page, specs = small_report(tmp_path)
    text = page.read_text()
    markup = re.sub(r"<script>.*?</script>", "", text, flags=re.S)  # Plotly.js itself holds URL strings
    assert not re.search(r'(src|href)="(https?:)?//', markup) and "<script src" not in markup  # no network
    assert text.count('class="plot"') == 3 and '<img src="figures/static.png"' in text
    ids = re.findall(r'<h[1-3] id="([^"]+)"', text)
    assert ids == ["report", "tables-and-figures", "tables-and-figures-2", "zones-spec-7"]
    assert all(f'href="#{i}"' in text for i in ids)  # the table of contents
    assert "<table>" in text and text.count("<tr>") == 4
    data = re.search(r'<script type="application/json" id="tractionosc-figures">(.*?)</script>', text, re.S).group(1)
    assert set(json.loads(data)) == {"law.png", "psd.png", "zones.png"} == set(specs)
    assert slug("Ω ω — §6.2 table", set()) == "6-2-table"


def test_figure_data_cannot_end_the_script_element():
    fig, ax = plt.subplots()
    ax.plot([0, 1], [0, 1], label="</script><script>alert(1)</script>")
    ax.legend()
    spec = plotly_spec(fig)
    plt.close(fig)
    text = render_html("![x](figures/x.png)", {"x.png": spec})
    assert "</script><script>alert" not in text and "<\\/script>" in text


@needs_browser
def test_browser_draws_every_figure_with_no_error(tmp_path):
    page, specs = small_report(tmp_path)
    r = inspect_page(page)
    assert r.errors == [] and r.network == []
    assert [f["name"] for f in r.figures] == ["law.png", "psd.png", "zones.png"]
    for f in r.figures:  # drawn at a real size, with every trace of its spec
        assert f["drawn"] and f["width"] > 300 and f["height"] > 150, f
        assert f["traces"] >= sum(1 for d in specs[f["name"]]["data"] if d["type"] == "scatter"), f
    assert [(i["src"], i["width"] > 0) for i in r.images] == [("figures/static.png", True)]
    assert [t["rows"] for t in r.tables] == [3] and r.tables[0]["header"] == ["case", "value"]
    assert r.broken_links == [] and r.internal_links == 5
    assert_not_blank(r.first_screen)


def assert_not_blank(png: bytes) -> None:
    """A screenshot with content: several distinct colours, and dark text or lines on a light page."""
    import matplotlib.image as mpimg

    pixels = mpimg.imread(io.BytesIO(png), format="png")[..., :3]
    assert pixels.std() > 0.05
    assert (pixels.mean(axis=2) < 0.3).mean() > 0.002  # some dark pixels: text, axes


@needs_browser
@pytest.mark.slow
def test_the_reproduced_report_in_the_browser(reproduced):
    result, _ = reproduced
    text = result.summary.read_text()
    r = inspect_page(result.html)
    assert r.errors == [] and r.network == []
    figure_names = sorted(p.name for p in result.figures)
    assert sorted(f["name"] for f in r.figures) == figure_names  # every figure interactive
    assert all(f["drawn"] and f["width"] > 200 and f["height"] > 100 and f["traces"] > 0 for f in r.figures)
    tables = [m.group(0).strip().splitlines() for m in re.finditer(r"(?:^\|.*\n?)+", text, re.M)]
    assert [t["rows"] for t in r.tables] == [len(b) - 2 for b in tables]  # every table, every row
    assert r.broken_links == [] and r.internal_links >= text.count("\n## ")
    assert_not_blank(r.first_screen)
