"""The dashboard's session controls and emergency stop stay on screen through a whole
session, and the next session starts from the form while the last one says goodbye; base
turns are off unless ticked, and each attention-getter shows in the alert history.

A real server (simulated robot speaking at its real pace, simulated child) and Debian's
chromium at a 1366x768 laptop screen, driven by Playwright (see browser.py).
"""

from __future__ import annotations

import time
from collections.abc import Iterator
from pathlib import Path
from typing import TYPE_CHECKING

import pytest

from tests.looking_away import write_frames
from tests.web.browser import (
    LAPTOP,
    NEEDS_CHROMIUM,
    logged_in,
    press,
    screenshot,
    serve,
    start_from_form,
    stop_session,
)

if TYPE_CHECKING:
    from playwright.sync_api import Page

WIDTH, HEIGHT = LAPTOP["width"], LAPTOP["height"]
LINES = 8  # mains-en-lair

pytestmark = NEEDS_CHROMIUM


@pytest.fixture
def looking_away_server(tmp_path: Path) -> Iterator[str]:
    """A server whose camera replays a child who keeps looking away (1 s in 4 toward)."""
    frames = write_frames(tmp_path / "frames")
    with serve(tmp_path, COMPTINE_CAMERA=f"replay:{frames}") as url:
        yield url


def _assert_stop_on_screen(page: Page, phase: str) -> None:
    """The e-stop and the pause button are inside the viewport, at the top and scrolled to
    the bottom of the page."""
    for scroll in ("0", "document.body.scrollHeight"):
        page.evaluate(f"window.scrollTo(0, {scroll})")
        for selector in ("#btn-estop", "#btn-pause"):
            box = page.locator(selector).bounding_box()
            assert box is not None, f"{selector} not shown ({phase})"
            inside = (
                box["x"] >= 0
                and box["y"] >= 0
                and box["x"] + box["width"] <= WIDTH
                and box["y"] + box["height"] <= HEIGHT
            )
            assert inside, f"{selector} outside the viewport ({phase}, scrolled to {scroll}): {box}"
    screenshot(page, f"dashboard-{phase}-scrolled")
    page.evaluate("window.scrollTo(0, 0)")
    screenshot(page, f"dashboard-{phase}")


