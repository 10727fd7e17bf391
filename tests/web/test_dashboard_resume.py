"""A session resumed after a crash is one session on the dashboard (issue 21, point 1): the
trials it had stay in the trial log and the score, and the history lists it once.

A real server (simulated robot and child at their real pace), killed mid-session and started
again on the same data folder, and Debian's chromium at 1366x768.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from tests.web.browser import (
    NEEDS_CHROMIUM,
    logged_in,
    screenshot,
    server_process,
    start_from_form,
    wait_until,
)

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
        assert score != "no line scored yet", score
        lines = re.search(r"of (\d+) line", score)
        assert lines is not None and int(lines.group(1)) >= before, score
        screenshot(page, "dashboard-resumed")

        # One session in the history, holding every trial.
        stored = page.request.get(f"{server.url}/api/history").json()
        assert len(stored) == 1, stored
        assert stored[0]["trial_count"] >= before
    assert errors == []
