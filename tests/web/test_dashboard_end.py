"""The end of a session on the dashboard (issue 21, points 3, 4 and 9): ending asks first,
an ended session offers its report and no controls, and the muted text is readable.

A real server (simulated robot at its real pace) and Debian's chromium at 1366x768.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import TYPE_CHECKING

import httpx
import pytest

from tests.web.browser import (
    LAPTOP,
    NEEDS_CHROMIUM,
    logged_in,
    screenshot,
    serve,
    stop_session,
    wait_until,
)

if TYPE_CHECKING:
    from playwright.sync_api import Page

pytestmark = NEEDS_CHROMIUM

DURING = ("pause-resume", "repeat", "previous", "skip", "override-menu", "stop")


def _contrast(page: object, selector: str) -> float:
    """WCAG contrast of an element's text colour against the page's white cards."""
    return float(
        page.evaluate(  # type: ignore[attr-defined]
            """(selector) => {
              const rgb = getComputedStyle(document.querySelector(selector)).color
                .match(/\\d+/g).slice(0, 3).map(Number);
              const lum = (c) => { c /= 255; return c <= 0.03928 ? c / 12.92 : ((c + 0.055) / 1.055) ** 2.4; };
              const l = 0.2126 * lum(rgb[0]) + 0.7152 * lum(rgb[1]) + 0.0722 * lum(rgb[2]);
              return 1.05 / (l + 0.05);
            }""",
            selector,
        )
    )


def test_ending_asks_first_and_an_ended_session_offers_its_report_not_its_controls(
    paced_server: str,
    playing: tuple[Page, list[str]],
) -> None:
    page, errors = playing
    # Point 5, in part: nothing before the first line.
    assert page.locator('#commands [data-action="previous"]').is_disabled()
    assert page.locator('#commands [data-action="skip"]').is_enabled()
    # Point 7, in part: an alert's kind in words, never the server's id.
    page.wait_for_selector("#alerts li:has-text('Child chosen:')", timeout=20_000)
    assert "child_chosen" not in page.locator("#alerts").inner_text()
    # Point 9: the muted grey reads at 4.5:1 or more; the O of Override is a letter.
    assert _contrast(page, "#bar-line") >= 4.5
    kbd_font = page.evaluate(
        "getComputedStyle(document.querySelector('[data-action=override-menu] kbd')).fontFamily"
    )
    assert "mono" not in kbd_font.lower(), kbd_font
    # Point 4: one click is not enough; keeping it keeps the session. The question is the
    # page's own dialog, as the release's (issue 28, point 9), not the browser's confirm.
    page.click("#commands [data-action=stop]")
    page.wait_for_selector("#stop-session-dialog[open]")
    asked = page.locator("#stop-session-text").inner_text()
    assert "End the session with Léa now?" in asked, asked
    screenshot(page, "dashboard-stop-asks")
    page.click("#stop-session-keep")
    page.wait_for_timeout(500)
    assert page.locator("#session-status").inner_text() == "running"
    stop_session(page)
    page.wait_for_selector("#session-status:text-is('ended')", timeout=15_000)
    # Point 3: nothing left to control; the report is where the controls were.
    for action in DURING:
        button = page.locator(f'#commands [data-action="{action}"]')
        assert button.is_disabled(), f"{action} is enabled on an ended session"
    link = page.locator("#report-link")
    assert link.is_visible()
    href = link.get_attribute("href") or ""
    session_id = page.evaluate("window.comptineDashboard.ui.state.session_id")
    assert href == f"/reports/sessions/{session_id}"
    screenshot(page, "dashboard-ended-report")
    cookies = {c["name"]: c["value"] for c in page.context.cookies()}
    report = httpx.get(f"{paced_server}{href}", cookies=cookies)
    assert report.status_code == 200 and "Léa" in report.text
    assert errors == []


@pytest.mark.parametrize("screen", [LAPTOP], ids=["1366x768"])
def test_the_controls_stay_on_one_row_at_1366_with_the_stop_apart(
    playing: tuple[Page, list[str]],
) -> None:
    page, errors = playing
    tops = page.evaluate(
        "[...document.querySelectorAll('#commands > .buttons > button')]"
        ".map((b) => Math.round(b.getBoundingClientRect().top))"
    )
    assert len(set(tops)) == 1, f"the controls wrap: {tops}"
    screenshot(page, "dashboard-running-controls")
    page.click('#commands [data-action="skip"]')
    wait_until(page, "() => window.comptineDashboard.ui.state.line_index === 1", timeout_ms=20_000)
    page.wait_for_selector('#commands [data-action="previous"]:enabled', timeout=5_000)
    stop_session(page)
    page.wait_for_selector("#report-link:visible", timeout=15_000)
    tops = page.evaluate(
        "[...document.querySelectorAll('#commands > .buttons > button')]"
        ".map((b) => Math.round(b.getBoundingClientRect().top))"
    )
    assert len(set(tops)) == 1, f"the controls wrap once ended: {tops}"
    assert errors == []


def test_the_demo_has_a_report_too_and_one_start(tmp_path: Path) -> None:
    """Point 3: the demo child is no child record, and its session still has its report.
    Point 5: the demo set up at start-up is started by the bar's Start, the one button that
    starts a session already set up (the form has one button, for a new one)."""
    with serve(tmp_path, COMPTINE_DEMO="true") as url, logged_in(url) as (page, errors):
        page.wait_for_selector("body[data-moment=ready]", timeout=20_000)
        starts = page.locator("button:visible", has_text=re.compile(r"^Start\b")).all_inner_texts()
        assert [s.split()[0] for s in starts] == ["Start", "Start"], starts  # bar, form
        # Only the bar's stands out (issue 28, point 9: two blue Start buttons).
        colours = page.evaluate(
            "() => ['#commands [data-action=start]', '#start-session'].map("
            "(s) => getComputedStyle(document.querySelector(s)).backgroundColor)"
        )
        assert colours[0] != colours[1], colours
        assert page.locator("#ready-hint").is_visible()  # the session card is in sight
        box = page.locator("#ready-hint").bounding_box()
        assert box is not None and box["y"] + box["height"] <= LAPTOP["height"], box
        screenshot(page, "dashboard-ready-demo")
        page.click('#commands [data-action="start"]')
        page.wait_for_selector("#session-status:text-is('running')", timeout=20_000)
        # While it plays the session card leads and the form waits.
        assert page.locator("#setup").is_hidden()
        page.wait_for_selector("#command-status:text-matches('^Started')", timeout=5_000)
        page.wait_for_selector("#command-status:text-is('')", state="attached", timeout=10_000)
        stop_session(page)
        page.wait_for_selector("#report-link:visible", timeout=15_000)
        page.click("#report-link")
        page.wait_for_url("**/reports/sessions/*")
        assert "Alex" in page.locator("body").inner_text()
        screenshot(page, "report-demo-session")
    assert errors == []
