"""``report/index.html``: the Markdown report as one self-contained page with interactive figures.

The page is the same text as ``summary.md`` (rendered by markdown-it-py, CommonMark with tables), with a
table of contents, and each figure for which :mod:`.interactive` recorded a Plotly specification drawn by
Plotly.js (zoom, pan, hover; the PNG stays one click away). It opens from the file system with no server and
no network: Plotly.js (from the ``plotly`` package, MIT licence) and the figure data are inlined, and the
only files it refers to are the PNGs beside it in ``figures/``. Figures are drawn when they scroll into
view, so the page is usable at once although it holds some forty figures (``docs/decisions.md``,
"HTML report": page weight and load time measured against Bokeh).
"""

from __future__ import annotations

import html
import json
import re
import unicodedata
from pathlib import Path
from typing import Any

from ..io_utils import write_text_atomic

STYLE = """
body{font-family:system-ui,-apple-system,"Segoe UI",Roboto,sans-serif;margin:0;color:#1b1b1b;line-height:1.45}
#toc{position:fixed;top:0;left:0;bottom:0;width:17rem;overflow-y:auto;padding:1rem;background:#f6f7f9;
border-right:1px solid #ddd;font-size:.85rem;box-sizing:border-box}
#toc ul{list-style:none;padding-left:.8rem;margin:.2rem 0}#toc>ul{padding-left:0}
#toc a{color:#204a87;text-decoration:none}#toc a:hover{text-decoration:underline}
main{margin-left:17rem;padding:1rem 2rem 4rem;max-width:72rem}
table{border-collapse:collapse;margin:.8rem 0;font-size:.85rem;display:block;overflow-x:auto}
th,td{border:1px solid #ccc;padding:.25rem .5rem;vertical-align:top}th{background:#eef1f5}
tr:nth-child(even) td{background:#fafbfc}code{background:#f1f3f5;padding:0 .2rem;border-radius:3px}
figure{margin:1rem 0;border:1px solid #e3e3e3;border-radius:4px;padding:.3rem}
figcaption{font-size:.8rem;color:#555;padding:.2rem .4rem}.plot{min-height:200px}
td figure{margin:0;min-width:44rem}img{max-width:100%}h1,h2,h3{scroll-margin-top:.5rem}
@media (max-width:900px){#toc{position:static;width:auto;height:auto}main{margin-left:0}}
"""

RENDER = """
(function(){
  var specs = JSON.parse(document.getElementById("tractionosc-figures").textContent);
  var config = {responsive: true, displaylogo: false, scrollZoom: false,
                toImageButtonOptions: {format: "png", scale: 2}};
  function draw(el){
    if (el.dataset.drawn) return;
    el.dataset.drawn = "1";
    var spec = specs[el.dataset.figure];
    Plotly.newPlot(el, spec.data, spec.layout, config);
  }
  window.tractionoscDrawAll = function(){ document.querySelectorAll(".plot").forEach(draw); };
  if ("IntersectionObserver" in window){
    var seen = new IntersectionObserver(function(entries){
      entries.forEach(function(e){ if (e.isIntersecting){ seen.unobserve(e.target); draw(e.target); } });
    }, {rootMargin: "600px 0px"});
    document.querySelectorAll(".plot").forEach(function(el){ seen.observe(el); });
  } else { window.tractionoscDrawAll(); }
  window.addEventListener("beforeprint", window.tractionoscDrawAll);
})();
"""


def plotly_js() -> str:
    """The minified Plotly.js of the installed ``plotly`` package (inlined in the page)."""
    from plotly.offline import get_plotlyjs

    return get_plotlyjs()


def slug(text: str, taken: set[str]) -> str:
    """A unique, readable id for a heading (letters, digits and hyphens; a suffix where it repeats)."""
    plain = unicodedata.normalize("NFKD", text).encode("ascii", "ignore").decode("ascii").lower()
    base = re.sub(r"[^a-z0-9]+", "-", plain).strip("-") or "section"
    name, k = base, 2
    while name in taken:
        name, k = f"{base}-{k}", k + 1
    taken.add(name)
    return name


