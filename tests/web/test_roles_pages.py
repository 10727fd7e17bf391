"""Roles on the pages: a child shared from the children page; a therapist's dashboard shows
a session of a child not shared with them as such, with nothing of the child, and its Pause
still works.

A real server and Debian's chromium at 1366x768 (see browser.py); the second account is
made with `comptine users add`, as an admin would.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

from tests.web.browser import (
    LAPTOP,
    NEEDS_CHROMIUM,
    chromium,
    collect_errors,
    log_in,
    screenshot,
    serve,
    start_from_form,
)

pytestmark = NEEDS_CHROMIUM

ANA_PASSWORD = "ana's long password"


def _add_therapist(tmp_path: Path, username: str, password: str) -> None:
    env = {**os.environ, "COMPTINE_DATA_DIR": str(tmp_path / "var")}
    made = subprocess.run(
        [sys.executable, "-m", "server", "users", "add", username, "--password-stdin"],
        input=password + "\n",
        env=env,
        capture_output=True,
        text=True,
        check=False,
        timeout=60,
    )
    assert made.returncode == 0, made.stderr
    assert "(therapist)" in made.stdout


def test_a_child_is_shared_and_another_therapist_s_session_stays_private(
    tmp_path: Path,
) -> None:
    with serve(tmp_path) as url, chromium() as browser:
        _add_therapist(tmp_path, "ana", ANA_PASSWORD)
        admin = browser.new_context(viewport=LAPTOP).new_page()
        ana = browser.new_context(viewport=LAPTOP).new_page()
        errors: list[str] = []
        collect_errors(admin, errors)
        collect_errors(ana, errors)
        log_in(admin, url)
        # The admin adds Lina and shares her with ana from the children page.
        admin.goto(f"{url}/children")
        admin.fill("#child-form input[name=display_name]", "Lina")
        admin.click("#save-child")
        admin.wait_for_selector("#children tr:has-text('Lina') button:text-is('Edit')")
        admin.click("#children tr:has-text('Lina') button:text-is('Edit')")
        admin.wait_for_selector("#sharing:not([hidden]) li:text-is('Nobody else yet.')")
        admin.fill("#sharing input[name=username]", "ana")
        admin.click("#share-child")
        admin.wait_for_selector("#shared-list li:has-text('(ana)')")
        screenshot(admin, "children-sharing")
        # Ana sees Lina; then a session of a child she does not see starts.
        ana.goto(f"{url}/login")
        ana.fill("input[name=username]", "ana")
        ana.fill("input[name=password]", ANA_PASSWORD)
        ana.click("button[type=submit]")
        ana.wait_for_url("**/dashboard")
        listed = ana.evaluate(
            "api('GET', '/api/children').then((c) => c.map((x) => x.display_name))"
        )
        assert listed == ["Lina"]
        admin.goto(f"{url}/dashboard")
        admin.wait_for_selector("#rhyme-select option[value='mains-en-lair']", state="attached")
        start_from_form(admin, "Noé")
        ana.wait_for_selector("#session-who:has-text('not shared with you')", timeout=20_000)
        ana.wait_for_selector("#phase:text-is('waiting for the child')", timeout=60_000)
        page_text = ana.locator("body").inner_text()
        assert "Noé" not in page_text, "the child's name reached a page that may not see it"
        assert "another therapist's child" in ana.locator("#bar-line").inner_text()
        assert ana.locator("#obs-child").inner_text() == "child: not shown"
        for action in ("repeat", "previous", "skip", "override-menu"):
            assert ana.locator(f'#commands [data-action="{action}"]').is_disabled(), action
        assert ana.locator("#btn-pause").is_enabled()
        screenshot(ana, "dashboard-private-session")
        ana.click("#btn-pause")
        admin.wait_for_selector("#session-status:has-text('paused')", timeout=15_000)
        assert ana.locator("#line-words").inner_text() == ""
    assert errors == []
