"""While the stop is latched only the release does anything on the dashboard; a server that
stops answering is a full-width warning, not a small label.

A real server (simulated robot at its real pace, simulated child) and Debian's chromium at a
1366x768 laptop screen, driven by Playwright (see browser.py).
"""

from __future__ import annotations

import signal
from pathlib import Path
from typing import TYPE_CHECKING

from tests.web.browser import LAPTOP, NEEDS_CHROMIUM, logged_in, press, screenshot, server_process

if TYPE_CHECKING:
    from playwright.sync_api import Page

pytestmark = NEEDS_CHROMIUM

CONTROLS = ("start", "pause-resume", "repeat", "previous", "skip", "override-menu", "stop")


def test_while_latched_every_control_but_the_release_is_off_and_the_keys_do_nothing(
    playing: tuple[Page, list[str]],
) -> None:
    page, errors = playing
    page.wait_for_selector("#phase:text-is('waiting for the child')", timeout=60_000)
    line = page.locator("#bar-line").inner_text()
    press(page, "Escape")
    page.wait_for_selector("#stop-banner:not([hidden])", timeout=10_000)
    for action in CONTROLS:
        button = page.locator(f'#commands [data-action="{action}"]')
        assert button.is_disabled(), f"{action} is enabled while latched"
    assert page.locator("#start-session").is_disabled()
    assert page.locator("#btn-estop").is_enabled()  # pressing again sends it again
    assert page.locator("#release-stop").is_enabled()
    screenshot(page, "dashboard-latched-controls")
    for key in ("s", "ArrowRight", "r", "ArrowLeft"):
        press(page, key)
    page.wait_for_timeout(1500)
    assert page.locator("#bar-line").inner_text() == line  # the game did not move
    assert "release it first" in page.locator("#command-error").inner_text()
    # The server refuses them too, whatever a page sends.
    refused = page.evaluate(
        """(async () => {
          const id = window.comptineDashboard.ui.state.session_id;
          const answer = await fetch(`/api/sessions/${id}/skip`, {method: "POST"});
          return [answer.status, (await answer.json()).detail];
        })()"""
    )
    assert refused[0] == 409 and "emergency stop is latched" in refused[1], refused
    # Released: the controls come back, the session still paused until Resume.
    page.click("#release-stop")
    page.click("#release-dialog button[value=release]")
    page.wait_for_selector("#stop-banner[hidden]", state="attached", timeout=10_000)
    assert page.locator('#commands [data-action="skip"]').is_enabled()
    assert page.locator("#session-status").inner_text() == "paused"
    assert errors == []


def test_a_server_that_stops_answering_fills_the_top_of_the_page(tmp_path: Path) -> None:
    with server_process(tmp_path) as server, logged_in(server.url) as (page, errors):
        assert page.locator("#server-lost").is_hidden()
        assert server.proc is not None
        server.proc.send_signal(signal.SIGKILL)
        server.proc.wait(10)
        page.wait_for_selector("#server-lost:not([hidden])", timeout=10_000)
        box = page.locator("#server-lost").bounding_box()
        assert box is not None and box["width"] >= LAPTOP["width"] - 64 and box["y"] < 200
        assert "robot may still be moving" in page.locator("#server-lost").inner_text()
        screenshot(page, "dashboard-server-lost")
        server.start()  # back on the same port: the warning goes by itself
        page.wait_for_selector("#server-lost", state="hidden", timeout=30_000)
    assert errors == []


def test_a_page_whose_login_ended_says_so_and_still_stops_the_robot(
    paced_server: str, playing: tuple[Page, list[str]]
) -> None:
    page, errors = playing
    page.wait_for_selector("#phase:text-is('robot demonstrates')", timeout=60_000)
    # The login ends elsewhere (a logout in another tab shares the cookie).
    page.request.post(f"{paced_server}/logout", headers={"Origin": paced_server})
    page.wait_for_selector("#login-ended:not([hidden])", timeout=10_000)
    assert page.locator("#server-lost").is_hidden(), "the server answers: not that warning"
    assert "log in again" in page.locator("#login-ended").inner_text()
    box = page.locator("#login-ended").bounding_box()
    assert box is not None and box["y"] < 300, "at the top, where it is seen"
    screenshot(page, "dashboard-login-ended")
    # The stop wins over the ended login: it goes through and the robot is latched.
    press(page, "Escape")
    page.wait_for_selector("#stop-banner:not([hidden])", timeout=10_000)
    assert page.locator("#login-again").get_attribute("href") == "/login?next=/dashboard"
    assert [e for e in errors if "401" not in e] == []
