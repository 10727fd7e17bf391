"""Every page the app serves passes axe-core with no moderate, serious or critical violation
(issues 21 and 28).

axe-core (the copy bundled by axe-playwright-python) runs inside each page, in Debian's
chromium, on one real server with the simulated robot speaking instantly: the login page
(and its refusal), the dashboard before, during and after a session and under the
emergency stop (its banner, the question before the release), the children page, a
child's personalise page, the account and password pages (and a refused change), a
child's report and a session's report (of a short session played, then stopped), the API
docs (our page around Swagger UI; see test_the_api_docs), and the child's tablet at
1280x800, paired (idle, in a line's response window, at the end) and unpaired.

A failure lists each violation: its rule, impact, the elements it found, and axe's help.
With COMPTINE_SCREENSHOT_DIR set, each checked page is saved as ``a11y-<page>.png``.
Minor findings are printed (``pytest -s``) but do not fail the test; moderate ones do since
issue 28 (the tablet's meta viewport, which forbade zooming, was one).
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable, Iterator
from importlib.resources import files
from typing import TYPE_CHECKING, Any
from urllib.parse import urlsplit

import httpx
import pytest

from tests.web.browser import (
    LAPTOP,
    NEEDS_CHROMIUM,
    QUICK,
    TABLET,
    admin_client,
    collect_errors,
    laptop_in,
    screenshot,
    serve,
    start_from_form,
    stop_session,
    wait_until,
)

if TYPE_CHECKING:
    from playwright.sync_api import Browser, Page

pytestmark = NEEDS_CHROMIUM

# Read from the package's data rather than through its Axe class: the package ships no type
# information (mypy --strict would refuse the import), and passing the context and options
# as JSON arguments is exact where its class pastes Python reprs into the script.
AXE_SCRIPT = (files("axe_playwright_python") / "axe.min.js").read_text(encoding="utf-8")
FAILING = ("moderate", "serious", "critical")
# WCAG 2.0/2.1/2.2 A and AA plus axe's best practices (landmarks, one main, headings...).
AXE_OPTIONS = {
    "runOnly": {
        "type": "tag",
        "values": ["wcag2a", "wcag2aa", "wcag21a", "wcag21aa", "wcag22aa", "best-practice"],
    },
    "resultTypes": ["violations"],
}


@pytest.fixture(scope="module")
def server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[str]:
    """One server for the module; the robot speaks instantly so a session plays in seconds."""
    with serve(tmp_path_factory.mktemp("a11y"), **QUICK, COMPTINE_RESPONSE_WINDOW_S="1") as url:
        yield url


@pytest.fixture(scope="module")
def client(server: str) -> Iterator[httpx.Client]:
    """The admin's client (see ``admin_client``)."""
    with admin_client(server) as client:
        yield client


@pytest.fixture(scope="module")
def played(client: httpx.Client) -> dict[str, Any]:
    """A child with a stored session: a line played (a trial to report on), then stopped."""
    child = client.post("/api/children", json={"display_name": "Léa"}).json()
    body = {"child_id": child["id"], "rhyme_id": "mains-en-lair"}
    session = client.post("/api/sessions", json=body).json()
    sid = session["session_id"]
    assert client.post(f"/api/sessions/{sid}/start").status_code == 200
    _wait_until(lambda: len(client.get(f"/api/sessions/{sid}/trials").json()) >= 1, 60)
    assert client.post(f"/api/sessions/{sid}/stop").status_code == 200
    _wait_until(lambda: client.get(f"/api/sessions/{sid}").json()["status"] == "ended", 30)
    return {"child_id": child["id"], "session_id": sid}


@pytest.fixture
def laptop(browser: Browser, server: str) -> Iterator[tuple[Page, list[str]]]:
    """The therapist's laptop, logged in, on the dashboard; its script errors."""
    page, errors = laptop_in(browser, server)
    yield page, errors
    page.context.close()


def _wait_until(check: Callable[[], bool], timeout_s: float) -> None:
    """Poll ``check`` until it holds; fail after ``timeout_s``."""
    end = time.monotonic() + timeout_s
    while not check():
        assert time.monotonic() < end, "timed out"
        time.sleep(0.2)


