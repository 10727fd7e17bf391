"""The proposed plan on the set-up form (issue 31, point 3), at 1366x768: picking a child on
record and a rhyme shows the plan their programme proposes; a step can be taken out; the
session started follows the plan, or plays the rhyme as written once the box is unchecked.

A real server (simulated robot at its real pace) and Debian's chromium.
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


def test_the_form_shows_the_plan_and_the_session_follows_it(paced_server: str) -> None:
    with admin_client(paced_server) as client:
        made = client.post("/api/children", json={"display_name": "Noé"})
        assert made.status_code == 201, made.text
        child_id = str(made.json()["id"])
    with logged_in(paced_server, csp=True) as (page, errors):
        page.wait_for_selector(f"#child-select option[value='{child_id}']", state="attached")
        page.select_option("#child-select", child_id)
        page.select_option("#rhyme-select", "mains-en-lair")
        page.locator("#plan-box").wait_for()
        summary = page.locator("#plan-summary").inner_text()
        # New to everything: each of the eight gestures four times, then one to end on.
        assert (
            summary == "33 trials, at most 10 min: 32 baseline, 1 to end on; the last on Hands up."
        )
        page.click("#plan-box summary")
        assert page.locator("#plan-steps li").count() == 33
        page.click("#plan-steps li:first-child button")
        assert page.locator("#plan-steps li").count() == 32
        assert page.locator("#plan-summary").inner_text().startswith("32 trials")
        # The therapist starts hands on head at the gestural rung this session.
        page.click("#plan-box details:nth-of-type(2) summary")
        page.select_option("#plan-starts select[name=hands_on_head]", "2")
        screenshot(page, "setup-form-plan")
        with page.expect_request(
            lambda r: r.url.endswith("/api/sessions") and r.method == "POST"
        ) as sent:
            page.click("#start-session")
        posted = sent.value.post_data_json
        assert posted is not None
        assert posted["start_points"] == {"hands_on_head": {"rung": 2, "delay_s": 0}}
        assert len(posted["plan"]["steps"]) == 32
        page.wait_for_selector("#session-status:text-is('running')", timeout=20_000)
        wait_until(page, "() => ui.state && ui.state.line_count === 32")
        assert page.evaluate("ui.state.purpose") == "baseline"
        stop_session(page)
        page.wait_for_selector("#session-status:text-is('ended')", timeout=30_000)
        # Unchecked: the rhyme as written, once.
        page.uncheck("#plan-follow")
        page.click("#start-session")
        wait_until(
            page, "() => ui.state && ui.state.status === 'running' && ui.state.line_count === 8"
        )
        assert page.evaluate("ui.state.purpose") is None
        stop_session(page)
    assert errors == []
