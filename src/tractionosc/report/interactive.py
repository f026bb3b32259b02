"""Interactive twins of the report's matplotlib figures: Plotly figure specifications built from the figure.

Every report figure is drawn once, with matplotlib (the PNG of ``summary.md``). While
:func:`collecting` is active, :func:`~tractionosc.report.figures.save_figure` also hands the figure to
:func:`plotly_spec`, which reads what matplotlib holds — each axes' position, labels, scales, limits, lines,
scatter points, filled areas, spans, texts and legend — and writes the same picture as a Plotly
``{"data", "layout"}`` dictionary that ``index.html`` draws with zoom and hover. One definition of each
figure, two renderings, so the HTML report cannot drift from the Markdown one.

Size: a line of more than :data:`MAX_POINTS` samples is reduced for display — a time history (x
monotonic) to the minimum and maximum of each of ``MAX_POINTS / 2`` buckets, which keeps every peak and
the envelope of a 6–7 Hz oscillation of a 20 s run at 1 kHz; any other curve by a uniform stride. Arrays
travel as base64 typed arrays (``{"dtype": "f4", "bdata": …}``, Plotly.js ≥ 2.28): float32 where that keeps
1e-6 of the data's span, float64 otherwise.

Supported matplotlib content is what the report draws (``plot``, ``semilogy``/``loglog``, ``scatter``,
``fill_between``, ``axvline``/``axhline``, ``axvspan``/``axhspan``, ``bar``, ``text``, ``annotate``, ``imshow``,
``pcolormesh``, ``contour`` lines); anything else in a figure is listed in the spec's ``"skipped"`` entry, and
the page then also links the PNG, so nothing is silently lost.
"""

from __future__ import annotations

import base64
import contextlib
import contextvars
from pathlib import Path
from typing import Any, Iterator

import numpy as np

from ..io_utils import strict_json

#: Samples of one trace above which it is reduced for display (see the module docstring).
MAX_POINTS = 2400
#: Pixels per inch of the matplotlib figure size, for the interactive figure's height.
PIXELS_PER_INCH = 80

_COLLECTOR: contextvars.ContextVar[dict[str, dict] | None] = contextvars.ContextVar("tractionosc_figures",
                                                                                     default=None)
_DASHES = {"--": "dash", "dashed": "dash", ":": "dot", "dotted": "dot", "-.": "dashdot", "dashdot": "dashdot"}
_MARKERS = {"o": "circle", ".": "circle", "s": "square", "^": "triangle-up", "v": "triangle-down", "x": "x",
            "+": "cross", "D": "diamond", "d": "diamond", "*": "star", "<": "triangle-left", ">": "triangle-right",
            "p": "pentagon", "h": "hexagon"}


@contextlib.contextmanager
def collecting() -> Iterator[dict[str, dict]]:
    """While active, every figure saved by ``save_figure`` is also converted; yields ``{file name: spec}``."""
    specs: dict[str, dict] = {}
    token = _COLLECTOR.set(specs)
    try:
        yield specs
    finally:
        _COLLECTOR.reset(token)


def record(fig: Any, path: str | Path) -> None:
    """Convert ``fig`` for the active :func:`collecting` block, if there is one (called by ``save_figure``)."""
    specs = _COLLECTOR.get()
    if specs is not None:
        specs[Path(path).name] = plotly_spec(fig)


# ---- arrays -------------------------------------------------------------------------------------------
def encode(values: Any) -> dict[str, str]:
    """A numeric array as a Plotly typed array; float32 when that keeps 1e-6 of its span (non-finite → NaN)."""
    a = np.asarray(values, dtype=float).ravel()
    a = np.where(np.isfinite(a), a, np.nan)
    finite = a[np.isfinite(a)]
    dtype = "f8"
    if finite.size:
        span = float(finite.max() - finite.min())
        scale = float(np.max(np.abs(finite)))
        if scale < 3e38 and (scale == 0 or span == 0 or scale * 6e-8 <= 1e-6 * span):
            dtype = "f4"
    else:
        dtype = "f4"
    data = a.astype("<f4" if dtype == "f4" else "<f8")
    return {"dtype": dtype, "bdata": base64.b64encode(data.tobytes()).decode("ascii")}