def test_the_stop_stays_on_screen_and_the_next_session_starts_after_the_goodbye(
    paced_server: str,
) -> None:
    with logged_in(paced_server) as (page, errors):
        _assert_stop_on_screen(page, "idle")

        start_from_form(page, "Léa")
        page.wait_for_selector("#phase:text-is('greeting')", timeout=20_000)
        _assert_stop_on_screen(page, "intro")
        page.wait_for_selector("#phase:text-is('waiting for the child')", timeout=60_000)
        _assert_stop_on_screen(page, "respond")
        # The bar's Start is for a session not started yet: this one plays.
        start = page.locator("#commands [data-action=start]")
        assert (
            start.is_disabled()
            and start.get_attribute("title") == "This session is already playing"
        )
        # The whole person is drawn inside the live view (feet and raised hands too).
        outside = page.evaluate(
            """(() => {
              const obs = window.comptineDashboard.ui.lastObs;
              const canvas = document.getElementById("skeleton");
              const f = window.ComptinePeople.fit(canvas, obs);
              const out = [];
              for (const p of obs.people) for (const [name, j] of Object.entries(p.skeleton)) {
                if (!j) continue;
                const x = f.ox + j[0] * f.k, y = f.oy + j[1] * f.k;
                if (x < 0 || y < 0 || x > canvas.width || y > canvas.height) out.push(name);
              }
              return obs.people.length ? out : ["nobody"];
            })()"""
        )
        assert outside == []
        # Poses by their names in the interface's language, never a raw id (the line's
        # words stay the rhyme's French).
        assert page.locator("#line-pose").inner_text() == "Hands up"
        names = page.locator("#scores .bar .name").all_inner_texts()
        assert "hands_up" not in names and "Hands up" in names

        press(page, "Space")
        page.wait_for_selector("#session-status:text-is('paused')", timeout=10_000)
        _assert_stop_on_screen(page, "paused")

        # The latched stop, and the alert saying so, survive a reload.
        press(page, "Escape")
        page.wait_for_selector("#stop-banner", state="visible", timeout=10_000)
        page.wait_for_selector("#alerts li", timeout=10_000)
        page.reload()
        page.wait_for_selector("#stop-banner", state="visible", timeout=10_000)
        page.wait_for_selector("#alerts li", timeout=10_000)
        # The rows come with the pose library (fetched after the reload), by name only.
        page.wait_for_selector("#scores .bar .name:text-is('Hands up')", timeout=10_000)
        names = page.locator("#scores .bar .name").all_inner_texts()
        assert "hands_up" not in names and "Hands up" in names
        assert "emergency" in page.locator("#alerts").inner_text().lower()
        assert page.locator("#line-pose").inner_text() == "Hands up"
        _assert_stop_on_screen(page, "latched")
        page.click("#release-stop")
        page.click("#confirm-release")
        page.wait_for_selector("#stop-banner", state="hidden", timeout=10_000)

        # Skip every line: the session says goodbye, never "Line 9 of 8".
        press(page, "Space")
        page.wait_for_selector("#session-status:text-is('running')", timeout=10_000)
        for line in range(2, LINES + 1):
            press(page, "s")
            page.wait_for_selector(f"#line-counter:text-is('Line {line} of {LINES}')")
        press(page, "s")
        page.wait_for_selector("#session-status:text-is('saying goodbye')", timeout=10_000)
        assert "of 8" not in page.locator("#line-counter").inner_text()
        assert page.locator("#bar-status").inner_text() == "saying goodbye"
        assert page.locator("#line-counter").inner_text() == "Saying goodbye: all 8 lines played"
        _assert_stop_on_screen(page, "goodbye")

        # The next child's session starts from the form: the goodbye is ended for it.
        first = page.evaluate("window.comptineDashboard.ui.state.session_id")
        start_from_form(page, "Noé")
        page.wait_for_selector("#session-who:has-text('Noé')", timeout=10_000)
        page.wait_for_selector("#session-status:text-is('running')", timeout=10_000)
        assert page.locator("#setup-error").inner_text() == ""
        assert page.evaluate("window.comptineDashboard.ui.state.session_id") != first
        ended = page.evaluate(
            f"fetch('/api/sessions/{first}').then((r) => r.json()).then((s) => s.status)"
        )
        assert ended == "ended"
        _assert_stop_on_screen(page, "next-session")

        # Stopped, the session reads as ended; the controls are still there.
        stop_session(page)
        page.wait_for_selector("#session-status:text-is('ended')", timeout=10_000)
        assert page.locator("#line-counter").inner_text() == f"Ended at line 1 of {LINES}"
        assert start.is_disabled() and "from the form" in (start.get_attribute("title") or "")
        time.sleep(0.2)
        _assert_stop_on_screen(page, "ended")
    assert errors == []


def test_base_turns_are_off_unless_the_therapist_ticks_them_in_the_setup_form(
    paced_server: str,
) -> None:
    with logged_in(paced_server) as (page, errors):
        box = page.get_by_label("Let the robot turn on the spot toward the child")
        assert box.is_visible() and not box.is_checked(), "off unless ticked"
        start_from_form(page, "Léa")
        page.wait_for_selector("#session-who:has-text('Léa')", timeout=10_000)
        state = "window.comptineDashboard.ui.state"
        assert page.evaluate(f"{state}.allow_base_turn") is False
        assert page.locator("#attention-tried").is_hidden(), "nothing tried yet"
        stop_session(page)
        page.wait_for_selector("#session-status:text-is('ended')", timeout=10_000)

        box.check()
        start_from_form(page, "Noé")
        page.wait_for_selector("#session-who:has-text('Noé')", timeout=10_000)
        assert page.evaluate(f"{state}.allow_base_turn") is True
    assert errors == []


def test_each_attention_getter_shows_in_the_alert_history_and_the_session_card(
    looking_away_server: str,
) -> None:
    with logged_in(looking_away_server) as (page, errors):
        start_from_form(page, "Léa")
        page.wait_for_selector(
            '#alerts li:has-text("Called Léa\'s name (looking away")', timeout=40_000
        )
        page.wait_for_selector("#attention-tried:has-text('called the name')", timeout=10_000)
        screenshot(page, "dashboard-attention")
        stop_session(page)
    assert errors == []
