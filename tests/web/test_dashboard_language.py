"""One language, human words (issue 21, point 7): the therapist's page speaks the interface's
language while the robot sings the rhyme's; overrides, refusals and moments read as words.

A real server (simulated robot at its real pace, a French rhyme, an English interface) and
Debian's chromium at 1366x768.
"""

from __future__ import annotations

import re
from typing import TYPE_CHECKING

from tests.web.browser import NEEDS_CHROMIUM, logged_in, screenshot

if TYPE_CHECKING:
    from playwright.sync_api import Page

pytestmark = NEEDS_CHROMIUM


def test_the_dashboard_speaks_english_while_the_robot_sings_french(
    playing: tuple[Page, list[str]],
) -> None:
    page, errors = playing
    # The line's words are the rhyme's; the pose's name is the interface's.
    page.wait_for_selector('#line-words:text-is("Mains en l\'air")', timeout=10_000)
    assert page.locator("#line-pose").inner_text() == "Hands up"
    names = page.locator("#scores .name").all_inner_texts()
    assert "Hands up" in names and "Mains en l'air" not in names, names
    # An alert's moment is a time of day, written one way.
    page.wait_for_selector("#alerts li time", timeout=20_000)
    when = page.locator("#alerts li time").first.inner_text()
    assert re.fullmatch(r"\d\d:\d\d:\d\d", when), when

    # An override before the robot's verdict says so in words, not "pending → by ...".
    page.wait_for_selector("#phase:text-is('waiting for the child')", timeout=30_000)
    page.click('#commands [data-action="override-menu"]')
    page.click('#override [data-outcome="prompted_correct"]')
    row = page.locator("#trials tr").first
    row.wait_for(timeout=10_000)
    cells = row.locator("td").all_inner_texts()
    assert cells[-1].startswith("set by Administrator while the line played"), cells
    assert cells[4].startswith("prompted correct"), cells
    screenshot(page, "dashboard-language")

    # A refused field is named as the form names it, without the code's words.
    said = page.evaluate(
        "reason({detail: [{loc: ['body', 'birth_year'], msg: 'Value error, birth year "
        "must be between 1996 and 2026'}]})"
    )
    assert said == "Birth year: must be between 1996 and 2026", said
    assert errors == []


def test_a_wrong_code_at_erasure_is_told_in_the_therapists_words(paced_server: str) -> None:
    with logged_in(paced_server) as (page, errors):
        answer = page.request.post(
            f"{paced_server}/api/children",
            data={"display_name": "Noé"},
            headers={"Origin": paced_server},
        )
        assert answer.status == 201, answer.text()
        child = answer.json()
        page.goto(f"{paced_server}/reports/children/{child['id']}")
        page.click("#erase-open")
        page.fill("#erase-form input[name=code]", "NOT-THE-CODE")
        page.click("#erase-go")
        page.wait_for_selector("#erase-error:not(:empty)", timeout=10_000)
        said = page.locator("#erase-error").inner_text()
        assert said.startswith("That is not this child's code"), said
        assert "confirm=" not in said
        screenshot(page, "report-erase-mismatch")
        assert page.request.get(f"{paced_server}/api/children/{child['id']}").status == 200
    assert errors == []