def decode(spec: dict[str, str]) -> np.ndarray:
    """The inverse of :func:`encode` (for tests and tools)."""
    raw = base64.b64decode(spec["bdata"])
    return np.frombuffer(raw, dtype="<f4" if spec["dtype"] == "f4" else "<f8").astype(float)


def reduce_for_display(x: np.ndarray, y: np.ndarray, max_points: int = MAX_POINTS) -> tuple[np.ndarray, np.ndarray]:
    """At most ``max_points`` samples of the curve (x, y): bucket minima and maxima in order where x is
    monotonic (a time history keeps its envelope and every peak), a uniform stride otherwise."""
    n = len(y)
    if n <= max_points:
        return x, y
    dx = np.diff(x[np.isfinite(x)])
    if not (np.all(dx >= 0) or np.all(dx <= 0)):
        idx = np.unique(np.r_[np.linspace(0, n - 1, max_points).astype(int)])
        return x[idx], y[idx]
    buckets = max(1, max_points // 2)
    size = -(-n // buckets)
    padded = np.full(size * buckets, np.nan)
    padded[:n] = y
    rows = padded.reshape(buckets, size)
    finite = np.isfinite(rows)
    lo = np.argmin(np.where(finite, rows, np.inf), axis=1)
    hi = np.argmax(np.where(finite, rows, -np.inf), axis=1)
    base = np.arange(buckets) * size
    idx = np.unique(np.r_[base + lo, base + hi])
    idx = idx[idx < n]
    return x[idx], y[idx]


# ---- colours ------------------------------------------------------------------------------------------
def _rgba(color: Any, alpha: float | None = None) -> str:
    from matplotlib.colors import to_rgba

    r, g, b, a = to_rgba(color)
    if alpha is not None:
        a = alpha
    return f"rgba({round(r * 255)},{round(g * 255)},{round(b * 255)},{a:.3g})"


def _first_color(colors: Any, default: str = "#1f77b4") -> Any:
    arr = np.asarray(colors)
    if arr.size == 0:
        return default
    return arr[0] if arr.ndim == 2 else arr


# ---- the conversion -----------------------------------------------------------------------------------
class _Axes:
    """One matplotlib axes as a Plotly subplot: its axis names and the references of its shapes."""

    def __init__(self, ax: Any, n: int, legend: str | None) -> None:
        self.ax = ax
        self.x = "x" if n == 1 else f"x{n}"
        self.y = "y" if n == 1 else f"y{n}"
        self.legend = legend

    def refs(self, transform: Any) -> tuple[str, str] | None:
        """(xref, yref) of a transform the axes uses; None for any other (figure-level, offsets, ...)."""
        ax = self.ax
        if transform == ax.transData:
            return self.x, self.y
        if transform == ax.get_xaxis_transform():
            return self.x, f"{self.y} domain"
        if transform == ax.get_yaxis_transform():
            return f"{self.x} domain", self.y
        if transform == ax.transAxes:
            return f"{self.x} domain", f"{self.y} domain"
        return None


def _axis_layout(ax: Any, which: str, domain: tuple[float, float], anchor: str) -> dict[str, Any]:
    scale = getattr(ax, f"get_{which}scale")()
    lo, hi = getattr(ax, f"get_{which}lim")()
    log = scale == "log"
    rng = [float(np.log10(lo)), float(np.log10(hi))] if log and lo > 0 and hi > 0 else [float(lo), float(hi)]
    axis = getattr(ax, f"{which}axis")
    return {"domain": [round(float(domain[0]), 4), round(float(domain[1]), 4)], "anchor": anchor,
            "type": "log" if log else "linear", "range": rng, "autorange": False,
            "title": {"text": getattr(ax, f"get_{which}label")(), "font": {"size": 11}, "standoff": 4},
            "showgrid": bool(getattr(axis, "_major_tick_kw", {}).get("gridOn", True)), "gridcolor": "rgba(0,0,0,0.12)",
            "zeroline": False, "showline": True, "linecolor": "#444", "mirror": True, "ticks": "outside",
            "tickfont": {"size": 10}, "exponentformat": "power" if log else "B"}


def _line_traces(axes: _Axes, shapes: list, skipped: list) -> list[dict]:
    traces = []
    for line in axes.ax.get_lines():
        if not line.get_visible():
            continue
        x = np.asarray(line.get_xdata(orig=False), dtype=float)
        y = np.asarray(line.get_ydata(orig=False), dtype=float)
        refs = axes.refs(line.get_transform())
        style = {"color": _rgba(line.get_color(), line.get_alpha()), "width": round(max(line.get_linewidth(), 0.5) * 1.2, 2)}
        dash = _DASHES.get(str(line.get_linestyle()))
        if dash:
            style["dash"] = dash
        if refs is None:
            skipped.append("a line in non-data coordinates")
            continue
        if refs != (axes.x, axes.y):  # axvline / axhline: a shape spanning the axes
            if len(x) == 2:
                shapes.append({"type": "line", "xref": refs[0], "yref": refs[1], "x0": float(x[0]), "x1": float(x[1]),
                               "y0": float(y[0]), "y1": float(y[1]), "line": style, "layer": "above"})
            continue
        x, y = reduce_for_display(x, y)
        marker = line.get_marker()
        has_line = str(line.get_linestyle()) not in ("None", "none", "", " ")
        has_marker = marker not in (None, "None", "none", "", " ")
        mode = "+".join(m for m, on in (("lines", has_line), ("markers", has_marker)) if on) or "lines"
        trace = {"type": "scatter", "mode": mode, "x": encode(x), "y": encode(y), "xaxis": axes.x, "yaxis": axes.y,
                 "line": style, "hovertemplate": "%{x:.5g}, %{y:.5g}<extra>%{fullData.name}</extra>"}
        if has_marker:
            trace["marker"] = {"symbol": _MARKERS.get(str(marker), "circle"), "size": max(3.0, line.get_markersize()),
                               "color": _rgba(line.get_markerfacecolor())}
        _name(trace, line.get_label(), axes)
        traces.append(trace)
    return traces


def _name(trace: dict, label: str, axes: _Axes) -> None:
    if label and not label.startswith("_"):
        trace["name"] = label
        trace["showlegend"] = axes.legend is not None
        if axes.legend:
            trace["legend"] = axes.legend
    else:
        trace["name"] = ""
        trace["showlegend"] = False


def _collection_traces(axes: _Axes, skipped: list) -> list[dict]:
    from matplotlib.collections import LineCollection, PathCollection, PolyCollection, QuadMesh

    from matplotlib.contour import ContourSet
    from matplotlib.path import Path as MplPath

    traces = []
    for coll in axes.ax.collections:
        if not coll.get_visible():
            continue
        if isinstance(coll, ContourSet) and not coll.filled:  # contour lines: each level's path, split at MOVETO
            colors = coll.get_edgecolor()
            for k, path in enumerate(coll.get_paths()):
                xs, ys = [], []
                for vertex, code in zip(path.vertices, path.codes if path.codes is not None else
                                        [MplPath.LINETO] * len(path.vertices)):
                    if code == MplPath.MOVETO and xs:
                        xs.append(np.nan)
                        ys.append(np.nan)
                    xs.append(vertex[0])
                    ys.append(vertex[1])
                if xs:
                    traces.append({"type": "scatter", "mode": "lines", "x": encode(xs), "y": encode(ys),
                                   "xaxis": axes.x, "yaxis": axes.y, "hoverinfo": "skip", "showlegend": False,
                                   "line": {"color": _rgba(colors[k % len(colors)] if len(colors) else "k"),
                                            "width": 2}})
        elif isinstance(coll, QuadMesh):
            traces += _quadmesh(coll, axes)
        elif isinstance(coll, PathCollection) and axes.refs(coll.get_offset_transform()) == (axes.x, axes.y):
            xy = np.asarray(coll.get_offsets(), dtype=float).reshape(-1, 2)
            colors = coll.get_facecolors()
            marker = {"size": float(np.sqrt(np.mean(coll.get_sizes()))) if len(coll.get_sizes()) else 6.0}
            if coll.get_array() is not None and len(np.asarray(coll.get_array())) == len(xy):
                marker.update(color=encode(coll.get_array()), colorscale=_colorscale(coll.get_cmap()), showscale=False)
            elif len(colors) == len(xy) and len(xy) > 1 and not np.all(colors == colors[0]):
                marker["color"] = [_rgba(c) for c in colors]
            else:
                marker["color"] = _rgba(_first_color(colors))
            trace = {"type": "scatter", "mode": "markers", "x": encode(xy[:, 0]), "y": encode(xy[:, 1]),
                     "xaxis": axes.x, "yaxis": axes.y, "marker": marker,
                     "hovertemplate": "%{x:.5g}, %{y:.5g}<extra>%{fullData.name}</extra>"}
            _name(trace, coll.get_label(), axes)
            traces.append(trace)
        elif isinstance(coll, LineCollection) and axes.refs(coll.get_transform()) == (axes.x, axes.y):
            segments = coll.get_segments()
            colors = coll.get_colors()
            for i, seg in enumerate(segments):
                seg = np.asarray(seg, dtype=float)
                if len(seg) == 0:
                    continue
                trace = {"type": "scatter", "mode": "lines", "x": encode(seg[:, 0]), "y": encode(seg[:, 1]),
                         "xaxis": axes.x, "yaxis": axes.y, "hoverinfo": "skip",
                         "line": {"color": _rgba(colors[i % len(colors)] if len(colors) else "k"), "width": 1}}
                _name(trace, coll.get_label() if i == 0 else "", axes)
                traces.append(trace)
        elif isinstance(coll, PolyCollection) and axes.refs(coll.get_transform()) == (axes.x, axes.y):
            face = _rgba(_first_color(coll.get_facecolor()), coll.get_alpha())
            for i, path in enumerate(coll.get_paths()):
                v = np.asarray(path.vertices, dtype=float)
                trace = {"type": "scatter", "mode": "lines", "x": encode(v[:, 0]), "y": encode(v[:, 1]),
                         "xaxis": axes.x, "yaxis": axes.y, "fill": "toself", "fillcolor": face,
                         "line": {"width": 0}, "hoverinfo": "skip"}
                _name(trace, coll.get_label() if i == 0 else "", axes)
                traces.append(trace)
        else:
            skipped.append(type(coll).__name__)
    return traces


def _colorscale(cmap: Any, n: int = 11) -> list:
    return [[round(i / (n - 1), 4), _rgba(cmap(i / (n - 1)))] for i in range(n)]


def _quadmesh(coll: Any, axes: _Axes) -> list[dict]:
    coords = np.asarray(coll.get_coordinates(), dtype=float)  # (ny + 1, nx + 1, 2) cell corners
    z = np.asarray(coll.get_array(), dtype=float).reshape(coords.shape[0] - 1, coords.shape[1] - 1)
    xc = 0.5 * (coords[0, 1:, 0] + coords[0, :-1, 0])
    yc = 0.5 * (coords[1:, 0, 1] + coords[:-1, 0, 1])
    lo, hi = coll.get_clim()
    return [{"type": "heatmap", "x": encode(xc), "y": encode(yc), "z": z.round(8).tolist(), "xaxis": axes.x,
             "yaxis": axes.y, "colorscale": _colorscale(coll.get_cmap()), "zmin": lo, "zmax": hi, "showscale": False,
             "hovertemplate": "%{x:.4g}, %{y:.4g}: %{z:.4g}<extra></extra>"}]


def _image_traces(axes: _Axes) -> list[dict]:
    traces = []
    for im in axes.ax.images:
        z = np.asarray(im.get_array(), dtype=float)
        if z.ndim != 2:
            continue
        x0, x1, y0, y1 = im.get_extent()
        ny, nx = z.shape
        xs = x0 + (np.arange(nx) + 0.5) * (x1 - x0) / nx
        ys = y0 + (np.arange(ny) + 0.5) * (y1 - y0) / ny
        if im.origin == "upper":
            ys = ys[::-1]
        lo, hi = im.get_clim()
        traces.append({"type": "heatmap", "x": encode(xs), "y": encode(ys), "z": z.round(8).tolist(),
                       "xaxis": axes.x, "yaxis": axes.y, "colorscale": _colorscale(im.get_cmap()), "zmin": lo,
                       "zmax": hi, "showscale": False, "hovertemplate": "%{x:.4g}, %{y:.4g}: %{z:.4g}<extra></extra>"})
    return traces


def _patch_shapes(axes: _Axes, traces: list, skipped: list) -> list[dict]:
    from matplotlib.patches import Polygon, Rectangle

    shapes = []
    for patch in axes.ax.patches:
        if not patch.get_visible():
            continue
        refs = axes.refs(patch.get_data_transform())
        fill = _rgba(patch.get_facecolor())
        if isinstance(patch, Rectangle) and refs is not None:
            x, y = patch.get_xy()
            shapes.append({"type": "rect", "xref": refs[0], "yref": refs[1], "x0": float(x), "x1": float(x + patch.get_width()),
                           "y0": float(y), "y1": float(y + patch.get_height()), "fillcolor": fill,
                           "line": {"width": 0}, "layer": "below"})
        elif isinstance(patch, Polygon) and refs == (axes.x, axes.y):
            v = np.asarray(patch.get_xy(), dtype=float)
            traces.append({"type": "scatter", "mode": "lines", "x": encode(v[:, 0]), "y": encode(v[:, 1]),
                           "xaxis": axes.x, "yaxis": axes.y, "fill": "toself", "fillcolor": fill,
                           "line": {"width": 0}, "hoverinfo": "skip", "showlegend": False})
        else:
            skipped.append(type(patch).__name__)
    return shapes


def _texts(axes: _Axes, pos: Any) -> list[dict]:
    notes = []
    title = axes.ax.get_title()
    if title:
        notes.append({"text": title, "xref": "paper", "yref": "paper", "x": (pos.x0 + pos.x1) / 2, "y": pos.y1,
                      "xanchor": "center", "yanchor": "bottom", "showarrow": False, "font": {"size": 11}})
    from matplotlib.text import Annotation

    for text in axes.ax.texts:
        if not text.get_visible() or not text.get_text():
            continue
        if isinstance(text, Annotation):  # text beside a data point, offset in points
            if text.xycoords != "data" or text.anncoords not in ("offset points", "offset pixels", "data"):
                continue
            x, y = text.xy
            dx, dy = text.xyann if text.anncoords != "data" else (0.0, 0.0)
            scale = 96 / 72 if text.anncoords == "offset points" else 1.0
            notes.append({"text": text.get_text().replace("\n", "<br>"), "xref": axes.x, "yref": axes.y, "x": float(x),
                          "y": float(y), "xshift": dx * scale, "yshift": dy * scale, "showarrow": False,
                          "font": {"size": 9}, "xanchor": "left", "yanchor": "bottom", "align": "left"})
            continue
        refs = axes.refs(text.get_transform())
        if refs is None:
            continue
        x, y = text.get_position()
        notes.append({"text": text.get_text().replace("\n", "<br>"), "xref": refs[0], "yref": refs[1], "x": float(x),
                      "y": float(y), "showarrow": False, "font": {"size": 9},
                      "xanchor": {"center": "center", "right": "right"}.get(text.get_horizontalalignment(), "left"),
                      "yanchor": {"top": "top", "center": "middle", "center_baseline": "middle"}.get(
                          text.get_verticalalignment(), "bottom")})
    return notes


def _legend_place(fig: Any, ax: Any, pos: Any) -> dict[str, Any]:
    """Where matplotlib put the axes' legend (its "best" place avoids the data), as a Plotly legend."""
    try:
        box = ax.get_legend().get_window_extent(fig.canvas.get_renderer()).transformed(ax.transAxes.inverted())
        right = box.x0 + box.x1 > 1.0  # anchored on its nearer side, so that a wider Plotly legend stays inside
        fx = min(max(box.x1 if right else box.x0, 0.0), 1.0)
        top = box.y0 + box.y1 > 1.0
        fy = min(max(box.y1 if top else box.y0, 0.0), 1.0)
    except (AttributeError, RuntimeError, TypeError):  # no renderer on this backend: the top right corner
        fx, fy, right, top = 1.0, 1.0, True, True
    return {"x": pos.x0 + fx * (pos.x1 - pos.x0), "y": pos.y0 + fy * (pos.y1 - pos.y0), "xref": "paper",
            "yref": "paper", "xanchor": "right" if right else "left", "yanchor": "top" if top else "bottom", "bgcolor": "rgba(255,255,255,0.75)",
            "bordercolor": "rgba(0,0,0,0.2)", "borderwidth": 1, "font": {"size": 9}}


class _Frame:
    """Axes positions rescaled so that the axes together fill Plotly's plot area: matplotlib's positions are
    fractions of the whole figure, labels included, while Plotly keeps its labels in its own margins."""

    def __init__(self, axes_list: list) -> None:
        boxes = [a.get_position() for a in axes_list] or [None]
        self.x0 = min((b.x0 for b in boxes if b is not None), default=0.0)
        self.x1 = max((b.x1 for b in boxes if b is not None), default=1.0)
        self.y0 = min((b.y0 for b in boxes if b is not None), default=0.0)
        self.y1 = max((b.y1 for b in boxes if b is not None), default=1.0)

    def position(self, ax: Any) -> Any:
        from matplotlib.transforms import Bbox

        b = ax.get_position()
        sx, sy = max(self.x1 - self.x0, 1e-9), max(self.y1 - self.y0, 1e-9)
        return Bbox([[(b.x0 - self.x0) / sx, (b.y0 - self.y0) / sy], [(b.x1 - self.x0) / sx, (b.y1 - self.y0) / sy]])


def plotly_spec(fig: Any) -> dict[str, Any]:
    """The Plotly ``{"data", "layout"}`` of a matplotlib figure (see the module docstring); ``"skipped"``
    lists the artists it could not carry over."""
    width, height = fig.get_size_inches()
    data: list[dict] = []
    layout: dict[str, Any] = {"height": int(round(height * PIXELS_PER_INCH)) + 40, "autosize": True,
                              "margin": {"l": 60, "r": 20, "t": 50, "b": 40}, "hovermode": "closest",
                              "plot_bgcolor": "white", "paper_bgcolor": "white", "font": {"size": 11},
                              "annotations": [], "shapes": [], "showlegend": False}
    skipped: list[str] = []
    axes_list = [a for a in fig.axes if a.get_visible() and not hasattr(a, "_colorbar")]
    names: dict[int, _Axes] = {}
    legends = 0
    frame = _Frame(axes_list)
    for n, ax in enumerate(axes_list, start=1):
        legend = None
        if ax.get_legend() is not None:
            legends += 1
            legend = "legend" if legends == 1 else f"legend{legends}"
        a = names[id(ax)] = _Axes(ax, n, legend)
        pos = frame.position(ax)
        xkey, ykey = ("xaxis", "yaxis") if n == 1 else (f"xaxis{n}", f"yaxis{n}")
        layout[xkey] = _axis_layout(ax, "x", (pos.x0, pos.x1), a.y)
        layout[ykey] = _axis_layout(ax, "y", (pos.y0, pos.y1), a.x)
        if legend:
            layout["showlegend"] = True
            layout[legend] = _legend_place(fig, ax, pos)
        if ax.get_aspect() == 1.0:
            layout[ykey].update(scaleanchor=a.x, scaleratio=1)
            layout[xkey]["constrain"] = "domain"
        traces = _image_traces(a)
        traces += _collection_traces(a, skipped)
        layout["shapes"] += _patch_shapes(a, traces, skipped)
        traces += _line_traces(a, layout["shapes"], skipped)
        data += traces
        layout["annotations"] += _texts(a, pos)
    for n, ax in enumerate(axes_list, start=1):  # shared axes zoom together, as in matplotlib
        for which in ("x", "y"):
            siblings = getattr(ax, f"get_shared_{which}_axes")().get_siblings(ax)
            first = min((names[id(s)] for s in siblings if id(s) in names), key=lambda s: axes_list.index(s.ax))
            if first.ax is not ax:
                key = f"{which}axis{'' if n == 1 else n}"
                layout[key]["matches"] = getattr(first, which)
    suptitle = getattr(fig, "_suptitle", None)
    if suptitle is not None and suptitle.get_text():
        layout["title"] = {"text": suptitle.get_text(), "x": 0.5, "font": {"size": 13}}
        layout["margin"]["t"] = 70
    # non-finite numbers (an empty map cell, a range of no data) as null, which Plotly draws as a gap
    return strict_json({"data": data, "layout": layout, "width": int(round(width * PIXELS_PER_INCH * 1.4)),
                        "skipped": sorted(set(skipped))})
