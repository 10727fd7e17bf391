"""The child's tablet through a whole rhyme, as a child sees it, and every page offline.

A real server (simulated robot speaking instantly, so each "Bravo" is as short as it gets,
and the simulated child, who sometimes needs a prompt) and Debian's chromium at the tablet's
1280x800, driven by Playwright (see browser.py). The page's computed styles are sampled
on every animation frame, so what is measured is what the child saw: the "your turn" cue in
the response window only, the praise fully visible for 2.5 s and more, one picture at a time,
and the end screen. With COMPTINE_SCREENSHOT_DIR set, a screenshot of each phase is saved.
"""

from __future__ import annotations

import json
import shutil
import time
from collections.abc import Iterator
from pathlib import Path
from typing import TYPE_CHECKING, Any
from urllib.parse import urlsplit

import httpx
import pytest

from server.paths import RHYMES_DIR
from tests.web.browser import (
    LAPTOP,
    NEEDS_CHROMIUM,
    QUICK,
    SCREENSHOT_DIR,
    TABLET,
    admin_client,
    chromium,
    collect_errors,
    log_in,
    screenshot,
    serve,
    wait_until,
)

if TYPE_CHECKING:
    from playwright.sync_api import Browser, Page

PRAISE_FULLY_VISIBLE_S = 2.5

pytestmark = NEEDS_CHROMIUM

# Sampled on every frame: the phase, and how visible each screen and picture is.
SAMPLER = """() => {
  const body = document.body;
  const opacity = (id) => Number(getComputedStyle(document.getElementById(id)).opacity);
  const text = document.getElementById("praise-text");
  const star = document.getElementById("reward").getBoundingClientRect();
  const box = text.getBoundingClientRect();
  window.__samples = [];
  const tick = () => {
    window.__samples.push({
      t: performance.now() / 1000,
      phase: body.getAttribute("data-phase"),
      classes: body.className,
      card: opacity("card"),
      layers: [opacity("picture-a"), opacity("picture-b")],
      welcome: opacity("welcome"),
      done: opacity("done"),
      praise: opacity("praise"),
      strong: document.getElementById("praise").className.indexOf("strong") >= 0,
      badge: opacity("card") && opacity("your-turn"),
      praise_fits: text.scrollWidth <= text.clientWidth && text.scrollHeight <= text.clientHeight + 2,
      praise_clear: box.top >= star.bottom && box.bottom <= window.innerHeight,
    });
    requestAnimationFrame(tick);
  };
  tick();
}"""


@pytest.fixture(scope="module")
def server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[str]:
    folder = tmp_path_factory.mktemp("tablet")
    # No pause between lines (QUICK): the praise alone must hold the next line back.
    rhymes = str(_rhymes_with_a_short_one(folder))
    with serve(
        folder, **QUICK, COMPTINE_RHYMES_DIR=rhymes, COMPTINE_RESPONSE_WINDOW_S="2.5"
    ) as url:
        yield url


# The study's rhyme cut to three lines (a static pose each, one the child may well miss):
# the whole session, praise and end included, in a third of the time.
SHORT_RHYME = """title: Trois gestes
language: fr
source: a test rhyme (Mains en l'air cut short)
intro: "Bonjour {name} ! On chante ensemble ? Regarde-moi bien."
outro: "C'est fini, {name}. Au revoir !"
lines:
  - words: Mains en l'air
    pose: hands_up
  - words: Sur la tête
    pose: hands_on_head
  - words: Bras croisés
    pose: arms_crossed
"""


def _rhymes_with_a_short_one(folder: Path) -> Path:
    """A copy of the shipped rhymes with ``trois-gestes`` beside them."""
    rhymes = folder / "rhymes"
    shutil.copytree(RHYMES_DIR, rhymes)
    (rhymes / "trois-gestes").mkdir()
    (rhymes / "trois-gestes" / "rhyme.yaml").write_text(SHORT_RHYME, encoding="utf-8")
    return rhymes


@pytest.fixture
def client(server: str) -> Iterator[httpx.Client]:
    """The admin's client (see ``admin_client``)."""
    with admin_client(server) as client:
        yield client


def _shot(page: Page, name: str) -> None:
    screenshot(page, f"tablet-{name}")


def _wait_for(page: Page, selector: str, timeout_s: float) -> None:
    page.wait_for_selector(selector, state="attached", timeout=timeout_s * 1000)


def _shot_once_shown(
    page: Page, selector: str, timeout_s: float, settle_s: float, name: str
) -> None:
    """Wait for ``selector``, give its fade ``settle_s`` to end, then save the screenshot."""
    _wait_for(page, selector, timeout_s)
    time.sleep(settle_s)
    _shot(page, name)


