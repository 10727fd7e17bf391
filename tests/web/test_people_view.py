"""The dashboard's live view with two real people: who is who, and a click picks the child.

A real server runs with a real two-person video as its camera (``file:``) and the real pose
estimator; Debian's chromium is driven by Playwright (see browser.py).
"""

from __future__ import annotations

import time
from collections.abc import Iterator
from pathlib import Path
from typing import TYPE_CHECKING, Any

import pytest

from server.paths import SHARED_DATA_DIR
from tests.web.browser import NEEDS_CHROMIUM, logged_in, serve

if TYPE_CHECKING:
    from playwright.sync_api import Page

CLIP = SHARED_DATA_DIR / "videos" / "mmaction2_demo_skeleton.mp4"

pytestmark = [
    *NEEDS_CHROMIUM,
    pytest.mark.skipif(not CLIP.is_file(), reason=f"{CLIP} absent"),
]


@pytest.fixture
def server(tmp_path: Path) -> Iterator[str]:
    with serve(tmp_path, args=("--camera", f"file:{CLIP}"), COMPTINE_ROBOT__TIME_SCALE="0") as url:
        yield url


def _click_person(page: Page, obs: dict[str, Any], person: dict[str, Any]) -> None:
    """Click the middle of a person's box on the live view's canvas (640 x 480, the view
    grown to take in everyone: the page's own transform)."""
    canvas = page.locator("#skeleton").bounding_box()
    assert canvas is not None
    fit = page.evaluate(
        "(obs) => window.ComptinePeople.fit(document.getElementById('skeleton'), obs)", obs
    )
    k, ox, oy = fit["k"], fit["ox"], fit["oy"]
    shown = min(canvas["width"] / 640, canvas["height"] / 480)
    x0, y0, x1, y1 = person["box"]
    page.mouse.click(
        canvas["x"] + (ox + (x0 + x1) / 2 * k) * shown,
        canvas["y"] + (oy + (y0 + y1) / 2 * k) * shown,
    )


def _wait_for_js(page: Page, expression: str, timeout_s: float) -> None:
    """Poll ``expression`` until it is true (the pages' CSP refuses wait_for_function's eval).

    Raises:
        TimeoutError: it stayed false for ``timeout_s``.
    """
    deadline = time.monotonic() + timeout_s
    while not page.evaluate(expression):
        if time.monotonic() > deadline:
            raise TimeoutError(f"still false after {timeout_s} s: {expression}")
        time.sleep(0.1)


def test_the_live_view_shows_who_is_who_and_a_click_picks_the_child(server: str) -> None:
    with logged_in(server, wait_for_rhymes=False) as (page, errors):
        two_people = (
            "(() => { const o = window.comptineDashboard.ui.lastObs;"
            " return o && o.people.length === 2 && o.people.some((p) => p.child); })()"
        )
        # The clip loops: the two part, hug (one hides the other), and start again; a
        # click that lands as they hug is tried again on the next loop.
        for _ in range(5):
            # Both people of the clip are drawn, one of them as the child.
            _wait_for_js(page, two_people, 60.0)
            obs = page.evaluate("window.comptineDashboard.ui.lastObs")
            child = next(p for p in obs["people"] if p["child"])
            other = next(p for p in obs["people"] if not p["child"])
            assert f"person {child['id']}" in page.locator("#obs-child").inner_text()
            _click_person(page, obs, other)
            try:
                _wait_for_js(
                    page, f"window.comptineDashboard.ui.lastObs.child_id === {other['id']}", 3.0
                )
                break
            except TimeoutError:
                continue
        else:
            raise AssertionError("the click never picked the other person")
        assert f"Person {other['id']} is the child now" in page.locator("#alerts").inner_text()
    assert errors == []
