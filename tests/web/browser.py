"""What the browser tests share: Debian's chromium, a page in it that collects the page's
errors, a real server to point it at (and the admin's HTTP client on it), the therapist's
laptop logged in, and the therapist's steps on the dashboard.

Playwright's own browser download is never used: chromium comes from apt (see .ci/run).
Playwright is imported only when a browser starts, so collecting the tests needs no browser.
"""

from __future__ import annotations

import os
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING, TypedDict

import httpx
import pytest

from tests.server_process import Server

if TYPE_CHECKING:
    from playwright.sync_api import Browser, Page, ViewportSize

CHROMIUM = Path("/usr/bin/chromium")
CHROMIUM_ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
]
# A browser test module's pytestmark: marked, and skipped where chromium is not installed.
NEEDS_CHROMIUM = [
    pytest.mark.browser,
    pytest.mark.skipif(
        not CHROMIUM.exists(),
        reason="needs Debian's chromium at /usr/bin/chromium (apt-get install -y chromium)",
    ),
]

# Where to save screenshots (for a person to look at), if set.
SCREENSHOT_DIR = os.environ.get("COMPTINE_SCREENSHOT_DIR")

# The therapist's laptop and the child's tablet.
LAPTOP: ViewportSize = {"width": 1366, "height": 768}
# A small laptop (issue 28, point 8): what every page must stay usable at.
SMALL_LAPTOP: ViewportSize = {"width": 1024, "height": 600}
TABLET: ViewportSize = {"width": 1280, "height": 800}

# The admin's password on the servers these tests start (see ``serve``).
PASSWORD = "a long password for the test"


class Quick(TypedDict):
    """``serve`` settings (typed, so they unpack into its keywords) for a session that plays
    in seconds: the simulated robot speaks instantly, a pose is held briefly, no pause
    between lines (the response window is the test's)."""

    COMPTINE_ROBOT__TIME_SCALE: str
    COMPTINE_HOLD_S: str
    COMPTINE_BETWEEN_LINES_S: str


class Paced(TypedDict):
    """``serve`` settings: the simulated robot at its real pace (the greeting and the goodbye
    last seconds, an Ask of the personalise page too), with 20 s response windows."""

    COMPTINE_ROBOT__TIME_SCALE: str
    COMPTINE_RESPONSE_WINDOW_S: str


QUICK: Quick = {
    "COMPTINE_ROBOT__TIME_SCALE": "0",
    "COMPTINE_HOLD_S": "0.2",
    "COMPTINE_BETWEEN_LINES_S": "0",
}
PACED: Paced = {"COMPTINE_ROBOT__TIME_SCALE": "1", "COMPTINE_RESPONSE_WINDOW_S": "20"}


@contextmanager
def chromium() -> Iterator[Browser]:
    """Debian's chromium, headless, closed when the block ends (whatever happened in it)."""
    from playwright.sync_api import sync_playwright

    with sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=str(CHROMIUM), args=CHROMIUM_ARGS)
        try:
            yield browser
        finally:
            browser.close()


@contextmanager
def browser_page(
    viewport: ViewportSize | None = None, *, csp: bool = False
) -> Iterator[tuple[Page, list[str]]]:
    """A page in a fresh chromium at ``viewport`` (Playwright's default if None), and the
    errors it collects (see ``collect_errors``); the browser is closed when the block ends.

    The errors are left for the test to assert on, after the block.
    """
    with chromium() as browser:
        page = browser.new_context(viewport=viewport).new_page()
        errors: list[str] = []
        collect_errors(page, errors, csp=csp)
        yield page, errors


def collect_errors(page: Page, errors: list[str], *, csp: bool = False) -> None:
    """Append to ``errors`` each uncaught script error of ``page`` and, with ``csp``, each
    script, style or socket its Content-Security-Policy refused, as "page's URL: error"."""
    page.on("pageerror", lambda exc: errors.append(f"{page.url}: {exc}"))
    if csp:
        page.on("console", lambda msg: csp_violation(msg.text, page.url, errors))


def csp_violation(text: str, page: str, errors: list[str]) -> None:
    """A page's script, style or socket the Content-Security-Policy refused is a failure."""
    if "Content Security Policy" in text:
        errors.append(f"{page}: {text}")


def screenshot(page: Page, name: str, *, full_page: bool = False) -> None:
    """Save ``page`` as ``name``.png in SCREENSHOT_DIR, when it is set."""
    if SCREENSHOT_DIR:
        page.screenshot(path=str(Path(SCREENSHOT_DIR) / f"{name}.png"), full_page=full_page)


def server_env(tmp_path: Path, **env: str) -> dict[str, str]:
    """The environment of a test server on a data folder in ``tmp_path`` (``tmp_path``/var),
    with the admin's PASSWORD and no demo session, and ``env``'s ``COMPTINE_*`` settings."""
    return {
        **os.environ,
        "COMPTINE_DATA_DIR": str(tmp_path / "var"),
        "COMPTINE_ADMIN_PASSWORD": PASSWORD,
        "COMPTINE_DEMO": "false",
        **env,
    }


