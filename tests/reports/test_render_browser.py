"""The report pages opened in a real browser (headless Chromium through selenium): every image
loads, no Markdown syntax is left in the visible text, every table has its rows, the page has a
title and headings. Each committed report under ``reports/`` and one freshly generated sweep
report; a screenshot of each (its first screen) is saved in the test's tmp dir.

Needs Debian's ``chromium`` and ``chromium-driver`` (``.ci/run`` installs them). Without them
the test skips and says why, except under ``CI=true``, where it fails.
"""

import os
import re
import shutil
import tempfile
from pathlib import Path

import pytest

from tests.cli.conftest import run_cli

REPORTS = Path(__file__).resolve().parents[2] / "reports"
COMMITTED = ("paper", "sync-benefit", "gain-sweep", "robustness")
CHROMIUM = "/usr/bin/chromium"
CHROMEDRIVER = "/usr/bin/chromedriver"
#: Chromium's switches for a closed network and a root user: without them it waits on
#: network services (or refuses to start as root) and the test hangs.
CHROMIUM_SWITCHES = (
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--window-size=1280,900",
)
#: Markdown syntax that must not survive into the visible text of a page.
MARKDOWN_MARKERS = {
    "bold": re.compile(r"\*\*"),
    "code": re.compile(r"`"),
    "image": re.compile(r"!\["),
    "link": re.compile(r"\]\("),
    "footnote": re.compile(r"\[\^"),
    "heading": re.compile(r"^#{1,6} ", re.MULTILINE),
    "table rule": re.compile(r"\|\s*---"),
    "list item": re.compile(r"^- ", re.MULTILINE),
    "escape": re.compile(r"\\[*_`|\[<]"),
}


def _missing_browser() -> str | None:
    missing = [path for path in (CHROMIUM, CHROMEDRIVER) if not Path(path).exists()]
    try:
        import selenium  # noqa: F401
    except ImportError:
        missing.append("the selenium package")
    return ", ".join(missing) if missing else None


@pytest.fixture(scope="module")
def browser():
    """One headless Chromium for the module, with a fresh profile."""
    missing = _missing_browser()
    if missing:
        if os.environ.get("CI") == "true":
            pytest.fail(f"CI=true but the browser test cannot run: missing {missing}")
        pytest.skip(
            f"no browser to open the reports in: missing {missing} (apt-get install "
            "chromium chromium-driver; .ci/run does)"
        )
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    profile = tempfile.mkdtemp(prefix="prr-chromium-")
    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for switch in (*CHROMIUM_SWITCHES, f"--user-data-dir={profile}"):
        options.add_argument(switch)
    driver = webdriver.Chrome(service=Service(executable_path=CHROMEDRIVER), options=options)
    driver.set_page_load_timeout(120)
    yield driver
    driver.quit()
    shutil.rmtree(profile, ignore_errors=True)


def markdown_tables(markdown: str) -> list[tuple[int, int]]:
    """``(columns, body rows)`` of each pipe table of a Markdown text, in order."""
    tables, block = [], []
    for line in [*markdown.splitlines(), ""]:
        if line.startswith("|"):
            block.append(line)
        elif block:
            columns = len(re.split(r"(?<!\\)\|", block[0])) - 2
            tables.append((columns, len(block) - 2))
            block = []
    return tables


def check_page(driver, report_dir: Path, screenshot: Path) -> dict:
    """Open ``report_dir/report.html`` and check it against its ``report.md``.

    Returns
    -------
    dict
        What was seen: title, heading counts, images, tables, page size in bytes.
    """
    from selenium.common.exceptions import TimeoutException
    from selenium.webdriver.support.ui import WebDriverWait

    page, markdown = report_dir / "report.html", (report_dir / "report.md").read_text()
    driver.get(page.as_uri())
    # A page of several MB (inline figures) can still be parsing when get returns on a busy
    # machine (4 of 18 sections counted once): wait until the document is complete and holds
    # every section, then read it (a page that never does fails the checks below).
    sections = len(re.findall(r"^## ", markdown, re.MULTILINE))
    script = "return [document.readyState, document.querySelectorAll('h2').length]"
    try:
        WebDriverWait(driver, 120, poll_frequency=0.5).until(
            lambda d: d.execute_script(script) == ["complete", sections]
        )
    except TimeoutException:
        pass
    seen = driver.execute_script(
        """
        const images = Array.from(document.images);
        return {
          title: document.title,
          h1: Array.from(document.querySelectorAll('h1')).map(h => h.innerText),
          h2: document.querySelectorAll('h2').length,
          images: images.map(i => [i.complete, i.naturalWidth, i.alt]),
          tables: Array.from(document.querySelectorAll('table')).map(t => [
            t.tHead ? t.tHead.rows[0].cells.length : 0,
            t.tBodies.length ? t.tBodies[0].rows.length : 0]),
          text: document.body.innerText,
        };
        """
    )
    driver.save_screenshot(str(screenshot))
    title = markdown.splitlines()[0].removeprefix("# ")
    assert seen["title"] == title and seen["h1"] == [title]
    assert seen["h2"] == sections > 0
    assert len(seen["images"]) == len(re.findall(r"^!\[", markdown, re.MULTILINE))
    for complete, width, alt in seen["images"]:
        assert complete and width > 0, f"image {alt!r} did not load"
    assert [tuple(table) for table in seen["tables"]] == markdown_tables(markdown)
    for name, marker in MARKDOWN_MARKERS.items():
        found = marker.search(seen["text"])
        context = seen["text"][max(found.start() - 40, 0) : found.end() + 40] if found else ""
        assert found is None, f"{name} syntax in the visible text: {context!r}"
    assert screenshot.stat().st_size > 10_000  # a picture with content, not a blank page
    return {**seen, "bytes": page.stat().st_size}


@pytest.mark.parametrize("name", COMMITTED)
def test_committed_report_reads_in_a_browser(browser, name, tmp_path):
    seen = check_page(browser, REPORTS / name, tmp_path / f"{name}.png")
    print(
        f"{name}: {seen['bytes'] / 1e6:.2f} MB, {len(seen['images'])} images, "
        f"{len(seen['tables'])} tables, {seen['h2']} sections; screenshot {tmp_path / name}.png"
    )


def test_freshly_generated_report_reads_in_a_browser(browser, tmp_path):
    # A sweep with a condition (the payload), so that the report has figures as well as
    # tables; its report is written by the end-of-sweep callback, as after any sweep.
    process = run_cli(
        [
            "--multirun",
            "controller=as,adaptive",
            "payload=none,one_kg",
            f"hydra.sweep.dir={tmp_path}/sweep",
            "report.name=fresh",
            f"report.out_root={tmp_path}/reports",
        ],
        cwd=tmp_path,
    )
    assert process.returncode == 0, process.stderr
    seen = check_page(browser, tmp_path / "reports" / "fresh", tmp_path / "fresh.png")
    assert seen["images"] and seen["tables"]
    print(f"fresh: {seen['bytes'] / 1e6:.2f} MB; screenshot {tmp_path / 'fresh.png'}")