def _axe(
    page: Page,
    name: str,
    failing: list[str],
    *,
    include: str = "html",
    exclude: tuple[str, ...] = (),
) -> None:
    """Run axe-core on ``include`` of ``page`` but ``exclude`` and save its screenshot; add
    each serious or critical violation to ``failing`` (the test asserts on it once it has
    seen all its pages, so one failure lists them all) and print every finding."""
    screenshot(page, f"a11y-{name}", full_page=True)
    page.evaluate(AXE_SCRIPT)
    context = {"include": [[include]], "exclude": [[s] for s in exclude]}
    results = page.evaluate(
        "([context, options]) => axe.run(context, options)", [context, AXE_OPTIONS]
    )
    violations: list[dict[str, Any]] = results["violations"]
    counts = {f"{v['id']} ({v['impact']})": len(v["nodes"]) for v in violations}
    print(f"\naxe on {name}: {json.dumps(counts)}")
    print("\n".join(_describe(v) for v in violations))
    failing.extend(f"{name}: {_describe(v)}" for v in violations if v["impact"] in FAILING)


def _axe_loaded(page: Page, url: str, name: str, failing: list[str]) -> None:
    """Open ``url`` in ``page``, wait until it has loaded all it asks for, and run ``_axe``
    on all of it as ``name``."""
    page.goto(url)
    page.wait_for_load_state("networkidle")
    _axe(page, name, failing)


def _describe(violation: dict[str, Any]) -> str:
    """One violation in a few lines: rule, impact, count, help, each element's selector."""
    nodes = violation["nodes"]
    head = f"- {violation['id']} ({violation['impact']}, {len(nodes)}): {violation['help']}"
    targets = [f"    {' '.join(map(str, n['target']))}: {n['failureSummary']!r}" for n in nodes]
    return "\n".join([head, *targets[:8], *(["    ..."] if len(targets) > 8 else [])])


# ----- the pages -------------------------------------------------------------------------
def test_the_login_page_and_its_refusal(browser: Browser, server: str) -> None:
    failing: list[str] = []
    context = browser.new_context(viewport=LAPTOP)
    page = context.new_page()
    page.goto(f"{server}/login")
    _axe(page, "login", failing)
    page.fill("input[name=username]", "admin")
    page.fill("input[name=password]", "not the password")
    page.click("button[type=submit]")
    page.wait_for_selector(".error:visible")
    _axe(page, "login-refused", failing)
    context.close()
    assert not failing, _report(failing)


def test_the_dashboard_before_during_and_after_a_session(
    laptop: tuple[Page, list[str]],
) -> None:
    failing: list[str] = []
    page, errors = laptop
    page.wait_for_selector("#pill-socket.ok", state="attached", timeout=10_000)
    _axe(page, "dashboard-idle", failing)
    start_from_form(page, "Noé")
    page.wait_for_selector("#session-status:text-is('running')", timeout=20_000)
    page.wait_for_selector("#trials tr", state="attached", timeout=30_000)
    page.click('#commands [data-action="override-menu"]')
    page.wait_for_selector("#override:visible")
    _axe(page, "dashboard-running", failing)
    stop_session(page)
    page.wait_for_selector("#report-link:visible", timeout=15_000)
    _axe(page, "dashboard-ended", failing)
    # The emergency stop's banner, then the question before its release.
    page.click("#btn-estop")
    page.wait_for_selector("#stop-banner:visible", timeout=10_000)
    _axe(page, "dashboard-emergency-stop", failing)
    page.click("#release-stop")
    page.wait_for_selector("#release-dialog[open]")
    _axe(page, "dashboard-release-question", failing)
    page.click("#confirm-release")
    page.wait_for_selector("#stop-banner", state="hidden", timeout=10_000)
    assert not failing, _report(failing)
    assert errors == []


def test_the_children_and_personalise_pages(
    laptop: tuple[Page, list[str]], server: str, played: dict[str, Any]
) -> None:
    failing: list[str] = []
    page, errors = laptop
    page.goto(f"{server}/children")
    page.wait_for_selector("#children tr", timeout=10_000)
    _axe(page, "children", failing)
    _axe_loaded(page, f"{server}/children/{played['child_id']}/personalise", "personalise", failing)
    assert not failing, _report(failing)
    assert errors == []


