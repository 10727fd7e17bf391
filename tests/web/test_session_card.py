"""The session card (issue 28, point 9): it names the rhyme by its title, shows the child's
notes from their record while their session plays, and an ended session shows no line.

A real server (simulated robot at its real pace) and Debian's chromium at 1366x768.
"""

from __future__ import annotations

from tests.web.browser import (
    NEEDS_CHROMIUM,
    admin_client,
    logged_in,
    screenshot,
    stop_session,
    wait_until,
)

pytestmark = NEEDS_CHROMIUM


def test_the_card_names_the_rhyme_and_shows_the_childs_notes(paced_server: str) -> None:
    with admin_client(paced_server) as client:
        made = client.post(
            "/api/children",
            json={"display_name": "Noé", "notes": "likes the robot to wave first"},
        )
        assert made.status_code == 201, made.text
        child = made.json()
    with logged_in(paced_server) as (page, errors):
        page.wait_for_selector(f"#child-select option[value='{child['id']}']", state="attached")
        page.select_option("#child-select", str(child["id"]))
        page.select_option("#rhyme-select", "mains-en-lair")
        # The form says what the rhyme asks before it is chosen: its length, its movements, its
        # gestures by name.
        facts = page.locator("#rhyme-facts")
        page.wait_for_function(
            "() => document.getElementById('rhyme-facts').textContent.includes(' new to Noé')"
        )
        assert facts.inner_text().startswith("8 lines · 1 movement · level 2 of 3 · sung and ")
        assert ": Hands up, Hands on head, " in facts.inner_text()
        assert "8 new to Noé: Hands up, " in facts.inner_text()  # no trial of any of them yet
        page.click("#start-session")
        page.wait_for_selector("#session-status:text-is('running')", timeout=20_000)
        assert page.locator("#session-who").inner_text() == "Noé — Mains en l'air (fr)"
        notes = page.locator("#child-notes")
        notes.wait_for()
        assert notes.inner_text() == "Notes: likes the robot to wave first"
        # The last trials are in the card, in view without scrolling to the log.
        session = page.evaluate("ui.state.session_id")
        wait_until(page, "() => ui.state.trial_index === 0")
        ended = page.request.post(
            f"{paced_server}/api/sessions/{session}/override",
            data={"outcome": "prompted_correct", "trial": 0},
            headers={"Origin": paced_server},
        )
        assert ended.status == 200, ended.text()
        first = page.locator("#recent-trials li").first
        first.wait_for(timeout=10_000)
        assert first.inner_text() == "#1 · line 1 · Hands up: prompted correct"
        screenshot(page, "dashboard-child-notes")
        stop_session(page)
        page.wait_for_selector("#session-status:text-is('ended')", timeout=15_000)
        assert page.locator("#line-picture").is_hidden()
        assert page.locator("#next-line").inner_text() == "—"
    assert errors == []