@contextmanager
def server_process(tmp_path: Path, *, args: tuple[str, ...] = (), **env: str) -> Iterator[Server]:
    """A real server on a data folder in ``tmp_path`` (``tmp_path``/var), logging to
    ``tmp_path``/server.log, with the admin's PASSWORD and no demo session, started; stopped
    when the block ends. The process itself, for a test that kills or restarts it.

    Args:
        tmp_path: the test's folder.
        args: more ``comptine serve`` flags.
        env: more ``COMPTINE_*`` settings.
    """
    proc = Server(server_env(tmp_path, **env), tmp_path / "server.log", args=args)
    try:
        proc.start()
        yield proc
    finally:
        proc.stop()


@contextmanager
def serve(tmp_path: Path, *, args: tuple[str, ...] = (), **env: str) -> Iterator[str]:
    """A real server as ``server_process`` starts it; its URL, until the block ends."""
    with server_process(tmp_path, args=args, **env) as proc:
        yield proc.url


@contextmanager
def admin_client(url: str, *, timeout: float = 10) -> Iterator[httpx.Client]:
    """The admin's HTTP client on the server at ``url``, logged in, to set up children and
    sessions; its writes say they come from the server's own pages (Origin), as theirs do."""
    with httpx.Client(base_url=url, headers={"Origin": url}, timeout=timeout) as client:
        client.post("/login", data={"username": "admin", "password": PASSWORD, "next": "/"})
        assert client.get("/api/auth/me").status_code == 200
        yield client


def log_in(page: Page, url: str, *, at: str = "/dashboard", wait_for_rhymes: bool = True) -> None:
    """Log in as the admin from the page ``at`` (which asks for the log-in) and land on the
    dashboard; by default, wait until it has loaded the rhymes a session can start with.
    """
    page.goto(f"{url}{at}")
    page.fill("input[name=username]", "admin")
    page.fill("input[name=password]", PASSWORD)
    page.click("button[type=submit]")
    page.wait_for_url("**/dashboard")
    if wait_for_rhymes:
        page.wait_for_selector("#rhyme-select option[value='mains-en-lair']", state="attached")


def laptop_in(
    browser: Browser,
    url: str,
    *,
    wait_for_rhymes: bool = True,
    csp: bool = False,
    permissions: tuple[str, ...] = (),
) -> tuple[Page, list[str]]:
    """The therapist's laptop: a page at LAPTOP in a new context of ``browser`` (granted
    ``permissions`` on ``url``), logged in as the admin (see ``log_in``), and the errors it
    collects (see ``collect_errors``). The caller closes its context when done with it."""
    context = browser.new_context(viewport=LAPTOP)
    if permissions:
        context.grant_permissions(list(permissions), origin=url)
    page = context.new_page()
    errors: list[str] = []
    collect_errors(page, errors, csp=csp)
    log_in(page, url, wait_for_rhymes=wait_for_rhymes)
    return page, errors


@contextmanager
def logged_in(
    url: str, *, wait_for_rhymes: bool = True, csp: bool = False
) -> Iterator[tuple[Page, list[str]]]:
    """The therapist's laptop (see ``laptop_in``) in a fresh chromium, closed when the block
    ends."""
    with chromium() as browser:
        yield laptop_in(browser, url, wait_for_rhymes=wait_for_rhymes, csp=csp)


def start_from_form(page: Page, name: str) -> None:
    """Start a session of mains-en-lair for the child ``name`` from the dashboard's form."""
    page.fill("input[name=child_name]", name)
    page.select_option("#rhyme-select", "mains-en-lair")
    page.click("#start-session")


def stop_session(page: Page) -> None:
    """Click Stop session and confirm it in the dialog the dashboard asks."""
    page.click("#commands [data-action=stop]")
    page.click("#stop-session-end")


def wait_until(page: Page, script: str, *, arg: object = None, timeout_ms: float = 30_000) -> None:
    """Poll ``script`` (a JS function, given ``arg``) in ``page`` until it returns truthy.

    Not Playwright's wait_for_function: past its first try, that builds its predicate with
    eval inside the page, which the pages' Content-Security-Policy refuses (the first try
    passing hides it). ``page.evaluate`` runs from outside the page's policy.

    Raises:
        AssertionError: still falsy after ``timeout_ms``.
    """
    deadline = time.monotonic() + timeout_ms / 1000.0
    # JS truthiness, not Python's (an object crosses over as a dict, an empty one falsy).
    truthy = f"(arg) => Boolean(({script})(arg))"
    while not page.evaluate(truthy, arg):
        if time.monotonic() > deadline:
            raise AssertionError(f"not true within {timeout_ms / 1000:.0f} s: {script}")
        time.sleep(0.1)


def press(page: Page, key: str) -> None:
    """Press a dashboard shortcut key, with no field focused (a field would take the key)."""
    page.evaluate("document.activeElement && document.activeElement.blur()")
    page.keyboard.press(key)
