"""The report in a real browser: headless Chromium driven by Selenium, and its printed PDF.

Chromium and its driver come from the system (Debian's ``chromium`` and ``chromium-driver``
packages, which ``make test`` installs when missing); nothing is downloaded at run time.
"""

from __future__ import annotations

import base64
import os
import shutil
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING

from papa_analysis.errors import PapaError

if TYPE_CHECKING:
    from selenium.webdriver.chrome.webdriver import WebDriver

#: Executable names of Chromium and its WebDriver, tried in order on ``PATH``.
BROWSERS = ("chromium", "chromium-browser", "google-chrome", "chrome")
DRIVERS = ("chromedriver",)
#: The printed page: A4 with the margins of the report's print stylesheet (centimetres).
PAGE_CM = (21.0, 29.7)
MARGIN_CM = 1.2


class BrowserUnavailableError(PapaError):
    """Headless Chromium or its driver is not installed."""


def find_browser() -> tuple[str, str]:
    """Paths of the Chromium executable and of ``chromedriver``.

    ``PAPA_CHROMIUM`` and ``PAPA_CHROMEDRIVER`` override the search of ``PATH``.

    Returns
    -------
    (str, str)
        Browser and driver executables.

    Raises
    ------
    BrowserUnavailableError
        If either is missing, saying how to install them.

    Examples
    --------
    >>> browser, driver = find_browser()  # doctest: +SKIP
    >>> issubclass(BrowserUnavailableError, PapaError)  # what the CLI catches and explains
    True
    """
    browser = _executable(os.environ.get("PAPA_CHROMIUM"), BROWSERS)
    driver = _executable(os.environ.get("PAPA_CHROMEDRIVER"), DRIVERS)
    missing = [n for n, p in (("Chromium", browser), ("chromedriver", driver)) if not p]
    if missing:
        raise BrowserUnavailableError(
            f"{' and '.join(missing)} not found on PATH (looked for {', '.join(BROWSERS)} and "
            f"{', '.join(DRIVERS)}). On Debian or Ubuntu: `apt-get install chromium "
            "chromium-driver`; elsewhere install Chromium and its matching chromedriver, or "
            "set PAPA_CHROMIUM and PAPA_CHROMEDRIVER. Without them, open index.html in a "
            "browser and use its Print → Save as PDF."
        )
    return str(browser), str(driver)


def _executable(override: str | None, names: tuple[str, ...]) -> str | None:
    """The override when it is an executable, else the first of ``names`` on ``PATH``."""
    if override:
        return shutil.which(override)
    return next((p for p in map(shutil.which, names) if p), None)


@contextmanager
def headless_chromium(width: int = 1280, height: int = 900) -> Iterator[WebDriver]:
    """A headless Chromium session of the given window size, closed on exit.

    The browser's console is recorded (``driver.get_log("browser")``).

    Parameters
    ----------
    width, height : int
        Window size in CSS pixels.

    Yields
    ------
    selenium.webdriver.chrome.webdriver.WebDriver

    Raises
    ------
    BrowserUnavailableError
        If Chromium or chromedriver is missing.

    Examples
    --------
    >>> with headless_chromium(width=1280) as driver:  # doctest: +SKIP
    ...     driver.get(Path("reports/default-study/index.html").resolve().as_uri())
    ...     driver.execute_script("return document.documentElement.scrollWidth")
    1280
    """
    browser, driver_path = find_browser()
    from selenium import webdriver  # deferred: only the browser commands need Selenium
    from selenium.webdriver.chrome.service import Service

    options = webdriver.ChromeOptions()
    options.binary_location = browser
    for flag in (
        "--headless=new",
        "--no-sandbox",  # root in containers and CI cannot use Chromium's sandbox
        "--disable-dev-shm-usage",
        "--disable-gpu",
        "--hide-scrollbars",
        f"--window-size={width},{height}",
    ):
        options.add_argument(flag)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(options=options, service=Service(executable_path=driver_path))
    try:
        yield driver
    finally:
        driver.quit()


def print_pdf(html_path: str | Path, pdf_path: str | Path) -> Path:
    """Print a page to PDF as the browser's "Save as PDF" does (A4, the print stylesheet).

    Parameters
    ----------
    html_path : str or Path
        The page, e.g. a report's ``index.html``.
    pdf_path : str or Path
        Where to write the PDF.

    Returns
    -------
    Path
        ``pdf_path``.

    Raises
    ------
    BrowserUnavailableError
        If Chromium or chromedriver is missing.

    Examples
    --------
    >>> print_pdf("reports/default-study/index.html", "report.pdf")  # doctest: +SKIP
    PosixPath('report.pdf')
    """
    from selenium.webdriver.common.print_page_options import PrintOptions

    options = PrintOptions()
    options.page_width, options.page_height = PAGE_CM
    options.margin_top = options.margin_bottom = MARGIN_CM
    options.margin_left = options.margin_right = MARGIN_CM
    options.background = True
    with headless_chromium() as driver:
        driver.get(Path(html_path).resolve().as_uri())
        data = driver.print_page(options)
    target = Path(pdf_path)
    target.write_bytes(base64.b64decode(data))
    return target
