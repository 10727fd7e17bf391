"""A session resumed after a crash is one session on the dashboard (issue 21, point 1): the
trials it had stay in the trial log and the score, and the history lists it once.

A real server (simulated robot and child at their real pace), killed mid-session and started
again on the same data folder, and Debian's chromium at 1366x768.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import TYPE_CHECKING

import pytest

from tests.web.browser import (
    NEEDS_CHROMIUM,
    logged_in,
    screenshot,
    server_process,
    start_from_form,
    wait_until,
)

if TYPE_CHECKING:
    from playwright.sync_api import ViewportSize

pytestmark = NEEDS_CHROMIUM


@pytest.mark.timeout(420)  # the simulated child at its own pace, twice, on a loaded machine
def test_a_session_resumed_after_a_crash_keeps_its_trials_and_score(tmp_path: Path) -> None:
    with server_process(tmp_path) as server, logged_in(server.url) as (page, errors):
        start_from_form(page, "Léa")
        # Selectors, not wait_for_function: the page's CSP refuses the eval it needs. Two
        # trials take as long as the simulated child takes (a line given up after every
        # rung is most of a minute, longer on a loaded machine): the wait is for them.
        page.locator("#trials tr").nth(1).wait_for(state="attached", timeout=180_000)
        before = page.locator("#trials tr").count()
        server.kill()  # a crash: nothing is told

        server.start()  # on the same data folder: the session is found interrupted
        page.reload()
        page.wait_for_selector("#resumable:not([hidden])", timeout=20_000)
        # In words: the rhyme's title, the trials counted, the line it stopped at.
        wait_until(
            page,
            "(t) => document.querySelector('#interrupted-list li').textContent.includes(t)",
            arg="Mains en l'air",
        )
        text = page.locator("#interrupted-list li").first.inner_text()
        assert f"Mains en l'air, {before} trials, stopped at line " in text, text
        assert " of 8, " in text and "(s)" not in text, text
        screenshot(page, "dashboard-interrupted-card")
        page.click("#interrupted-list button[data-resume]")

        # The trials it had are in the log and in the score at once, before any new one.
        page.wait_for_selector("#session-status:text-is('running')", timeout=20_000)
        page.locator("#trials tr").nth(before - 1).wait_for(state="attached", timeout=10_000)
        score = page.locator("#session-score").inner_text()
        assert score != "no trial scored yet", score
        lines = re.search(r"of (\d+) trial", score)
        assert lines is not None and int(lines.group(1)) >= before, score
        screenshot(page, "dashboard-resumed")

        # One session in the history, holding every trial.
        stored = page.request.get(f"{server.url}/api/history").json()
        assert len(stored) == 1, stored
        assert stored[0]["trial_count"] >= before
    assert errors == []


@pytest.mark.timeout(300)
def test_after_a_crash_the_open_dashboard_offers_the_interrupted_session_first(
    tmp_path: Path, screen: ViewportSize
) -> None:
    """Issue 28, point 2: the page left open through a crash shows the interrupted session
    as soon as it reconnects, first in its column, with no demo set up over it; starting
    another session asks first."""
    with server_process(tmp_path) as server, logged_in(server.url) as (page, errors):
        page.set_viewport_size(screen)
        start_from_form(page, "Léo")
        page.wait_for_selector("#session-status:text-is('running')", timeout=20_000)
        server.kill()
        server.start()
        # No reload: the page reconnects by itself and shows what the crash left.
        page.wait_for_selector("#resumable:not([hidden])", timeout=30_000)
        wait_until(page, "() => document.querySelector('#interrupted-list li') !== null")
        first = page.evaluate(
            "() => [...document.getElementById('col-left').children]"
            ".filter((e) => e.offsetParent !== null)[0].id"
        )
        assert first == "resumable", first
        resume = page.locator("#interrupted-list button[data-resume]").first
        assert "primary" in (resume.get_attribute("class") or "")
        # No demo waits for Start over Léo's session.
        wait_until(page, "() => ui.state && ui.state.status === 'idle'")
        assert page.request.get(f"{server.url}/api/sessions").json() == []
        screenshot(page, "dashboard-after-crash")

        # Starting another asks; cancelled, nothing is created.
        page.fill("input[name=child_name]", "Alex")
        page.click("#start-session")
        page.wait_for_selector("#interrupted-dialog[open]")
        assert "Léo" in page.locator("#interrupted-text").inner_text()
        screenshot(page, "dashboard-start-asks")
        page.click("#interrupted-cancel")
        assert page.request.get(f"{server.url}/api/sessions").json() == []
        # Asked again, Resume goes on with Léo's session.
        page.click("#start-session")
        page.click("#interrupted-resume")
        page.wait_for_selector("#session-status:text-is('running')", timeout=20_000)
        [live] = page.request.get(f"{server.url}/api/sessions").json()
        assert live["child_name"] == "Léo"
    assert errors == []
