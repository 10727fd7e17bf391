"""The personalise page (issue 21 point 8): after capturing the last pose of the list the
camera views and Keep/Discard are on screen, and "Ask the robot" says it is working, then
what the robot did or why it could not.

A real server (the simulated robot at its real pace: an Ask lasts seconds) and Debian's
chromium at 1366x768.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from typing import TYPE_CHECKING

import httpx
import pytest

from tests.web.browser import (
    LAPTOP,
    NEEDS_CHROMIUM,
    PACED,
    admin_client,
    logged_in,
    screenshot,
    serve,
)

if TYPE_CHECKING:
    from playwright.sync_api import Page, ViewportSize

pytestmark = NEEDS_CHROMIUM


@pytest.fixture(scope="module")
def server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[str]:
    """One server for the module; its robot moves and speaks at the real pace."""
    with serve(tmp_path_factory.mktemp("personalise"), **PACED) as url:
        yield url


@pytest.fixture(scope="module")
def client(server: str) -> Iterator[httpx.Client]:
    """The admin's client (see ``admin_client``)."""
    with admin_client(server, timeout=30) as client:
        yield client


@contextmanager
def _personalise(
    server: str, client: httpx.Client, name: str, *, csp: bool = False
) -> Iterator[tuple[Page, list[str], int]]:
    """A new child ``name``'s personalise page, loaded on the laptop (see ``logged_in``), the
    errors it collects, and the child's id."""
    made = client.post("/api/children", json={"display_name": name})
    assert made.status_code == 201, made.text
    child_id: int = made.json()["id"]
    with logged_in(server, wait_for_rhymes=False, csp=csp) as (page, errors):
        page.goto(f"{server}/children/{child_id}/personalise")
        page.wait_for_load_state("networkidle")
        yield page, errors, child_id


def _in_view(page: Page, selector: str) -> None:
    box = page.locator(selector).bounding_box()
    assert box is not None, f"{selector} is not shown"
    # Within a pixel: scrolling a button into view puts it at the edge, to a fraction.
    inside = (
        box["x"] >= -1
        and box["y"] >= -1
        and box["x"] + box["width"] <= LAPTOP["width"] + 1
        and box["y"] + box["height"] <= LAPTOP["height"] + 1
    )
    assert inside, f"{selector} is out of the 1366x768 view: {box}"


def test_capturing_the_last_pose_keeps_the_camera_and_keep_discard_in_view(
    server: str, client: httpx.Client
) -> None:
    with _personalise(server, client, "Léa", csp=True) as (page, errors, _):
        screenshot(page, "personalise")
        last = page.locator(".pose").last
        last.locator("[data-action=capture]").scroll_into_view_if_needed()
        last.locator("[data-action=capture]").click()
        page.wait_for_selector("#keep:enabled", timeout=10_000)
        label = last.locator("strong").inner_text()
        assert page.locator("#captured-label").inner_text() == f"captured: {label}"
        for selector in ("#live", "#captured", "#keep", "#discard", "#pose-status"):
            _in_view(page, selector)
        _in_view(page, ".pose:last-child [data-action=capture]")
        screenshot(page, "personalise-captured-last")
        page.click("#keep")
        page.wait_for_selector("[data-count]:text-is('1 / 20') >> nth=0", timeout=10_000)
        assert page.locator("#pose-status").inner_text() == "Kept."
    assert errors == []


def test_ask_the_robot_says_it_is_working_then_what_happened(
    server: str, client: httpx.Client
) -> None:
    with _personalise(server, client, "Noé", csp=True) as (page, errors, child_id):
        card = page.locator(".pose").first
        label = card.locator("strong").inner_text()
        ask = card.locator("[data-action=ask]")
        ask.click()
        # Working: this button says so, and no Ask can be sent meanwhile.
        page.wait_for_selector(".pose [data-action=ask]:text-is('Asking…')", timeout=5_000)
        assert ask.is_disabled() and ask.get_attribute("aria-busy") == "true"
        assert page.locator(".pose").last.locator("[data-action=ask]").is_disabled()
        assert page.locator("#pose-status").get_attribute("aria-live") == "polite"
        screenshot(page, "personalise-asking")
        page.wait_for_selector("#pose-status[data-kind=done]", timeout=30_000)
        said = page.locator("#pose-status").inner_text()
        assert said.startswith(f"The robot showed {label} and said “"), said
        assert ask.inner_text() == "Ask the robot" and ask.is_enabled()
        screenshot(page, "personalise-asked")
        # A session playing: the robot is busy, and the page says why.
        body = {"child_id": child_id, "rhyme_id": "mains-en-lair"}
        sid = client.post("/api/sessions", json=body).json()["session_id"]
        assert client.post(f"/api/sessions/{sid}/start").status_code == 200
        try:
            ask.click()
            page.wait_for_selector("#sample-error:has-text('The robot did not show')")
            error = page.locator("#sample-error").inner_text()
            assert f"session {sid} is playing" in error, error
            assert ask.is_enabled() and ask.inner_text() == "Ask the robot"
            screenshot(page, "personalise-ask-refused")
        finally:
            client.post(f"/api/sessions/{sid}/stop")
    assert errors == []


def test_the_page_fits_without_scrolling_far(server: str, client: httpx.Client) -> None:
    """The compact list: every pose's buttons within little more than one screen."""
    with _personalise(server, client, "Zoé") as (page, errors, _):
        height = page.evaluate("document.documentElement.scrollHeight")
        assert height <= 1.5 * LAPTOP["height"], height
    assert errors == []


def test_the_robot_can_be_stopped_from_the_page_that_moves_it(
    server: str, client: httpx.Client, screen: ViewportSize
) -> None:
    """Issue 28, point 3: "Ask the robot" moves it, so the page has the emergency stop and
    Esc, as the dashboard does; once stopped, nothing on it asks the robot."""
    with _personalise(server, client, "Nour") as (page, errors, _):
        page.set_viewport_size(screen)
        assert page.locator("#btn-estop").is_visible()
        assert page.locator("#stop-banner").is_hidden()
        page.click("button[data-action=capture] >> nth=0")  # a field or button focused: Esc works
        page.keyboard.press("Escape")
        page.wait_for_selector("#stop-banner:visible", timeout=10_000)
        health = client.get("/api/health").json()
        assert health["stop_latched"] is True, health
        assert page.locator("button[data-action=ask]").first.is_disabled()
        screenshot(page, "personalise-stopped")
        released = client.post("/api/robot/release", json={"stop_id": health["stop_id"]})
        assert released.status_code == 200, released.text
        page.wait_for_selector("#stop-banner", state="hidden", timeout=10_000)
        assert page.locator("button[data-action=ask]").first.is_enabled()
        # The button stops it too.
        page.click("#btn-estop")
        page.wait_for_selector("#stop-banner:visible", timeout=10_000)
        health = client.get("/api/health").json()
        assert health["stop_latched"] is True
        client.post("/api/robot/release", json={"stop_id": health["stop_id"]})
    assert errors == []
