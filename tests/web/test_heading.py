"""The robot's heading unknown: the dashboard says base turns are off and lets the therapist
say the robot is back in its place (issue 26, point 4)."""

from __future__ import annotations

from pathlib import Path

import httpx

from tests.conftest import used_data_folder
from tests.web.browser import NEEDS_CHROMIUM, logged_in, press, screenshot, serve, start_from_form

pytestmark = NEEDS_CHROMIUM


def test_a_heading_not_known_is_said_and_the_therapist_says_the_robot_is_back(
    tmp_path: Path,
) -> None:
    used_data_folder(tmp_path)  # its heading's record is gone
    with serve(tmp_path, COMPTINE_CAMERA="sim-child") as url, logged_in(url) as (page, errors):
        page.check("input[name=allow_base_turn]")
        start_from_form(page, "Léa")
        banner = page.locator("#alert-banner")
        page.wait_for_selector("#alert-banner #set-down", timeout=60_000)
        assert "will not turn its base" in banner.inner_text()
        screenshot(page, "dashboard-heading-unknown")
        page.click("#set-down")  # while the session plays: refused, and the page says why
        page.wait_for_selector("#command-error:has-text('pause or end it first')")
        press(page, "Space")
        page.wait_for_selector("#session-status:text-is('paused')", timeout=10_000)
        page.click("#set-down", timeout=10_000)
        # The alert is no longer true: the server drops it, and the banner goes with it.
        page.wait_for_selector("#set-down", state="detached", timeout=10_000)
        assert "will not turn its base" not in banner.inner_text()
        health = httpx.get(f"{url}/api/health", timeout=10).json()
        assert (health["heading_known"], health["heading_deg"]) == (True, 0.0)
        assert errors == []
