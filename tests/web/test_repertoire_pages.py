"""The repertoire as the therapist and the child see it (issue 30): the set-up form offers
every rhyme with its facts at 1366x768, and the tablet shows a line of each new rhyme, its
words and its gesture's picture, at 1280x800. With COMPTINE_SCREENSHOT_DIR set, each is saved
for a person to look at."""

from __future__ import annotations

from collections.abc import Iterator
from typing import TYPE_CHECKING
from urllib.parse import urlsplit

import httpx
import pytest

from server.library.loading import load_library
from server.paths import RHYMES_DIR
from tests.web.browser import (
    NEEDS_CHROMIUM,
    QUICK,
    TABLET,
    admin_client,
    chromium,
    collect_errors,
    laptop_in,
    screenshot,
    serve,
)

if TYPE_CHECKING:
    from playwright.sync_api import Page

pytestmark = NEEDS_CHROMIUM
LIBRARY = load_library(RHYMES_DIR)
NEW = sorted(set(LIBRARY.rhymes) - {"mains-en-lair", "hands-up"})


@pytest.fixture(scope="module")
def server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[str]:
    with serve(tmp_path_factory.mktemp("repertoire"), **QUICK) as url:
        yield url


def test_the_set_up_form_offers_every_rhyme_with_its_facts(server: str) -> None:
    with admin_client(server) as client:
        made = client.post(
            "/api/children", json={"display_name": "Amy", "preferred_language": "en"}
        )
        assert made.status_code == 201, made.text
        child_id = str(made.json()["id"])
    with chromium() as browser:
        page, errors = laptop_in(browser, server, csp=True)
        values = page.eval_on_selector_all(
            "#rhyme-select option", "options => options.map(o => o.value)"
        )
        assert set(LIBRARY.rhymes) <= set(values)
        for rid in NEW:
            page.select_option("#rhyme-select", rid)
            facts = page.locator("#rhyme-facts").inner_text()
            assert str(len(LIBRARY.rhymes[rid].lines)) in facts, (rid, facts)
            assert f"level {LIBRARY.level(LIBRARY.rhymes[rid])} of 3" in facts, (rid, facts)
            assert "sung and shown in about " in facts
            source = page.locator("#rhyme-source").inner_text()
            assert source == f"Text: {LIBRARY.rhymes[rid].source}"
        # A child on record: which gestures would be new, and a French rhyme for an English
        # speaker said before Start.
        page.wait_for_selector(f"#child-select option[value='{child_id}']", state="attached")
        page.select_option("#child-select", child_id)
        page.select_option("#rhyme-select", "tourne-petit-moulin")
        page.wait_for_function(
            "() => document.getElementById('rhyme-facts').textContent.includes(' new to Amy')"
        )
        warning = page.locator("#rhyme-warning")
        assert warning.is_visible() and "Amy's language is en" in warning.inner_text()
        screenshot(page, "setup-form-repertoire")
    assert errors == []


def _line_shown(tablet: Page, client: httpx.Client, rid: str) -> tuple[str, str | None]:
    session = client.post("/api/sessions", json={"child_name": "Lou", "rhyme_id": rid}).json()
    sid = session["session_id"]
    assert client.post(f"/api/sessions/{sid}/start").status_code == 200
    tablet.wait_for_selector("body[data-phase=demonstrate].playing", timeout=30_000)
    tablet.wait_for_timeout(700)  # the picture's fade
    words = tablet.locator("#words").inner_text()
    picture = tablet.evaluate(
        """() => [...document.querySelectorAll('#card img.layer')]
              .filter(img => Number(getComputedStyle(img).opacity) > 0.5)
              .map(img => img.getAttribute('src'))[0] || null"""
    )
    screenshot(tablet, f"tablet-line-{rid}")
    client.post(f"/api/sessions/{sid}/stop")
    tablet.wait_for_selector("body.ended, body.idle", state="attached", timeout=30_000)
    return words, picture


def test_the_tablet_shows_a_line_of_each_new_rhyme_with_its_picture(server: str) -> None:
    errors: list[str] = []
    with admin_client(server) as client, chromium() as browser:
        pairing = client.get("/api/auth/pairing").json()["tablet_url"]
        tablet = browser.new_context(viewport=TABLET).new_page()
        collect_errors(tablet, errors, csp=True)
        tablet.goto(f"{server}{urlsplit(pairing).path}?{urlsplit(pairing).query}")
        tablet.wait_for_selector("body.idle", state="attached", timeout=10_000)
        for rid in NEW:
            words, picture = _line_shown(tablet, client, rid)
            first = LIBRARY.rhymes[rid].lines[0]
            assert words == first.words, rid
            # A movement's line shows its moving picture, a held pose's its pictogram.
            assert picture == LIBRARY.poses[first.pose].line_picture, (rid, picture)
    assert errors == []
