"""Small laptops (issue 28, point 8): at 1024x600 the dashboard's header and controls stay in
a few lines (the controls in one row, the emergency stop beside them), and the children
page's Edit is a button one can click, not a spot under the form.

A real server and Debian's chromium at 1024x600.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import pytest

from tests.web.browser import (
    NEEDS_CHROMIUM,
    admin_client,
    laptop_in,
    press,
    screenshot,
    wait_until,
)

if TYPE_CHECKING:
    from playwright.sync_api import Browser, Page, ViewportSize

pytestmark = NEEDS_CHROMIUM

SMALL: ViewportSize = {"width": 1024, "height": 600}


def _bottom(page: Page, selector: str) -> float:
    return float(
        page.evaluate("(s) => document.querySelector(s).getBoundingClientRect().bottom", selector)
    )


@pytest.mark.parametrize("screen", [SMALL], ids=["1024x600"])
def test_the_dashboard_keeps_its_controls_in_one_row_on_a_small_laptop(
    playing: tuple[Page, list[str]],
) -> None:
    page, errors = playing
    page.set_viewport_size(SMALL)
    page.evaluate("window.scrollTo(0, 0)")
    middles: list[float] = page.evaluate(
        "() => [...document.querySelectorAll('#commands .buttons button, #btn-estop')]"
        ".filter((b) => b.offsetParent !== null).map((b) => {"
        " const r = b.getBoundingClientRect(); return (r.top + r.bottom) / 2; })"
    )
    assert len(middles) >= 7 and max(middles) - min(middles) < 8, middles  # one row
    # The header and the controls took 196 px of 600 before; the session keeps the rest.
    assert _bottom(page, "#topbar") <= 130, _bottom(page, "#topbar")
    screenshot(page, "dashboard-1024x600")
    # A trial recorded, so the row opens on it: a script's verdict ends the first one (the
    # simulated child may take the whole prompt ladder, minutes on a loaded machine).
    wait_until(page, "() => ui.state.trial_index === 0")
    session = page.evaluate("ui.state.session_id")
    url = page.url.split("/dashboard")[0]
    ended = page.request.post(
        f"{url}/api/sessions/{session}/override",
        data={"outcome": "prompted_correct", "trial": 0},
        headers={"Origin": url},
    )
    assert ended.status == 200, ended.text()
    page.wait_for_selector("#trials tr", timeout=20_000)
    # The last trials are in view while the session plays, the whole log below (point 9).
    page.wait_for_selector("#recent-trials li", timeout=10_000)
    page.evaluate("window.scrollTo(0, 0)")
    assert _bottom(page, "#recent-trials li") <= SMALL["height"], _bottom(page, "#recent-trials li")
    press(page, "o")
    page.wait_for_selector("#override:visible")
    assert _bottom(page, "#topbar") <= 210, _bottom(page, "#topbar")  # 265 px before
    screenshot(page, "dashboard-1024x600-override")
    assert errors == []


def test_the_children_pages_edit_is_clickable_on_a_small_laptop(
    paced_server: str, browser: Browser
) -> None:
    with admin_client(paced_server) as client:
        for name in ("Léa Dubois-Martin", "Noé"):
            made = client.post(
                "/api/children",
                json={"display_name": name, "birth_year": 2019, "preferred_language": "fr"},
            )
            assert made.status_code == 201, made.text
    page, errors = laptop_in(browser, paced_server)
    try:
        page.set_viewport_size(SMALL)
        page.goto(f"{paced_server}/children")
        edit = page.locator("#children tr button:has-text('Edit')").first
        edit.wait_for()
        box = edit.bounding_box()
        assert box is not None
        hit = page.evaluate(
            "([x, y]) => document.elementFromPoint(x, y).textContent",
            [box["x"] + box["width"] / 2, box["y"] + box["height"] / 2],
        )
        assert hit == "Edit", hit  # not the "Add a child" card over it
        edit.click()
        assert page.locator("#form-title").inner_text().startswith("Edit ")
        screenshot(page, "children-1024x600")
        assert errors == []
    finally:
        page.context.close()
