"""The studio in a real browser: headless Chromium (the operating system's) driven by
Playwright, against ``pymoo-sgr studio`` started as a command on a free local port.

One walk through the page, as a designer would: load paper:1, move a target out of reach
and read the message beside the targets, move it back, run the search with the tiny
budget (a second run is refused while it goes), see the design, download its build
sheet and compare it byte for byte with what ``pymoo-sgr optimize`` writes for the same
task and seed, then start a long paper run and cancel it. No request leaves the machine.
The screenshots go to docs/images/studio_*.png (the docs' page "The studio" shows them).
"""

from __future__ import annotations

import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from playwright import sync_api as playwright

from conftest import run_cli

ROOT = Path(__file__).resolve().parents[1]
IMAGES = ROOT / "docs" / "images"
CHROMIUM = next(filter(None, (shutil.which(n) for n in ("chromium", "chromium-browser"))),
                None)
pytestmark = pytest.mark.skipif(
    CHROMIUM is None, reason="no chromium binary on this machine (install the OS package "
    "'chromium'; .ci/run does)")
#: A run of the search on a loaded two-core machine, kernels compiled, takes seconds; the
#: first ever run compiles them (minutes under load).
RUN_TIMEOUT_MS = 600_000


@pytest.fixture(scope="module")
def studio(tmp_path_factory):
    """(address, output folder) of a studio started as the command, stopped at the end."""
    out = tmp_path_factory.mktemp("studio") / "out"
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(
        filter(None, (str(ROOT), os.environ.get("PYTHONPATH"))))}
    proc = subprocess.Popen(
        [sys.executable, "-m", "pymoo_sgr.cli", "studio", "--port", "0", "--no-browser",
         "--out", str(out)], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True,
        env=env, cwd=tmp_path_factory.mktemp("cwd"))
    line = proc.stdout.readline()
    m = re.search(r"(http://127\.0\.0\.1:\d+/)", line)
    assert m, line
    yield m.group(1), out
    proc.send_signal(signal.SIGINT)
    try:
        proc.wait(timeout=30)
    except subprocess.TimeoutExpired:  # pragma: no cover
        proc.kill()


@pytest.fixture(scope="module")
def page(studio):
    url, _ = studio
    with playwright.sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=["--no-sandbox"])
        context = browser.new_context(viewport={"width": 1500, "height": 1000},
                                      accept_downloads=True)
        pg = context.new_page()
        pg.outside = []  # every request that does not go to the studio
        pg.on("request", lambda r: pg.outside.append(r.url) if not r.url.startswith(
            (url, "data:", "blob:")) else None)
        pg.goto(url)
        yield pg
        browser.close()


def _edit_cell(page, table: str, row: int, column: str, value: str) -> None:
    cell = page.locator(f"#{table} td[data-dash-column='{column}'][data-dash-row='{row}']")
    cell.click()
    page.keyboard.type(value)
    page.keyboard.press("Enter")


def _shot(page, name: str, selector: str | None = None) -> None:
    IMAGES.mkdir(parents=True, exist_ok=True)
    target = page.locator(selector) if selector else page
    target.screenshot(path=str(IMAGES / f"studio_{name}.png"))


def test_edit_run_download_and_cancel_in_a_browser(page, studio, tmp_path, capsys):
    _, out = studio
    clock = [time.monotonic()]

    def lap(name: str) -> None:  # how long each part took (shown with pytest -s)
        now = time.monotonic()
        sys.__stderr__.write(f"studio browser test: {name} {now - clock[0]:.1f} s\n")
        clock[0] = now
    # the command's files for paper:1, seed 1, the tiny budget (also compiles the kernels);
    # the studio runs on one worker too (the design does not depend on it; it is quicker)
    cli_out = tmp_path / "cli"
    code, _, err = run_cli(capsys, "optimize", "paper:1", "--budget", "tiny", "--seed", "1",
                           "--workers", "1", "--display", "none", "--out", str(cli_out))
    assert code == 0, err
    lap("the command's run")

    page.wait_for_selector("#task-status .good", timeout=120_000)
    assert "exactly paper:1" in page.inner_text("#task-status")
    _shot(page, "task", ".left")
    lap("page loaded")

    # a target out of reach: the validator's message beside the targets, the row marked
    _edit_cell(page, "targets", 0, "x", "3000")
    page.wait_for_selector("#msg-targets .problem >> text=farther than the robot can reach",
                           timeout=60_000)
    message = page.inner_text("#msg-targets")
    assert "targets[0].position: 3002 cm from the home base, farther than the robot can " \
           "reach: n_links · lmax = 20 · 70 = 1400 cm" in message
    assert "cannot run yet" in page.inner_text("#task-status")
    page.locator("#targets").scroll_into_view_if_needed()
    _shot(page, "problem", ".left")
    page.click("#run")  # refused: the task has problems
    page.wait_for_selector("#run-msg .problem >> text=the task has problems", timeout=30_000)

    # back where it was: the paper's task again
    _edit_cell(page, "targets", 0, "x", "145")
    page.wait_for_selector("#task-status .good", timeout=60_000)
    assert "exactly paper:1" in page.inner_text("#task-status")
    assert page.inner_text("#msg-targets").strip() == ""
    lap("edits")

    # run the search with the tiny budget; a second run is refused while it goes
    page.locator("#budget").click()
    page.get_by_role("option", name="tiny").click()
    page.fill("#f-workers", "1")  # one process: quicker for a tiny search; the same design
    page.press("#f-workers", "Tab")
    page.click("#run")
    page.wait_for_selector("#run-msg .note >> text=run 1 started", timeout=30_000)
    page.click("#run")
    page.wait_for_selector("#run-msg .problem >> text=run 1 is still going",
                           timeout=30_000)
    page.wait_for_selector("#design-state", timeout=RUN_TIMEOUT_MS)
    assert page.inner_text("#design-state").startswith("paper-task-1: feasible")
    assert "run 1: done" in page.inner_text("#progress-text")
    page.wait_for_selector("#per-target td[data-dash-column='target']")
    page.wait_for_timeout(1500)  # the 3D views drawn
    _shot(page, "design", ".right")
    lap("the studio's run")

    # the downloads are the command's own files, byte for byte
    for name in ("build_sheet.csv", "cutlist.csv", "drawing.svg", "design.png"):
        with page.expect_download() as got:
            page.click(f"#dl-{name.replace('.', '-')}")
        path = tmp_path / f"studio-{name}"
        got.value.save_as(path)
        assert path.read_bytes() == (cli_out / name).read_bytes(), name
    lap("downloads")

    # a long paper run, cancelled: its folder goes, the finished run's stays
    page.click("text=a paper setting")
    for field, value in (("workers", ""), ("setting", "4"), ("pop", "4"), ("gen", "100000")):
        page.fill(f"#f-{field}", value)
        page.press(f"#f-{field}", "Tab")
    page.click("#run")
    page.wait_for_selector("#progress-text >> text=run 2: running", timeout=RUN_TIMEOUT_MS)
    _shot(page, "running", "#run-panel")
    page.click("#cancel")
    page.wait_for_selector("#run-msg >> text=run 2 cancelled", timeout=60_000)
    page.wait_for_selector("#progress-text >> text=run 2: cancelled", timeout=30_000)
    assert [p.name for p in out.iterdir()] == ["001-paper-task-1-search-seed1"]
    assert page.outside == []
    lap("cancel")
