"""The report in a real browser (headless Chromium through Selenium): no console errors,
every image loads, no horizontal page overflow at 1280 px, every contents link resolves,
and the printed PDF stays short. Skipped, with the reason, only where Chromium or its
driver is not installed (``make test`` installs Debian's packages when it can)."""

from __future__ import annotations

import io
from pathlib import Path

import pytest

from papa_analysis.report.browser import (
    BrowserUnavailableError,
    find_browser,
    headless_chromium,
    print_pdf,
)

ROOT = Path(__file__).resolve().parents[2]

try:
    find_browser()
except BrowserUnavailableError as exc:
    pytest.skip(f"no headless browser: {exc}", allow_module_level=True)


@pytest.fixture(scope="module")
def report(small_report):
    return small_report.out / "index.html"


PAGE_STATE = """
const toc = [...document.querySelectorAll("nav a[href^='#']")].map(a => a.hash.slice(1));
return {
  scrollWidth: document.documentElement.scrollWidth,
  innerWidth: window.innerWidth,
  images: [...document.images].map(i => ({alt: i.alt, ok: i.complete && i.naturalWidth > 0})),
  toc: toc,
  unresolved: toc.filter(id => !document.getElementById(id)),
};
"""


def test_report_in_chromium(report):
    with headless_chromium(width=1280, height=900) as driver:
        driver.get(report.as_uri())
        state = driver.execute_script(PAGE_STATE)
        errors = [e for e in driver.get_log("browser") if e["level"] == "SEVERE"]
        shots = ROOT / "reports" / "browser-test"
        shots.mkdir(parents=True, exist_ok=True)
        driver.save_screenshot(str(shots / "first-screen.png"))
    assert errors == []
    assert len(state["images"]) >= 8
    assert [i["alt"] for i in state["images"] if not i["ok"]] == []
    assert state["scrollWidth"] <= state["innerWidth"], "the page scrolls sideways at 1280 px"
    assert len(state["toc"]) >= 10 and state["unresolved"] == []
    assert (shots / "first-screen.png").stat().st_size > 10_000


def test_printed_report_is_short(report, tmp_path):
    from pypdf import PdfReader

    pdf = print_pdf(report, tmp_path / "report.pdf")
    pages = len(PdfReader(io.BytesIO(pdf.read_bytes())).pages)
    # the small study's report holds every section and figure the default study's does;
    # its tables are shorter, but every table over 15 rows is folded out of the print anyway
    assert 4 <= pages <= 15, pages