def _script_json(value: Any) -> str:
    """JSON safe inside a ``<script>`` element (no ``</`` sequence can end it early)."""
    return json.dumps(value, separators=(",", ":"), allow_nan=False).replace("</", "<\\/")


def render_html(markdown: str, specs: dict[str, dict], *, title: str = "tractionosc report",
                figure_folder: str = "figures") -> str:
    """The page for the Markdown ``markdown``; images of ``figure_folder/NAME`` with a spec in ``specs`` become
    interactive figures, others stay images."""
    from markdown_it import MarkdownIt

    md = MarkdownIt("commonmark", {"html": False}).enable("table")
    tokens = md.parse(markdown)
    taken: set[str] = set()
    toc: list[tuple[int, str, str]] = []
    used: dict[str, dict] = {}
    for i, tok in enumerate(tokens):
        if tok.type == "heading_open":
            text = "".join(c.content for c in tokens[i + 1].children or [] if c.type in ("text", "code_inline"))
            anchor = slug(text, taken)
            tok.attrSet("id", anchor)
            toc.append((int(tok.tag[1]), anchor, text))
        if tok.type == "inline":
            for child in tok.children or []:
                if child.type == "image":
                    src = str(child.attrGet("src") or "")
                    name = src.rsplit("/", 1)[-1]
                    if src == f"{figure_folder}/{name}" and name in specs:
                        child.meta["figure"] = name
                        used[name] = {k: specs[name][k] for k in ("data", "layout")}
                        child.meta["width"] = specs[name].get("width")

    def image(renderer, tokens_, idx, options, env):
        tok = tokens_[idx]
        src = html.escape(str(tok.attrGet("src") or ""), quote=True)
        alt = html.escape(md.renderer.renderInlineAsText(tok.children or [], options, env), quote=True)
        name = tok.meta.get("figure")
        if not name:
            return f'<img src="{src}" alt="{alt}" loading="lazy">'
        key = html.escape(name, quote=True)
        width = f' style="max-width:{int(tok.meta["width"])}px"' if tok.meta.get("width") else ""
        return (f'<figure id="figure-{html.escape(Path(name).stem, quote=True)}"{width}><div class="plot" data-figure="{key}" '
                f'role="img" aria-label="{alt}"></div><figcaption>{alt} · <a href="{src}">PNG</a></figcaption></figure>')

    md.add_render_rule("image", image)
    body = md.renderer.render(tokens, md.options, {})
    toc_html = _toc(toc)
    return "\n".join([
        "<!DOCTYPE html>", '<html lang="en">', "<head>", '<meta charset="utf-8">',
        '<meta name="viewport" content="width=device-width, initial-scale=1">',
        f"<title>{html.escape(title)}</title>", f"<style>{STYLE}</style>",
        f"<script>{plotly_js()}</script>" if used else "", "</head>", "<body>",
        f'<nav id="toc" aria-label="contents"><strong>Contents</strong>{toc_html}</nav>', f"<main>{body}</main>",
        f'<script type="application/json" id="tractionosc-figures">{_script_json(used)}</script>',
        f"<script>{RENDER}</script>" if used else "", "</body>", "</html>", ""])


def _toc(entries: list[tuple[int, str, str]]) -> str:
    """Nested lists of links to the headings (levels 1–3)."""
    out, depth = [], 0
    for level, anchor, text in entries:
        if level > 3:
            continue
        while depth < level:
            out.append("<ul>")
            depth += 1
        while depth > level:
            out.append("</ul>")
            depth -= 1
        out.append(f'<li><a href="#{anchor}">{html.escape(text)}</a></li>')
    out += ["</ul>"] * depth
    return "".join(out)


def write_html(path: str | Path, markdown: str, specs: dict[str, dict], **kwargs: Any) -> Path:
    """Write :func:`render_html` atomically to ``path``."""
    return write_text_atomic(path, render_html(markdown, specs, **kwargs))
