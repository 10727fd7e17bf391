"""End to end in a real headless browser: the dashboard starts a session, the tablet follows.

A real server (`python -m server serve`, the simulated robot and child, fast timings) runs in
a subprocess on a free loopback port; Debian's chromium is driven by Playwright. Playwright's
own browser download is never used: chromium comes from apt (see .ci/run).
"""

from __future__ import annotations

import os
import re
from collections.abc import Iterator
from pathlib import Path

import pytest

from tests.server_process import Server
from tests.web.browser import (
    LAPTOP,
    NEEDS_CHROMIUM,
    SCREENSHOT_DIR,
    TABLET,
    chromium,
    collect_errors,
    screenshot,
)

pytestmark = NEEDS_CHROMIUM


@pytest.fixture(scope="module")
def server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[tuple[str, Path]]:
    """A real server with the simulated robot speaking instantly and short response windows,
    on an empty database (it prints a one-time password in its log), and its log."""
    env = {
        **os.environ,
        "COMPTINE_DATA_DIR": str(tmp_path_factory.mktemp("var")),
        "COMPTINE_ROBOT__TIME_SCALE": "0",
        "COMPTINE_DEMO": "false",
        "COMPTINE_RESPONSE_WINDOW_S": "1.0",
        "COMPTINE_HOLD_S": "0.2",
        "COMPTINE_BETWEEN_LINES_S": "0.2",
    }
    log = tmp_path_factory.mktemp("log") / "server.log"
    proc = Server(env, log)
    try:
        proc.start()
        yield proc.url, log
    finally:
        proc.stop()


def _one_time_password(log: Path) -> str:
    """The password the first run printed (what a newcomer reads on the console)."""
    for line in log.read_text().splitlines():
        if "one-time password:" in line:
            return line.split("one-time password:")[1].strip()
    raise AssertionError(f"no one-time password in the log:\n{log.read_text()}")


def test_a_session_started_on_the_dashboard_plays_on_the_tablet(server: tuple[str, Path]) -> None:
    server_url, log = server
    errors: list[str] = []
    with chromium() as browser:
        # The therapist's laptop: the first login, with the printed one-time password,
        # asks for a password of one's own, then goes straight on to the dashboard.
        laptop = browser.new_context(viewport={"width": 1440, "height": 900})
        dashboard = laptop.new_page()
        collect_errors(dashboard, errors, csp=True)
        dashboard.goto(f"{server_url}/dashboard")
        assert "/login" in dashboard.url
        dashboard.fill("input[name=username]", "admin")
        dashboard.fill("input[name=password]", _one_time_password(log))
        dashboard.click("button[type=submit]")
        dashboard.wait_for_url("**/account/password")
        dashboard.fill("input[name=current_password]", _one_time_password(log))
        dashboard.fill("input[name=new_password]", "my own long password")
        dashboard.fill("input[name=repeat_password]", "my own long password")
        dashboard.click("button[type=submit]")
        dashboard.wait_for_url("**/dashboard")
        assert dashboard.locator("#setup").is_visible()  # no second login asked

        # The tablet is another device: it opens the pairing address the account page shows.
        dashboard.goto(f"{server_url}/account")
        pairing_url = dashboard.locator("#tablet-url").inner_text()
        tablet = browser.new_context(viewport=TABLET).new_page()
        collect_errors(tablet, errors, csp=True)
        tablet.goto(pairing_url.replace("/tablet?", "/tablet?robot=1&"))
        tablet.wait_for_selector("body.idle", timeout=10_000)
        assert "pair=" not in tablet.url  # the token moved to a cookie

        dashboard.goto(f"{server_url}/dashboard")
        dashboard.wait_for_selector("#rhyme-select option[value='mains-en-lair']", state="attached")
        dashboard.fill("input[name=child_name]", "Léa")
        dashboard.select_option("#rhyme-select", "mains-en-lair")
        dashboard.fill("input[name=response_window_s]", "1")
        dashboard.click("#start-session")

        # The tablet shows the first line's picture, then moves on to another one.
        # Selectors, not wait_for_function: the pages' CSP refuses the eval it needs.
        tablet.wait_for_selector("body[data-picture*='hands_up']", timeout=20_000)
        assert tablet.locator("#words").inner_text() == "Mains en l'air"
        tablet.wait_for_selector(
            "body[data-picture]:not([data-picture='']):not([data-picture*='hands_up'])",
            timeout=60_000,
        )
        assert tablet.locator("#picture-frame img.current").count() == 1
        assert "playing" in (tablet.get_attribute("body", "class") or "")

        # The dashboard followed: running, and the first trial is in the log.
        assert dashboard.locator("#session-status").inner_text() == "running"
        dashboard.wait_for_selector("#trials tr", timeout=10_000)
        # The pose by its name in the interface's language, not its id.
        first_row = dashboard.locator("#trials tr").first.inner_text()
        assert "Hands up" in first_row
        # Issue 21 point 2: how close a failed trial came never reads as reached (under the
        # recogniser's threshold of 0.5, server/game/prompting/closeness.py).
        close = re.search(r"(\d+) % close", first_row)
        if close is not None and ("no response" in first_row or "incorrect" in first_row):
            assert int(close.group(1)) < 50, first_row

        # The emergency stop stays on screen on a 1440x900 laptop, scrolled down too.
        dashboard.evaluate("window.scrollTo(0, document.body.scrollHeight)")
        stop = dashboard.locator("#btn-estop").bounding_box()
        assert stop is not None and stop["y"] >= 0 and stop["y"] + stop["height"] <= 900
        dashboard.evaluate("window.scrollTo(0, 0)")

        # Esc is the emergency stop, from the keyboard.
        dashboard.keyboard.press("Escape")
        dashboard.wait_for_selector("#session-status:text-is('paused')", timeout=10_000)
        # The stop is latched, unmistakably, after a reload too; the release asks first
        # and leaves the session paused.
        dashboard.wait_for_selector("#stop-banner", state="visible", timeout=5_000)
        dashboard.reload()
        dashboard.wait_for_selector("#stop-banner", state="visible", timeout=10_000)
        assert dashboard.locator("#btn-pause").is_disabled()
        if SCREENSHOT_DIR:
            dashboard.set_viewport_size(LAPTOP)
            screenshot(dashboard, "dashboard-latched")
        dashboard.click("#release-stop")
        dashboard.click("#release-dialog button[value=cancel]")
        assert dashboard.locator("#stop-banner").is_visible(), "cancel keeps it stopped"
        dashboard.click("#release-stop")
        dashboard.click("#confirm-release")
        dashboard.wait_for_selector("#stop-banner", state="hidden", timeout=10_000)
        assert dashboard.locator("#session-status").inner_text() == "paused"

        # The children page adds a child; its report and personalisation pages open.
        dashboard.goto(f"{server_url}/children")
        dashboard.fill("#child-form input[name=display_name]", "Noé")
        dashboard.click("#save-child")
        dashboard.wait_for_selector("#children tr a[href^='/reports/children/']")
        report = dashboard.locator("#children tr a[href^='/reports/children/']").first
        child_id = (report.get_attribute("href") or "").rsplit("/", 1)[-1]
        dashboard.goto(f"{server_url}/reports/children/{child_id}")
        assert "Noé" in dashboard.content()
        dashboard.goto(f"{server_url}/children/{child_id}/personalise")
        dashboard.wait_for_load_state("networkidle")
    assert errors == []
