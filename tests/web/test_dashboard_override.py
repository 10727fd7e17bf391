"""A verdict changed is the one the therapist meant (issue 28, points 1 and 4): the verdict row
names the trial it was opened on and stays on it while the game moves on, the change can be
undone, the row has its own close, and Esc only stops the robot. The data sheet and the
report then say the same of that trial, and the report corrects it again with a reason.

A real server (simulated robot at its real pace) and Debian's chromium at 1366x768.
"""

from __future__ import annotations

import csv
import io
from typing import TYPE_CHECKING

from tests.web.browser import NEEDS_CHROMIUM, press, screenshot, wait_until

if TYPE_CHECKING:
    from playwright.sync_api import Page

pytestmark = NEEDS_CHROMIUM


def _session_id(page: Page) -> str:
    found = page.evaluate("ui.state && ui.state.session_id")
    assert isinstance(found, str), found
    return found


def _first_row_outcome(page: Page) -> str:
    return str(page.locator("#trials tr").first.locator("td").nth(4).inner_text())


def _sheet(page: Page, url: str, session_id: str) -> list[dict[str, str]]:
    answer = page.request.get(f"{url}/api/sessions/{session_id}/trials.csv")
    assert answer.status == 200, answer.text()
    return list(csv.DictReader(io.StringIO(answer.text().lstrip("\ufeff"))))


def test_a_verdict_lands_on_the_trial_the_row_was_opened_on(
    paced_server: str, playing: tuple[Page, list[str]]
) -> None:
    page, errors = playing
    session = _session_id(page)
    wait_until(page, "() => ui.state && ui.state.trial_index === 0 && ui.state.phase === 'respond'")
    press(page, "o")
    target = page.locator("#override-target").inner_text()
    assert "trial 1 — line 1" in target and "in progress" in target, target

    # Meanwhile the child succeeds (here: a script's verdict on trial 1) and line 2 begins.
    answer = page.request.post(
        f"{paced_server}/api/sessions/{session}/override",
        data={"outcome": "independent_correct", "trial": 0},
        headers={"Origin": paced_server},
    )
    assert answer.status == 200, answer.text()
    wait_until(page, "() => ui.state.trial_index === 1")
    page.locator("#trials tr").first.wait_for()
    # The row still names trial 1: the key lands there, not on line 2 now playing.
    assert "trial 1 — line 1" in page.locator("#override-target").inner_text()
    screenshot(page, "override-pinned")
    press(page, "3")
    page.wait_for_selector("#override-done:visible")
    assert page.locator("#override-done-text").inner_text() == "Trial 1 (line 1) set to incorrect"
    wait_until(
        page,
        "() => document.querySelector('#trials tr td:nth-child(5)').textContent.startsWith('incorrect')",
    )
    # Line 2 was neither cut short nor judged.
    assert page.evaluate("ui.state.trial_index") == 1
    assert page.locator("#trials tr").count() == 1
    screenshot(page, "override-done")

    page.click("#override-undo")
    wait_until(
        page,
        "() => document.querySelector('#trials tr td:nth-child(5)').textContent.startsWith('independent')",
    )
    assert page.locator("#override-done-text").inner_text() == "Trial 1: change undone"
    assert _first_row_outcome(page).startswith("independent correct")

    # Point 4: the row closes with its own button; Esc stops the robot and does only that.
    press(page, "o")
    page.wait_for_selector("#override:visible")
    page.click("#override-close")
    assert page.locator("#override").is_hidden()
    press(page, "o")
    press(page, "Escape")
    wait_until(page, "() => ui.state.stop_latched === true")
    assert page.locator("#override").is_visible()
    screenshot(page, "override-esc-stops")

    # The data sheet says what the dashboard says, with every change.
    [first] = _sheet(page, paced_server, session)
    assert first["outcome"] == "independent_correct", first
    assert first["verdict_changes"].count(">") == 3, first["verdict_changes"]

    # The report corrects it again, with a reason, and shows the changes.
    page.goto(f"{paced_server}/reports/sessions/{session}")
    page.click("[data-correct='1']")
    page.select_option("#correct-form select[name=outcome]", "prompted_correct")
    page.fill("#correct-form input[name=reason]", "the therapist's hand guided her")
    page.click("#correct-go")
    page.wait_for_selector("details.changes summary")
    page.click("details.changes summary")
    changes = page.locator("details.changes li").all_inner_texts()
    assert len(changes) == 4 and "the therapist's hand guided her" in changes[-1], changes
    assert "Prompted" in page.locator("table.trials tbody tr").first.inner_text()
    screenshot(page, "report-correction")
    [first] = _sheet(page, paced_server, session)
    assert first["outcome"] == "prompted_correct"
    assert errors == []