def _praise_episodes(samples: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Each stretch of frames where the praise showed: how long it was fully visible."""
    episodes: list[dict[str, Any]] = []
    current: list[dict[str, Any]] | None = None
    for s in samples:
        if s["praise"] > 0:
            current = current if current is not None else []
            current.append(s)
        elif current is not None:
            episodes.append(_episode(current))
            current = None
    if current is not None:
        episodes.append(_episode(current))
    return episodes


def _episode(frames: list[dict[str, Any]]) -> dict[str, Any]:
    full = [s["t"] for s in frames if s["praise"] >= 0.999]
    return {
        "full_s": (full[-1] - full[0]) if full else 0.0,
        "strong": any(s["strong"] for s in frames),
        "fits": all(s["praise_fits"] and s["praise_clear"] for s in frames),
    }


def _pictures_at_once(s: dict[str, Any]) -> int:
    """How many pictures a frame shows: each screen's, and each picture layer of the card."""
    card = sum(1 for layer in s["layers"] if layer > 0.001) if s["card"] > 0.001 else 0
    return card + sum(1 for k in ("welcome", "done", "praise") if s[k] > 0.001)


def _paired_tablet(
    browser: Browser, url: str, client: httpx.Client, shows: str = "body.idle"
) -> Page:
    """A tablet paired with the server, once it shows ``shows`` (the last session's end, if
    the module's server played one)."""
    pairing = client.get("/api/auth/pairing").json()["tablet_url"]
    tablet = browser.new_context(viewport=TABLET).new_page()
    tablet.goto(f"{url}{urlsplit(pairing).path}?{urlsplit(pairing).query}")
    _wait_for(tablet, shows, 10)
    return tablet


def test_the_child_sees_whose_turn_it_is_the_praise_and_the_end(
    server: str, client: httpx.Client
) -> None:
    errors: list[str] = []
    with chromium() as browser:
        stranger = browser.new_context(viewport=TABLET).new_page()
        stranger.goto(f"{server}/tablet")
        box = stranger.locator("#unpaired").bounding_box()
        assert box is not None  # centred, with what to do
        assert abs(box["x"] + box["width"] / 2 - TABLET["width"] / 2) < 2
        assert abs(box["y"] + box["height"] / 2 - TABLET["height"] / 2) < 2
        # What to do, in the clinic's language: the pairing address on the Account page.
        where = {"fr": "« compte »", "en": "Account"}[stranger.get_attribute("html", "lang") or ""]
        assert where in stranger.locator("#unpaired").inner_text()
        _shot(stranger, "unpaired")

        tablet = _paired_tablet(browser, server, client)
        collect_errors(tablet, errors, csp=True)
        time.sleep(0.7)
        _shot(tablet, "idle")
        tablet.evaluate(SAMPLER)

        session = client.post(
            "/api/sessions", json={"child_name": "Maximilien", "rhyme_id": "trois-gestes"}
        ).json()
        assert client.post(f"/api/sessions/{session['session_id']}/start").status_code == 200
        _shot_once_shown(tablet, "body[data-phase=demonstrate].playing", 20, 0.7, "demonstrate")
        _shot_once_shown(tablet, "body[data-phase=respond].your-turn", 20, 0.7, "respond")
        assert tablet.locator("#your-turn-text").inner_text() == "À toi\u00a0!"
        _shot_once_shown(tablet, "body.praising", 60, 0.8, "praise")
        _shot_once_shown(tablet, "body.ended", 150, 1.0, "ended")
        samples: list[dict[str, Any]] = tablet.evaluate("window.__samples")
        done_text = tablet.locator("#done-text").inner_text()
    assert errors == []
    trials = client.get(f"/api/sessions/{session['session_id']}/trials").json()
    successes = [t for t in trials if t["outcome"] in ("independent_correct", "prompted_correct")]
    # "Bravo" only after most lines done right (server/game/session/ending.py); thanks otherwise.
    right = len({t["line_index"] for t in successes})
    praised = right * 2 >= len(trials)
    assert done_text == (
        "Bravo, c'est fini\u00a0!" if praised else "C'est fini, merci d'avoir joué\u00a0!"
    )

    # The response window has its own cue, shown then only.
    respond = [s for s in samples if s["phase"] == "respond" and "your-turn" in s["classes"]]
    assert respond and max(s["badge"] for s in respond) == 1.0
    assert all(s["badge"] == 0 for s in samples if s["phase"] == "demonstrate")

    # After every success, the praise is fully visible for 2.5 s or more, and its words fit.
    episodes = _praise_episodes(samples)
    if SCREENSHOT_DIR:  # the figures, for a person to read beside the screenshots
        measures = Path(SCREENSHOT_DIR) / "tablet-praise.json"
        measures.write_text(json.dumps({"trials": trials, "praise": episodes}, indent=1))
    assert len(episodes) == len(successes) >= 1, (episodes, trials)
    for episode in episodes:
        assert episode["full_s"] >= PRAISE_FULLY_VISIBLE_S, episodes
        assert episode["fits"], episodes
    independent = sum(t["outcome"] == "independent_correct" for t in successes)
    assert sum(e["strong"] for e in episodes) == independent

    # One picture at a time, whatever fades: never two screens or two pictures together.
    assert max(_pictures_at_once(s) for s in samples) == 1

    # The end: the reward screen, not the welcome sun.
    last = samples[-1]
    assert last["done"] == 1.0 and last["welcome"] == 0 and last["card"] == 0


def test_a_session_stopped_after_one_line_says_goodbye_without_a_bravo(
    server: str, client: httpx.Client
) -> None:
    """Issue 21, point 3: a session the therapist ends early is not praised as a success."""
    with chromium() as browser:
        tablet = _paired_tablet(browser, server, client, "body.idle, body.ended")
        session = client.post(
            "/api/sessions", json={"child_name": "Maximilien", "rhyme_id": "trois-gestes"}
        ).json()
        sid = session["session_id"]
        assert client.post(f"/api/sessions/{sid}/start").status_code == 200
        _wait_for(tablet, "body[data-phase=respond]", 30)
        assert client.post(f"/api/sessions/{sid}/stop").json()["ending"] == "stopped"
        _shot_once_shown(tablet, "body.ended", 10, 1.0, "stopped")
        assert tablet.locator("#done-text").inner_text() == "À bientôt\u00a0!"


def test_no_page_asks_another_site_for_anything_and_the_docs_work_offline(
    server: str, client: httpx.Client
) -> None:
    child = client.post("/api/children", json={"display_name": "Noé"}).json()
    session = client.post("/api/sessions", json={"child_name": "Noé", "rhyme_id": "hands-up"})
    own = urlsplit(server).netloc
    elsewhere: list[str] = []
    errors: list[str] = []
    with chromium() as browser:
        laptop = browser.new_context(viewport=LAPTOP)
        # Every request of every page, sockets included, blocked ones too.
        laptop.on(
            "request",
            lambda request: (
                None if urlsplit(request.url).netloc == own else elsewhere.append(request.url)
            ),
        )
        page = laptop.new_page()
        page.on("websocket", lambda ws: _same_host(ws.url, own, elsewhere))
        collect_errors(page, errors, csp=True)
        log_in(page, server, at="/login", wait_for_rhymes=False)
        for path in (
            "/dashboard",
            "/children",
            "/account",
            f"/reports/children/{child['id']}",
            f"/reports/sessions/{session.json()['session_id']}",
            f"/children/{child['id']}/personalise",
            "/tablet",
        ):
            page.goto(f"{server}{path}")
            page.wait_for_load_state("networkidle")

        # /docs lists the operations with no internet, and one can be tried.
        page.goto(f"{server}/docs")
        page.wait_for_selector(".opblock-summary", timeout=20_000)
        assert page.locator(".opblock").count() >= 30
        operation = page.locator("#operations-health-health_api_health_get")
        operation.locator(".opblock-summary").click()
        operation.locator(".try-out__btn").click()
        operation.locator(".execute").click()
        answer = operation.locator(".live-responses-table tbody .response-col_status")
        answer.first.wait_for(timeout=10_000)
        assert answer.first.inner_text().strip() == "200"
        page.evaluate("window.scrollTo(0, 0)")
        screenshot(page, "docs")
    assert elsewhere == []
    assert errors == []


def _same_host(url: str, own: str, elsewhere: list[str]) -> None:
    if urlsplit(url).netloc != own:
        elsewhere.append(url)


# The browser's speech synthesis, recorded (headless chromium has no voices to hear).
FAKE_SPEECH = """(() => {
  window.__speech = [];
  const fake = {
    speak: (u) => window.__speech.push("speak:" + u.text),
    cancel: () => window.__speech.push("cancel"),
  };
  Object.defineProperty(window, "speechSynthesis", { get: () => fake });
})()"""


def test_the_simulated_voice_falls_silent_on_a_cut_and_when_the_server_is_gone(
    server: str, client: httpx.Client
) -> None:
    """In simulated mode the page is the robot's voice: a stop_audio cuts its speech as the
    robot's own does, and a page that lost its server stops talking (nobody could cut it)."""
    pairing = client.get("/api/auth/pairing").json()["tablet_url"]
    with chromium() as browser:
        context = browser.new_context(viewport=TABLET)
        context.add_init_script(FAKE_SPEECH)
        tablet = context.new_page()
        errors: list[str] = []
        collect_errors(tablet, errors)
        tablet.goto(f"{server}{urlsplit(pairing).path}?{urlsplit(pairing).query}")
        wait_until(tablet, "() => window.comptineTablet && window.comptineTablet.ws")
        say = {"action": "speak", "speak": True, "text": "Mains en l'air", "language": "fr"}
        tablet.evaluate("(e) => window.ComptineVoice.handle(e, false)", say)
        tablet.evaluate("() => window.ComptineVoice.handle({ action: 'stop_audio' }, false)")
        assert tablet.evaluate("window.__speech") == ["speak:Mains en l'air", "cancel"]
        tablet.evaluate("(e) => window.ComptineVoice.handle(e, false)", say)
        tablet.evaluate("() => window.comptineTablet.ws.close()")  # the server's socket gone
        wait_until(tablet, "() => window.__speech.length === 4")
        assert tablet.evaluate("window.__speech")[2:] == ["speak:Mains en l'air", "cancel"]
        context.close()
    assert errors == []
