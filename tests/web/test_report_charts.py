"""The report page's charts in a browser (issue 21 point 6): a child with a session of 2
trials and one of 8; every bar says its count, the small one is marked, nothing overlaps.

A real server on a database filled beforehand, and Debian's chromium at 1366x768.
"""

from __future__ import annotations

from pathlib import Path

from server.store import open_store
from server.store.models import Child
from tests.reports.helpers import DAY_A, DAY_B, add_session
from tests.web.browser import NEEDS_CHROMIUM, logged_in, screenshot, serve, wait_until

pytestmark = NEEDS_CHROMIUM

POSES = ["hands_up", "hands_on_head", "hands_on_shoulders", "arms_forward"] * 2
CHARTS = ("outcomes", "poses", "progress", "causes", "similarity", "targets", "mastered")


def _seed(data_dir: Path) -> int:
    """Noé: a session stopped after 2 trials, then a full one of 8; returns his id."""
    data_dir.mkdir()
    store = open_store(f"sqlite:///{data_dir / 'comptine.db'}")
    try:
        with store.sessions.begin() as db:
            child = Child(code="C-031", display_name="Noé", preferred_language="en")
            db.add(child)
            db.flush()
            trials: list[tuple[str, int, str, float | None]] = [
                (pose, 0, "independent_correct", 1.0)
                if i % 2 == 0
                else (pose, 3, "incorrect", None)
                for i, pose in enumerate(POSES)
            ]
            details = [
                {"similarity": 0.9} if i % 2 == 0 else {"cause": "attempted", "similarity": 0.4}
                for i in range(len(POSES))
            ]
            add_session(db, "short", child.id, DAY_A, trials[:2], details=details[:2])
            add_session(db, "full", child.id, DAY_B, trials, details=details)
            return child.id
    finally:
        store.close()


def _boxes(page: object, text: str) -> list[dict[str, float]]:
    """The on-screen boxes of the SVG text elements that read ``text``."""
    boxes: list[dict[str, float]] = page.evaluate(  # type: ignore[attr-defined]
        """(text) => [...document.querySelectorAll('text')]
             .filter((t) => t.textContent.trim() === text)
             .map((t) => t.getBoundingClientRect().toJSON())""",
        text,
    )
    return boxes


def test_the_report_page_shows_each_bar_s_count_and_marks_the_small_session(
    tmp_path: Path,
) -> None:
    child_id = _seed(tmp_path / "var")
    with serve(tmp_path) as url, logged_in(url, wait_for_rhymes=False) as (page, errors):
        page.goto(f"{url}/reports/children/{child_id}?lang=en")
        wait_until(
            page,
            "() => [...document.querySelectorAll('.charts img')]"
            ".every((img) => img.complete && img.naturalWidth > 0)",
        )
        assert page.locator(".charts img").count() == len(CHARTS)
        screenshot(page, "report-charts-top")
        screenshot(page, "report-charts-page", full_page=True)
        # Each chart alone, as its own document: its words are text the browser lays out.
        for name in ("outcomes", "causes", "similarity"):
            page.goto(f"{url}/api/children/{child_id}/charts/{name}.svg?lang=en")
            screenshot(page, f"report-chart-{name}")
            if name == "outcomes":
                short, full = _boxes(page, "n=2"), _boxes(page, "n=8")
                assert len(short) == 1 and len(full) == 1, (short, full)
                assert short[0]["width"] > 0 and full[0]["width"] > 0
                assert short[0]["x"] + short[0]["width"] < full[0]["x"]  # side by side
                assert page.locator("text", has_text="Small sample:").count() == 1
                assert page.locator("#small-outcomes-0").count() == 1
                assert page.locator("#small-outcomes-1").count() == 0
    assert errors == []
