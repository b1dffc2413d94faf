"""The explorer in a real browser: Debian's Chromium, headless, driven by Playwright.

The page is served by `fullcar serve` (the binary in $FULLCAR_BIN); what it plots is checked
against what the same binary's `fullcar simulate` writes. Screenshots of every view go to
$FULLCAR_SCREENSHOTS (a temporary directory if unset), to be looked at.

Run: FULLCAR_BIN=target/release/fullcar pytest crates/fullcar-cli/tests/browser
"""

import csv
import os
import pathlib
import re
import subprocess
import tempfile

import pytest
from playwright.sync_api import sync_playwright

BIN = os.environ.get("FULLCAR_BIN", "target/release/fullcar")
CHROMIUM = os.environ.get("CHROMIUM", "/usr/bin/chromium")
# Without the background-networking flags Chromium keeps calling out, and a closed network
# refuses it many times at every start.
FLAGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]


@pytest.fixture(scope="module")
def shots():
    directory = os.environ.get("FULLCAR_SCREENSHOTS") or tempfile.mkdtemp(prefix="explorer-")
    path = pathlib.Path(directory)
    path.mkdir(parents=True, exist_ok=True)
    return path


@pytest.fixture(scope="module")
def server():
    process = subprocess.Popen(
        [BIN, "serve", "--port", "0"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )
    line = process.stdout.readline()
    match = re.search(r"http://127\.0\.0\.1:(\d+)/", line)
    assert match, f"no address in {line!r}"
    yield f"http://127.0.0.1:{match.group(1)}/"
    process.terminate()
    process.wait(timeout=10)


@pytest.fixture(scope="module")
def page(server):
    with sync_playwright() as playwright:
        browser = playwright.chromium.launch(executable_path=CHROMIUM, args=FLAGS)
        page = browser.new_page(viewport={"width": 1500, "height": 1000})
        page.errors = []
        page.on("console", lambda m: page.errors.append(m.text) if m.type == "error" else None)
        page.on("pageerror", lambda e: page.errors.append(str(e)))
        page.goto(server)
        wait_for_update(page, 0)
        yield page
        browser.close()


def updates(page):
    return page.evaluate("window.explorer.updates")


def wait_for_update(page, before):
    """Waits until the page has drawn an answer after `before` were drawn."""
    # A function, not an expression: the page's content security policy allows no eval.
    page.wait_for_function(f"() => window.explorer && window.explorer.updates > {before}", timeout=30000)
    error = page.inner_text("#error")
    assert error == "", error


def plotted_peak(page, view, chart, series):
    """The largest magnitude of a plotted series, as the page holds it."""
    return page.evaluate(
        f"Math.max(...window.explorer.plots['{view}'][{chart}].data[{series}].map(Math.abs))"
    )


def cli_peak(tmp, args, column):
    out = tmp / "run.csv"
    subprocess.run([BIN, "simulate", *args, "--out", str(out)], check=True, capture_output=True)
    with open(out, newline="") as f:
        return max(abs(float(row[column])) for row in csv.DictReader(f))


def test_the_page_loads_with_no_console_error(page, shots):
    assert page.title() == "fullcar explorer"
    # The fields are the core's settings table: Table 1's, then those beyond the paper.
    assert page.input_value("#field-m_c") == "2000"
    assert page.locator("#slider-c_wz").count() == 1
    page.screenshot(path=str(shots / "run.png"), full_page=True)
    assert page.errors == []


def test_the_damping_slider_moves_the_seat_acceleration_to_the_command_line_s(page, tmp_path):
    # r_dz_ddot is the first series of the first chart (after x).
    before = plotted_peak(page, "run", 0, 1)
    assert before == cli_peak(tmp_path, [], "r_dz_ddot")
    count = updates(page)
    page.locator("#slider-c_wz").fill("800")
    wait_for_update(page, count)
    c_wz = page.input_value("#field-c_wz")
    after = plotted_peak(page, "run", 0, 1)
    assert after != before
    # The plotted seat acceleration is `fullcar simulate --set c_wz=…`'s, to the last bit.
    assert after == cli_peak(tmp_path, ["--set", f"c_wz={c_wz}"], "r_dz_ddot")
    shown = page.inner_text("#peak-seat-z")
    assert float(shown) == pytest.approx(after, rel=1e-3)
    command = page.text_content("#command")
    assert f"--set c_wz={c_wz}" in command, command
    print(f"slider to plot: {page.evaluate('window.explorer.latency'):.0f} ms")
    assert page.errors == []


def test_an_uploaded_parameter_file_sets_the_car(page, tmp_path):
    car = tmp_path / "car.toml"
    car.write_text("m_c = 1500.0\nc_wz = 1800.0\ncontact = \"unilateral\"\n")
    count = updates(page)
    page.set_input_files("#car-file", str(car))
    wait_for_update(page, count)
    assert page.input_value("#field-m_c") == "1500"
    assert page.input_value("#field-contact") == "unilateral"
    plotted = plotted_peak(page, "run", 0, 1)
    assert plotted == cli_peak(tmp_path, ["--config", str(car)], "r_dz_ddot")
    assert page.errors == []


def test_every_view_draws(page, shots):
    # Table 1's car again (the upload before made the tyres unilateral, which the spectral
    # view refuses: it is the linear car's).
    count = updates(page)
    page.select_option("#car-preset", "")
    wait_for_update(page, count)
    for view in ["sweep", "tradeoff", "modes", "frf", "spectral"]:
        count = updates(page)
        page.click(f"#tabs button[data-view={view}]")
        wait_for_update(page, count)
        page.wait_for_timeout(300)
        page.screenshot(path=str(shots / f"{view}.png"), full_page=True)
    assert page.locator("#modes-table tr").count() > 10
    assert page.errors == []


def test_a_bad_value_is_said_in_one_line_and_the_page_goes_on(page):
    count = updates(page)
    page.click("#tabs button[data-view=run]")
    wait_for_update(page, count)
    count = updates(page)
    page.fill("#field-m_c", "-5")
    page.dispatch_event("#field-m_c", "change")
    page.wait_for_function(f"() => window.explorer.updates > {count}")
    error = page.inner_text("#error")
    assert "m_c = -5 is not allowed" in error, (error, page.inner_text("#status"))
    count = updates(page)
    page.fill("#field-m_c", "1200")
    page.dispatch_event("#field-m_c", "change")
    wait_for_update(page, count)
