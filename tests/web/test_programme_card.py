"""The child's programme on the children page (issue 31, point 1), in Debian's chromium at
1366x768 on a real server: each target's status, since when and why it is not mastered
yet, the criterion with its history, changed there, and an override made with its reason,
shown, then withdrawn."""

from __future__ import annotations

from collections.abc import Iterator
from datetime import datetime, timedelta
from pathlib import Path

import pytest

from server.store.engine import make_engine, make_session_factory
from tests.reports.helpers import add_session
from tests.web.browser import (
    LAPTOP,
    NEEDS_CHROMIUM,
    QUICK,
    admin_client,
    logged_in,
    screenshot,
    serve,
)

pytestmark = NEEDS_CHROMIUM

GOOD: list[tuple[str, int, str, float | None]] = [
    *[("hands_up", 0, "independent_correct", 1.0) for _ in range(4)],
    ("hands_on_head", 2, "prompted_correct", 2.0),
    *[("arms_forward", 0, "independent_correct", 1.0) for _ in range(3)],
]


@pytest.fixture
def server(tmp_path: Path) -> Iterator[tuple[str, Path]]:
    """A real server; its URL and its data folder."""
    with serve(tmp_path, **QUICK) as url:
        yield url, tmp_path / "var"


def test_the_programme_says_why_each_target_is_not_mastered_yet(
    server: tuple[str, Path],
) -> None:
    url, data = server
    with admin_client(url) as client:
        made = client.post("/api/children", json={"display_name": "Noé", "code": "C-NOE"})
        assert made.status_code == 201, made.text
        child_id = made.json()["id"]
    engine = make_engine(f"sqlite:///{data / 'comptine.db'}")
    try:
        start = datetime.now().astimezone() - timedelta(weeks=3)
        with make_session_factory(engine).begin() as db:
            for week in range(3):
                add_session(db, f"w{week}", child_id, start + timedelta(weeks=week), GOOD)
    finally:
        engine.dispose()

    with logged_in(url, wait_for_rhymes=False) as (page, errors):
        page.set_viewport_size(LAPTOP)
        page.goto(f"{url}/children")
        page.click(f"#children tr[data-id='{child_id}'] button")
        page.wait_for_selector("#targets tr[data-gesture='hands_on_head']")
        head = page.locator("#targets tr[data-gesture='hands_on_head']")
        assert "acquisition" in head.inner_text()
        assert "0 of 3 sessions; last session had 1 trial, 4 needed" in head.inner_text()
        forward = page.locator("#targets tr[data-gesture='arms_forward']").inner_text()
        assert "last session had 3 trials, 4 needed" in forward
        assert "mastered" in page.locator("#targets tr[data-gesture='hands_up']").inner_text()
        assert "the default" in page.locator("#criteria-history").inner_text()

        # The criterion changes from the card, and its history says who chose it when.
        page.select_option("#criterion", "80%-5-2")
        page.click("#save-criterion")
        page.wait_for_selector("#criteria-history li:nth-child(2)")
        assert "80%-5-2 — from" in page.locator("#criteria-history").inner_text()
        assert "5 needed" in page.locator("#targets tr[data-gesture='hands_on_head']").inner_text()

        # An override, with its reason, shown beside the computed status.
        page.select_option("#override-form select[name=gesture]", "hands_on_head")
        page.select_option("#override-form select[name=status]", "mastered")
        page.fill("#override-form input[name=reason]", "Does it every time at school")
        page.click("#save-override")
        page.wait_for_selector("#targets tr[data-gesture='hands_on_head'] .overridden")
        assert "Does it every time at school" in page.locator("#overrides").inner_text()
        page.locator("#programme").scroll_into_view_if_needed()
        screenshot(page, "children")
        page.click("#overrides button")
        page.wait_for_selector(
            "#targets tr[data-gesture='hands_on_head'] .overridden", state="detached"
        )
        assert "withdrawn" in page.locator("#overrides").inner_text()
        assert errors == []
