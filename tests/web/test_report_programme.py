"""The report a clinic files (issue 31 point 5), in a browser: a child with six sessions
whose targets changed status, each target's row with its changes and the override in
force, the programme's charts drawn; the session summary's note written from its page and
printed on A4 with no buttons, no form and every column in.

A real server on a database filled beforehand, and Debian's chromium at 1366x768. With
COMPTINE_SCREENSHOT_DIR set, the pages are saved there (child.png, print.png, print.pdf).
"""

from __future__ import annotations

from pathlib import Path

from server.store import open_store
from server.store.target_overrides import add_override
from tests.reports.programme_seed import seed_programme, session_id
from tests.web.browser import (
    NEEDS_CHROMIUM,
    SCREENSHOT_DIR,
    logged_in,
    screenshot,
    serve,
    wait_until,
)

pytestmark = NEEDS_CHROMIUM

# A4 at the browser's 96 dots an inch, less the print stylesheet's 12 mm margins.
A4_WIDTH_PX = round((210 - 2 * 12) / 25.4 * 96)
IMAGES_LOADED = (
    "() => [...document.querySelectorAll('.charts img')]"
    ".every((img) => img.complete && img.naturalWidth > 0)"
)


def _seed(data_dir: Path) -> int:
    """Maël's six sessions, and an override of arms_forward; returns his id."""
    data_dir.mkdir()
    store = open_store(f"sqlite:///{data_dir / 'comptine.db'}")
    try:
        child_id = seed_programme(store.sessions)
        add_override(
            store.sessions, child_id, "arms_forward", "maintenance", "does it at home", by="Dr Roy"
        )
        return child_id
    finally:
        store.close()


def test_the_child_s_report_shows_each_target_its_changes_and_charts(tmp_path: Path) -> None:
    child_id = _seed(tmp_path / "var")
    with serve(tmp_path) as url, logged_in(url, wait_for_rhymes=False) as (page, errors):
        page.goto(f"{url}/reports/children/{child_id}?lang=en")
        wait_until(page, IMAGES_LOADED)
        rows = page.locator("table.targets tbody tr")
        assert rows.count() == 4
        hands_up = page.locator("tr[data-gesture=hands_up]")
        assert "maintenance" in hands_up.inner_text()
        changes = hands_up.locator(".phases li").all_inner_texts()
        assert [c.split(" ", 1)[1] for c in changes] == [
            "baseline",
            "acquisition",
            "mastered",
            "maintenance",
        ]
        arms = page.locator("tr[data-gesture=arms_forward]").inner_text()
        assert "Dr Roy" in arms and "does it at home" in arms and "0 of 3 sessions" in arms
        # The programme's charts, as wide as the page's column and not cut.
        for name in ("targets", "mastered"):
            img = page.locator(f".programme img[src*='/charts/{name}.svg']")
            box = img.bounding_box()
            assert box is not None and box["width"] > 900 and box["height"] > 300, (name, box)
        screenshot(page, "child")
        screenshot(page, "child-page", full_page=True)

        # Printed: no buttons, and every chart and table within the A4 page's width.
        page.set_viewport_size({"width": A4_WIDTH_PX, "height": 1000})
        page.emulate_media(media="print")
        assert not page.locator(".buttons").first.is_visible()
        for img in [*page.locator(".charts img").all(), *page.locator("table").all()]:
            box = img.bounding_box()
            assert box is not None and box["x"] + box["width"] <= A4_WIDTH_PX + 1, box
        screenshot(page, "child-print", full_page=True)
        if SCREENSHOT_DIR:
            page.pdf(path=str(Path(SCREENSHOT_DIR) / "child.pdf"), format="A4")
    assert errors == []


def test_the_session_summary_takes_a_note_and_prints_on_a4(tmp_path: Path) -> None:
    _seed(tmp_path / "var")
    last = session_id(6)
    with serve(tmp_path) as url, logged_in(url, wait_for_rhymes=False) as (page, errors):
        page.goto(f"{url}/reports/sessions/{last}?lang=en")
        assert "No note for this session." in page.locator("#note").inner_text()
        page.fill("#note-input", "Calm and attentive.\nAsked for the song again at the end.")
        page.click("#note-save")
        page.wait_for_selector("#note .note-by")
        assert "Asked for the song again" in page.locator("#note-text").inner_text()
        page.fill("#note-input", "x" * 5000 + "y")  # the field stops at 5000 characters
        assert len(page.input_value("#note-input")) == 5000

        page.set_viewport_size({"width": A4_WIDTH_PX, "height": 1000})
        page.emulate_media(media="print")
        for hidden in ("header", "#note-form", "[data-correct]"):
            assert not page.locator(hidden).first.is_visible(), hidden
        assert page.locator("#note-text").is_visible()
        # Every column of the trials' table within the page's width.
        table = page.locator("table.trials").bounding_box()
        assert table is not None and table["x"] + table["width"] <= A4_WIDTH_PX + 1, table
        screenshot(page, "print", full_page=True)
        if SCREENSHOT_DIR:
            page.pdf(path=str(Path(SCREENSHOT_DIR) / "print.pdf"), format="A4")
    assert errors == []
