"""A written HTML report as a reader's browser shows it: headless Chromium driven by Playwright.

:func:`inspect_page` opens a page from the file system (no server), takes a screenshot of the first
screen, then scrolls to every figure the way a reader does — which is what makes the page's lazy figures
draw — and reports what the browser holds: console and page errors, requests that would leave the machine, each figure's drawn size and SVG
nodes, each image's decoded size, every table's row count, the internal links whose target is missing, and
the load and draw times. The tests and ``benchmarks/html_report.py`` read the same report.

Chromium is Debian's ``/usr/bin/chromium`` (``$TRACTIONOSC_CHROMIUM`` names another), started with the
flags that keep it off the network (no background networking, component updates or sync) and without its
sandbox, which needs privileges a CI container lacks. Playwright's own browser download is not used.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterator

#: Chromium's switches (written without their leading dashes: they are the browser's, not tractionosc's options).
CHROMIUM_ARGS = tuple("-" * 2 + flag for flag in (
    "headless=new", "no-sandbox", "disable-gpu", "disable-background-networking", "disable-component-update",
    "disable-sync", "no-first-run", "disable-quic"))

#: Counts what the page shows, in the page: figures (drawn SVG of Plotly, or a canvas), images, tables, links.
_SURVEY = """() => {
  const box = el => { const r = el.getBoundingClientRect(); return [r.width, r.height]; };
  const figures = [...document.querySelectorAll(".plot")].map(el => {
    const svg = el.querySelector("svg.main-svg");
    const [w, h] = svg ? box(svg) : [0, 0];
    return {name: el.dataset.figure, width: w, height: h, traces: el.querySelectorAll("g.trace").length,
            drawn: !!el.dataset.drawn};
  });
  const images = [...document.querySelectorAll("img")].map(im => ({src: im.getAttribute("src"),
    width: im.naturalWidth, height: im.naturalHeight}));
  const tables = [...document.querySelectorAll("main table")].map(t => ({
    header: [...t.querySelectorAll("thead th")].map(th => th.textContent.trim()),
    rows: t.querySelectorAll("tbody tr").length}));
  const broken = [...document.querySelectorAll('a[href^="#"]')].map(a => a.getAttribute("href"))
    .filter(h => !document.getElementById(decodeURIComponent(h.slice(1))));
  const anchors = document.querySelectorAll('a[href^="#"]').length;
  return {figures, images, tables, broken, anchors};
}"""


def chromium_path() -> str | None:
    """The Chromium executable to drive, or None where there is none."""
    named = os.environ.get("TRACTIONOSC_CHROMIUM")
    if named:
        return named if Path(named).exists() else None
    return shutil.which("chromium") or shutil.which("chromium-browser")


def browser_missing() -> str | None:
    """Why a browser check cannot run here (None when it can)."""
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError:
        return "Playwright is not installed (pip install -e '.[test]')"
    if chromium_path() is None:
        return "no Chromium executable (Debian: apt-get install chromium; or set TRACTIONOSC_CHROMIUM)"
    return None


@dataclass
class PageReport:
    """What the browser showed of one page."""

    errors: list[str] = field(default_factory=list)
    figures: list[dict[str, Any]] = field(default_factory=list)
    images: list[dict[str, Any]] = field(default_factory=list)
    tables: list[dict[str, Any]] = field(default_factory=list)
    broken_links: list[str] = field(default_factory=list)
    network: list[str] = field(default_factory=list)  # requests for anything but local files and inline data
    internal_links: int = 0
    first_screen: bytes = b""
    load_seconds: float = 0.0
    draw_seconds: float = 0.0
    page_bytes: int = 0


@contextlib.contextmanager
def chromium_page(width: int = 1400, height: int = 900) -> Iterator[Any]:
    """A Playwright page in headless Chromium; ``page.errors`` collects console errors and uncaught exceptions,
    ``page.network`` every request that leaves the machine."""
    from playwright.sync_api import sync_playwright

    executable = chromium_path()
    if executable is None:
        raise RuntimeError(browser_missing())
    with sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=executable, args=list(CHROMIUM_ARGS))
        try:
            page = browser.new_page(viewport={"width": width, "height": height})
            errors: list[str] = []
            page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
            page.on("pageerror", lambda e: errors.append(str(e)))
            requests: list[str] = []
            page.on("request", lambda r: requests.append(r.url)
                    if not r.url.startswith(("file:", "data:", "blob:", "about:")) else None)
            page.errors, page.network = errors, requests
            yield page
        finally:
            browser.close()


def inspect_page(path: str | Path, *, timeout_ms: int = 60_000) -> PageReport:
    """Open ``path`` in headless Chromium and report what it shows (see the module docstring)."""
    path = Path(path).resolve()
    report = PageReport(page_bytes=path.stat().st_size)
    with chromium_page() as page:
        page.set_default_timeout(timeout_ms)
        start = time.perf_counter()
        page.goto(path.as_uri(), wait_until="load")
        report.load_seconds = time.perf_counter() - start
        page.wait_for_timeout(300)  # the figures in view draw on the observer's first callback
        report.first_screen = page.screenshot()
        start = time.perf_counter()
        for plot in page.locator(".plot").all():
            plot.scroll_into_view_if_needed()
            plot.locator("svg.main-svg").first.wait_for(state="attached")
        report.draw_seconds = time.perf_counter() - start
        for image in page.locator("img").all():
            image.scroll_into_view_if_needed()
        page.wait_for_function("() => [...document.images].every(i => i.complete)")
        survey = page.evaluate(_SURVEY)
        report.errors, report.network = list(page.errors), list(page.network)
    report.figures, report.images, report.tables = survey["figures"], survey["images"], survey["tables"]
    report.broken_links, report.internal_links = survey["broken"], survey["anchors"]
    return report
