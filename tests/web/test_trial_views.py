"""Trial analysis as the therapist reads it, in Debian's chromium at 1366x768: the dashboard's
trial log (causes in words, "72 % close" with the fix, attention attempts, revisits, no
confidence next to a no response) and the report pages (skipped trials counted, the duration
without pauses, the cause and similarity charts loaded).

A real server process on a database seeded with two analysed sessions (tests/reports/helpers.py).
Set COMPTINE_SCREENSHOT_DIR to keep the pages' screenshots for a person to look at.
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path
from typing import TYPE_CHECKING

import pytest

from server.store import open_store
from tests.reports.helpers import seed_analysed
from tests.web.browser import NEEDS_CHROMIUM, logged_in, screenshot, serve

if TYPE_CHECKING:
    from playwright.sync_api import Page

pytestmark = NEEDS_CHROMIUM

# Records as the REST API and the "trial" topic carry them; the second visits line 3 again.
TRIALS = [
    {
        "index": 0,
        "line_index": 2,
        "pose_id": "hands_on_head",
        "prompt_level": 3,
        "outcome": "no_response",
        "latency_s": None,
        "confidence": 0.93,
        "cause": "absent",
        "similarity": None,
        "fix": None,
        "attention": ["name", "wave"],
    },
    {
        "index": 1,
        "line_index": 2,
        "pose_id": "hands_on_head",
        "prompt_level": 3,
        "outcome": "incorrect",
        "latency_s": None,
        "confidence": 0.31,
        "response_pose": "hands_up",
        "cause": "attempted",
        "similarity": 0.72,
        "fix": "left_arm_higher",
        "attention": [],
    },
    {
        "index": 2,
        "line_index": 3,
        "pose_id": "hands_up",
        "prompt_level": 0,
        "outcome": "independent_correct",
        "latency_s": 1.5,
        "confidence": 0.88,
        "cause": None,
        "similarity": 0.97,
        "fix": None,
        "attention": [],
    },
]


@pytest.fixture
def seeded_server(tmp_path: Path) -> Iterator[tuple[str, int]]:
    """A server on a database holding Inès's two analysed sessions; its URL and her id."""
    data = tmp_path / "var"
    data.mkdir()
    store = open_store(f"sqlite:///{data / 'comptine.db'}")
    try:
        child_id = seed_analysed(store.sessions)
    finally:
        store.close()
    with serve(tmp_path) as url:
        yield url, child_id


def _shot(page: Page, name: str) -> None:
    screenshot(page, name, full_page=True)


def _images_loaded(page: Page) -> list[str]:
    """The chart images that did not load (empty when every one drew)."""
    broken: list[str] = page.evaluate(
        "[...document.images].filter((i) => !i.complete || !i.naturalWidth).map((i) => i.src)"
    )
    return broken


def test_the_trial_log_says_why_how_close_and_what_was_tried(
    seeded_server: tuple[str, int],
) -> None:
    url, _ = seeded_server
    with logged_in(url) as (page, errors):
        page.evaluate(
            """(trials) => {
              const sid = window.comptineDashboard.ui.state
                ? window.comptineDashboard.ui.state.session_id : null;
              for (const t of trials) onTrial({ session_id: sid, ...t });
            }""",
            TRIALS,
        )
        rows = page.evaluate(
            "[...document.querySelectorAll('#trials tr')]"
            ".map((tr) => [...tr.cells].map((td) => td.textContent))"
        )
        headers = page.locator("#trial-log th").all_inner_texts()
        page.locator("#trial-log").scroll_into_view_if_needed()
        _shot(page, "dashboard-trial-log")
    assert errors == []
    column = {name: i for i, name in enumerate(headers)}
    absent, attempted, success = rows
    # Line 3 played twice (Skip then Previous): the second row says which visit, as the
    # report does (issue 28, point 6: "3, 1st visit" on one, "3 (visit 2)" on the other).
    assert absent[column["Line"]] == "3"
    assert attempted[column["Line"]] == "3 (visit 2)"
    assert success[column["Line"]] == "4"
    assert absent[column["Outcome"]] == "no response — not in view"
    # What was held is named as the interface names it, never by its id.
    assert attempted[column["Outcome"]] == "incorrect (held: Hands up) — tried another pose"
    assert attempted[column["How close"]] == "72 % close — Raise your left arm higher!"
    assert absent[column["How close"]] == "—"
    # The confidence is the held pose's: shown for a success, not next to a no response.
    confidence = column["Confidence of the pose held"]
    assert (absent[confidence], attempted[confidence], success[confidence]) == ("—", "—", "0.88")
    assert absent[column["Attention"]] == "called the name → waved"
    assert attempted[column["Attention"]] == "—"


def test_the_report_pages_count_skips_leave_pauses_out_and_chart_causes(
    seeded_server: tuple[str, int],
) -> None:
    url, child_id = seeded_server
    with logged_in(url, wait_for_rhymes=False) as (page, _):
        page.goto(f"{url}/reports/children/{child_id}?lang=en")
        page.wait_for_load_state("networkidle")
        meta = page.locator(".meta").inner_text()
        charts = page.locator(".charts img").evaluate_all("(imgs) => imgs.map((i) => i.alt)")
        broken = _images_loaded(page)
        poses = page.locator("table.poses").inner_text()
        _shot(page, "report-child")
        page.goto(f"{url}/reports/sessions/ana-a?lang=en")
        facts = page.locator(".facts").inner_text()
        trials = page.locator("table.trials").inner_text()
        _shot(page, "report-session")
    assert "Trials 9, of which 1 skipped" in meta
    assert broken == []
    assert "Why a trial failed, per session and per pose" in charts
    assert "How close the pose came, per pose over sessions" in charts
    assert "50 % (1 of 2)" in poses  # hands on head: the counts next to the share
    assert "not in view (1), tried another pose (1)" in poses  # hands on shoulders' causes
    assert "3 min 30 s (paused 1 min 30 s)" in facts
    assert "5, of which 1 skipped" in facts
    assert "40 % close — Raise your left arm higher!" in trials  # the library's words
    assert "called the name, waved, played a sound" in trials
    assert "(visit 2)" in trials
