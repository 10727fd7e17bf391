"""The French interface is whole: with the interface language French, every page a therapist or
an admin sees shows only French words from the catalogue, or data (numbers, dates, the child's
name and code, the rhymes' own words...; see tests/web/french.py for the list and why).

Each page is looked at as a person sees it (the dashboard before and during a session, with the
verdict row open, at 1366x768 and 1024x600; the tablet at 1280x800); the failure lists, per
page, each string neither French nor data. Screenshots go to COMPTINE_SCREENSHOT_DIR when set.

A real server (COMPTINE_INTERFACE_LANGUAGE=fr, the simulated robot at its real pace) and
Debian's chromium.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import TYPE_CHECKING, Any

import pytest

from server.store import open_store
from server.store.models import Child
from tests.reports.helpers import DAY_A, DAY_B, SESSION_A, SESSION_B, add_session
from tests.web.browser import (
    LAPTOP,
    NEEDS_CHROMIUM,
    PACED,
    PASSWORD,
    TABLET,
    chromium,
    collect_errors,
    log_in,
    press,
    screenshot,
    serve,
    stop_session,
    wait_until,
)
from tests.web.french import Judge, report, unaccounted

if TYPE_CHECKING:
    from playwright.sync_api import Page, ViewportSize

pytestmark = NEEDS_CHROMIUM

SMALL: ViewportSize = {"width": 1024, "height": 600}
CHILD, CODE = "Léa", "C-042"
# The test's data, shown as it is: the child's name and code, the account's username, the
# name tests/reports/helpers.py gives the therapist who changed a seeded verdict.
JUDGE = Judge(names=frozenset({CHILD, CODE, "admin", "Dr Martin"}))
CHARTS = ("outcomes", "poses", "progress", "causes", "similarity")


def _look(page: Page, name: str, found: dict[str, list[str]], judge: Judge = JUDGE) -> None:
    """Note the words of ``page`` neither French nor data, as ``name``; its screenshot."""
    page.wait_for_load_state("load")
    page.wait_for_timeout(300)  # the page's scripts fill in what they fetched
    wait_until(page, "() => [...document.images].every((img) => img.complete)", timeout_ms=10_000)
    found[name] = unaccounted(page, judge)
    screenshot(page, "fr-" + re.sub(r"[^a-z0-9]+", "-", name.lower()).strip("-"))


def _verdict(found: dict[str, list[str]], errors: list[str]) -> None:
    """Fail with every page's unaccounted strings, and the pages' script errors."""
    message = report(found) if any(found.values()) else ""
    if errors:
        message += "\nScript errors on the pages:\n" + "\n".join(f"    {e}" for e in errors)
    if message:
        pytest.fail(message, pytrace=False)


def _both_sizes(page: Page, name: str, found: dict[str, list[str]]) -> None:
    """The dashboard at 1366x768, then at 1024x600 (and back)."""
    _look(page, f"{name} 1366x768", found)
    page.set_viewport_size(SMALL)
    _look(page, f"{name} 1024x600", found)
    page.set_viewport_size(LAPTOP)


def _connected(page: Page) -> None:
    """Until the page's socket to the server is up (its pill says so)."""
    page.wait_for_selector("#pill-socket.ok", timeout=20_000)


@pytest.mark.timeout(400)
def test_every_page_before_a_session_is_in_french(tmp_path: Path) -> None:
    found: dict[str, list[str]] = {}
    errors: list[str] = []
    with serve(tmp_path, COMPTINE_INTERFACE_LANGUAGE="fr", **PACED) as url, chromium() as browser:
        page = browser.new_context(viewport=LAPTOP).new_page()
        collect_errors(page, errors)
        page.goto(f"{url}/login")
        _look(page, "login", found)
        page.fill("input[name=username]", "admin")
        page.fill("input[name=password]", "not the password at all")
        page.click("button[type=submit]")
        page.wait_for_selector("#login-error")
        _look(page, "login, wrong password", found)

        log_in(page, url)
        _connected(page)
        _both_sizes(page, "dashboard, no session", found)

        page.goto(f"{url}/account/password")
        _look(page, "password", found)
        page.fill("input[name=current_password]", PASSWORD)
        page.fill("input[name=new_password]", "short")
        page.fill("input[name=repeat_password]", "different")
        page.evaluate("document.getElementById('password').noValidate = true")
        page.click("#password button[type=submit]")
        page.wait_for_selector("#password-error:not([hidden])")
        _look(page, "password, refused", found)

        page.goto(f"{url}/children")
        page.wait_for_selector("#children-empty:not([hidden])")
        _look(page, "children, none", found)
        page.fill("#child-form input[name=display_name]", CHILD)
        page.fill("#child-form input[name=code]", CODE)
        page.click("#save-child")
        page.wait_for_selector(f"#children tr:has-text('{CODE}')")
        _look(page, "children, one", found)
        page.click(f"#children tr:has-text('{CODE}') button")
        page.wait_for_selector("#sharing:not([hidden])")
        _look(page, "children, editing one", found)
        [child] = page.request.get(f"{url}/api/children").json()

        page.goto(f"{url}/account")
        _look(page, "account", found)

        page.goto(f"{url}/children/{child['id']}/personalise")
        _connected(page)
        _look(page, "personalise", found)

        # Not the API docs (/docs): Swagger UI's own words come with its bundle, and the
        # OpenAPI description is the REST contract, in English for every client (README).
    _verdict(found, errors)