def test_the_account_and_password_pages(laptop: tuple[Page, list[str]], server: str) -> None:
    failing: list[str] = []
    page, errors = laptop
    _axe_loaded(page, f"{server}/account", "account", failing)
    page.goto(f"{server}/account/password")
    _axe(page, "password", failing)
    page.fill("input[name=current_password]", "wrong")
    page.fill("input[name=new_password]", "one new password")
    page.fill("input[name=repeat_password]", "another new password")
    page.click("button[type=submit]")
    page.wait_for_selector(".error:visible")
    _axe(page, "password-refused", failing)
    assert not failing, _report(failing)
    assert errors == []


def test_a_childs_report_and_a_sessions_report(
    laptop: tuple[Page, list[str]], server: str, played: dict[str, Any]
) -> None:
    failing: list[str] = []
    page, errors = laptop
    _axe_loaded(page, f"{server}/reports/children/{played['child_id']}", "report-child", failing)
    _axe_loaded(
        page, f"{server}/reports/sessions/{played['session_id']}", "report-session", failing
    )
    assert not failing, _report(failing)
    assert errors == []


def test_the_api_docs(laptop: tuple[Page, list[str]], server: str) -> None:
    failing: list[str] = []
    page, errors = laptop
    page.goto(f"{server}/docs")
    page.wait_for_selector(".opblock-summary", timeout=20_000)
    # Our part of the page (its language, title, the main landmark around Swagger UI) must
    # pass. Swagger UI's own markup is left out of the verdict: what axe finds there is
    # Swagger UI's, rendered by its bundle (links inside the operations' buttons, its
    # colours, small targets), known upstream and still open (swagger-api/swagger-ui#9570,
    # #10704, #7350); overriding it here would be patching a vendored UI on each upgrade.
    # It is still checked and printed, so a reader sees what is there.
    _axe(page, "docs", failing, exclude=("#swagger-ui",))
    _axe(page, "docs-swagger-ui", [], include="#swagger-ui")
    assert not failing, _report(failing)
    assert errors == []


def test_the_tablet_paired_idle_and_during_a_line_and_unpaired(
    browser: Browser, client: httpx.Client
) -> None:
    failing: list[str] = []
    pairing = urlsplit(client.get("/api/auth/pairing").json()["tablet_url"])
    context = browser.new_context(viewport=TABLET)
    tablet = context.new_page()
    errors: list[str] = []
    collect_errors(tablet, errors)
    tablet.goto(f"{client.base_url}{pairing.path}?{pairing.query}")
    # Idle, or the end screen of the earlier tests' last session (it has ended).
    tablet.wait_for_selector("body.idle, body.ended", state="attached", timeout=10_000)
    tablet.wait_for_timeout(700)  # the screen's fade-in
    _axe(tablet, "tablet-idle", failing)
    # A long response window: the "your turn" badge (white on green) stays up to be checked.
    body = {"child_name": "Noé", "rhyme_id": "mains-en-lair", "response_window_s": 20}
    sid = client.post("/api/sessions", json=body).json()["session_id"]
    assert client.post(f"/api/sessions/{sid}/start").status_code == 200
    wait_until(
        tablet,
        "() => getComputedStyle(document.getElementById('your-turn')).opacity === '1'",
    )
    _axe(tablet, "tablet-line", failing)
    assert client.post(f"/api/sessions/{sid}/stop").status_code == 200
    wait_until(tablet, "() => getComputedStyle(document.getElementById('done')).opacity === '1'")
    _axe(tablet, "tablet-ended", failing)
    context.close()
    stranger = browser.new_context(viewport=TABLET)
    page = stranger.new_page()
    page.goto(f"{client.base_url}/tablet")
    page.wait_for_selector("#unpaired")
    _axe(page, "tablet-unpaired", failing)
    stranger.close()
    assert not failing, _report(failing)
    assert errors == []


def _report(failing: list[str]) -> str:
    """The assertion's message: how many, then each with its page."""
    return f"{len(failing)} serious or critical violation(s):\n" + "\n".join(failing)
