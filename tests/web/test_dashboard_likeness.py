"""While the child is expected to respond, the dashboard shows how close they are to the
pose and what to fix, in the session's language.

A real server with the simulated child (who stands at rest a moment before imitating) and
Debian's chromium at 1366x768, the server of test_dashboard_controls.py (conftest.py's
paced_server).
"""

from __future__ import annotations

import re

from server.library.loading import load_library
from server.paths import RHYMES_DIR
from tests.web.browser import (
    LAPTOP,
    NEEDS_CHROMIUM,
    SCREENSHOT_DIR,
    logged_in,
    screenshot,
    start_from_form,
    wait_until,
)

pytestmark = NEEDS_CHROMIUM


def test_the_live_panel_shows_how_close_the_child_is_and_the_advice(paced_server: str) -> None:
    # The advice in the interface's English, while the robot says it in the rhyme's French.
    english = {phrases["en"] for phrases in load_library(RHYMES_DIR).fixes.values()}
    with logged_in(paced_server) as (page, errors):
        assert page.locator("#likeness").is_hidden()  # no window open: nothing shown
        start_from_form(page, "Léa")
        page.wait_for_selector("#phase:text-is('waiting for the child')", timeout=60_000)
        page.wait_for_selector("#likeness", state="visible", timeout=20_000)
        meter = page.locator("#likeness-meter")
        assert meter.locator(".name").inner_text() == "How close"
        value = page.locator("#likeness-value").inner_text()
        assert re.fullmatch(r"\d{1,3} %", value), value
        assert meter.get_attribute("aria-valuenow") == value.removesuffix(" %")
        advice = page.locator("#likeness-advice").inner_text()
        assert advice in english or advice == "On target.", advice
        # The bar eases over 0.15 s and the score moves with the child, so a value read
        # now and a width read later can disagree mid-move; wait for a frame where the
        # drawn bar and the printed figure agree, read both in that same frame.
        wait_until(
            page,
            """() => {
              const fill = document.getElementById("likeness-fill").getBoundingClientRect();
              const track = document.querySelector("#likeness-meter .track")
                .getBoundingClientRect();
              const value = parseInt(document.getElementById("likeness-value").textContent, 10);
              return track.width > 0 && Math.abs(100 * fill.width / track.width - value) <= 2;
            }""",
            timeout_ms=10_000,
        )
        box = page.locator("#likeness").bounding_box()
        assert box is not None and box["y"] + box["height"] <= LAPTOP["height"] * 2
        if SCREENSHOT_DIR:
            page.locator("#likeness").scroll_into_view_if_needed()
            screenshot(page, "dashboard-likeness")
    assert errors == []