def _seed(data_dir: Path) -> int:
    """Léa, with two ended sessions of mains-en-lair (every outcome, causes, similarity)."""
    data_dir.mkdir(parents=True)
    store = open_store(f"sqlite:///{data_dir / 'comptine.db'}")
    try:
        with store.sessions.begin() as db:
            child = Child(code=CODE, display_name=CHILD, preferred_language="fr")
            db.add(child)
            db.flush()
            details: list[dict[str, Any]] = [
                {"similarity": 0.9},
                {"similarity": 0.7, "fix": "arms_higher"},
                {"cause": "attempted", "similarity": 0.4, "fix": "elbows_bend"},
                {"cause": "no_movement"},
                {},
            ]
            add_session(db, "seeded-a", child.id, DAY_A, SESSION_A, details=details)
            add_session(db, "seeded-b", child.id, DAY_B, SESSION_B, details=details[:4])
            return child.id
    finally:
        store.close()


@pytest.mark.timeout(400)
def test_every_page_of_a_session_is_in_french(tmp_path: Path) -> None:
    child_id = _seed(tmp_path / "var")
    found: dict[str, list[str]] = {}
    errors: list[str] = []
    with serve(tmp_path, COMPTINE_INTERFACE_LANGUAGE="fr", **PACED) as url, chromium() as browser:
        laptop = browser.new_context(viewport=LAPTOP)
        page = laptop.new_page()
        collect_errors(page, errors)
        log_in(page, url)
        page.wait_for_selector(f"#child-select option[value='{child_id}']", state="attached")
        page.select_option("#child-select", str(child_id))
        page.select_option("#rhyme-select", "mains-en-lair")
        page.click("#start-session")
        wait_until(page, "() => ui.state && ui.state.status === 'running'", timeout_ms=20_000)
        wait_until(page, "() => ui.state.phase === 'respond'", timeout_ms=30_000)
        _both_sizes(page, "dashboard, session playing", found)

        # The tablet, as the therapist opens it (and as a tablet not paired yet sees it),
        # while the French rhyme plays (the tablet speaks the rhyme's language).
        tablet = browser.new_context(viewport=TABLET, storage_state=laptop.storage_state())
        child_page = tablet.new_page()
        collect_errors(child_page, errors)
        child_page.goto(f"{url}/tablet")
        _look(child_page, "tablet", found)
        stranger = browser.new_context(viewport=TABLET).new_page()
        stranger.goto(f"{url}/tablet")
        _look(stranger, "tablet, not paired", found)

        # A trial recorded (a script's verdict), then the verdict row opened on it.
        session = page.evaluate("ui.state.session_id")
        ended = page.request.post(
            f"{url}/api/sessions/{session}/override",
            data={"outcome": "prompted_correct", "trial": 0},
            headers={"Origin": url},
        )
        assert ended.status == 200, ended.text()
        page.wait_for_selector("#trials tr", timeout=20_000)
        press(page, "o")
        page.wait_for_selector("#override:visible")
        _both_sizes(page, "dashboard, verdict row", found)
        press(page, "3")
        page.wait_for_selector("#override-done:visible")
        _look(page, "dashboard, verdict changed", found)

        page.click("#commands [data-action=stop]")
        page.wait_for_selector("#stop-session-dialog[open]")
        _look(page, "dashboard, ending the session", found)
        page.click("#stop-session-keep")
        stop_session(page)
        wait_until(page, "() => ui.state.status === 'ended'", timeout_ms=30_000)
        _both_sizes(page, "dashboard, session ended", found)

        for name, shown in (("session report, live", session), ("session report", "seeded-a")):
            page.goto(f"{url}/reports/sessions/{shown}")
            _look(page, name, found)
        page.click("[data-correct='1']")
        page.wait_for_selector("#correct-dialog[open]")
        _look(page, "session report, correcting a trial", found)

        page.goto(f"{url}/reports/children/{child_id}")
        wait_until(
            page,
            "() => [...document.querySelectorAll('.charts img')]"
            ".every((img) => img.complete && img.naturalWidth > 0)",
        )
        _look(page, "child report", found)
        page.click("#erase-open")
        page.wait_for_selector("#erase-dialog[open]")
        _look(page, "child report, erasing", found)
        for chart in CHARTS:  # each chart's words: text the browser lays out
            page.goto(f"{url}/api/children/{child_id}/charts/{chart}.svg")
            _look(page, f"child report, chart {chart}", found)
    _verdict(found, errors)
