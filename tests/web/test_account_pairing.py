"""The account page's pairing (issue 21 point 8): the QR code loads and holds the address, the
Copy button copies it (or selects it where the clipboard is refused), a server listening on
127.0.0.1 says a tablet cannot reach it; and the password page keeps what was typed when
the new passwords do not match.

A real server (on 127.0.0.1, as ``serve`` starts it) and Debian's chromium at 1366x768.
"""

from __future__ import annotations

import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING

import pytest

from tests.web.browser import LAPTOP, NEEDS_CHROMIUM, laptop_in, screenshot, serve, wait_until

if TYPE_CHECKING:
    from playwright.sync_api import Browser, Page

pytestmark = NEEDS_CHROMIUM

# A page on plain HTTP (a LAN address) has no navigator.clipboard.
NO_CLIPBOARD = "Object.defineProperty(navigator, 'clipboard', { value: undefined })"


@pytest.fixture(scope="module")
def server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[str]:
    """One server for the module, on 127.0.0.1 only (the default)."""
    with serve(tmp_path_factory.mktemp("pairing")) as url:
        yield url


@contextmanager
def _opened(
    browser: Browser,
    server: str,
    path: str,
    *,
    clipboard: bool = False,
    before: str | None = None,
) -> Iterator[tuple[Page, list[str]]]:
    """The page at ``path`` opened on the laptop, logged in (see ``laptop_in``), and the
    errors it collects; with ``clipboard``, allowed to write and read it; ``before``, a
    script run in the page before the page's own. Its context is closed when the block ends."""
    permissions = ("clipboard-read", "clipboard-write") if clipboard else ()
    page, errors = laptop_in(
        browser, server, wait_for_rhymes=False, csp=True, permissions=permissions
    )
    if before is not None:
        page.add_init_script(before)
    page.goto(f"{server}{path}")
    yield page, errors
    page.context.close()


def _decoded_qr(page: Page, tmp: Path) -> str:
    """What the page's QR image says, read from its pixels as a camera would."""
    import cv2

    shot = tmp / "qr.png"
    page.locator("#pairing-qr").screenshot(path=str(shot))
    image = cv2.imread(str(shot))
    assert image is not None
    # OpenCV's detector misses some codes at their on-screen size (which ones depends on the
    # random token): a phone's camera sees them bigger, so read them bigger too, with a quiet
    # zone around, as a camera would.
    for scale in (1, 3):
        big = cv2.resize(image, None, fx=scale, fy=scale, interpolation=cv2.INTER_NEAREST)
        big = cv2.copyMakeBorder(big, 40, 40, 40, 40, cv2.BORDER_CONSTANT, value=(255, 255, 255))
        decoded, _, _ = cv2.QRCodeDetector().detectAndDecode(big)
        if decoded:
            return str(decoded)
    return ""


def test_the_qr_code_and_the_copy_button_give_the_pairing_address(
    browser: Browser, server: str, tmp_path: Path
) -> None:
    with _opened(browser, server, "/account", clipboard=True) as (page, errors):
        page.wait_for_load_state("networkidle")
        url = page.locator("#tablet-url").inner_text()
        assert "/tablet?pair=" in url
        assert page.locator("#tablet-url").get_attribute("href") == url
        assert page.evaluate("document.getElementById('pairing-qr').naturalWidth") > 100
        assert "pairing address" in (page.locator("#pairing-qr").get_attribute("alt") or "")
        assert _decoded_qr(page, tmp_path) == url
        screenshot(page, "account-pairing-loopback")
        page.click("#copy-pairing")
        page.wait_for_selector("#copy-status:text-is('Copied')")
        assert page.evaluate("navigator.clipboard.readText()") == url
        # A new pairing: the code and the link follow at once.
        page.once("dialog", lambda dialog: dialog.accept())
        page.click("#rotate-pairing")
        # Functions, not expressions: Playwright evaluates an expression with eval, which the
        # page's Content-Security-Policy refuses.
        wait_until(
            page, "(old) => document.getElementById('tablet-url').textContent !== old", arg=url
        )
        new = page.locator("#tablet-url").inner_text()
        wait_until(
            page,
            "() => { const img = document.getElementById('pairing-qr'); "
            "return img.complete && img.naturalWidth > 0; }",
        )
        # The new image may be decoded before it is painted: read it again for a few seconds.
        deadline = time.monotonic() + 10
        while (decoded := _decoded_qr(page, tmp_path)) != new and time.monotonic() < deadline:
            time.sleep(0.2)
        assert decoded == new != url
    assert errors == []


def test_without_the_clipboard_the_address_is_selected(browser: Browser, server: str) -> None:
    """Plain HTTP on the LAN has no navigator.clipboard: the address is selected instead."""
    with _opened(browser, server, "/account", before=NO_CLIPBOARD) as (page, errors):
        page.click("#copy-pairing")
        status = page.locator("#copy-status")
        wait_until(page, "() => document.getElementById('copy-status').textContent !== ''")
        assert status.inner_text() in (
            "Copied",
            "The address is selected: press Ctrl+C to copy it.",
        )
        selected = page.evaluate("window.getSelection().toString()")
        assert selected == page.locator("#tablet-url").inner_text()
        screenshot(page, "account-copy-fallback")
    assert errors == []


def test_a_server_on_loopback_warns_that_a_tablet_cannot_reach_it(
    browser: Browser, server: str
) -> None:
    with _opened(browser, server, "/account") as (page, errors):
        warning = page.locator("#pairing-warning")
        assert warning.is_visible()
        text = warning.inner_text()
        assert "A tablet cannot open this address." in text
        assert "127.0.0.1 only" in text and "--host 0.0.0.0" in text and "TLS" in text
        box = warning.bounding_box()
        assert box is not None and box["y"] + box["height"] <= LAPTOP["height"]
    assert errors == []


def test_mismatched_new_passwords_keep_the_fields_and_say_which(
    browser: Browser, server: str
) -> None:
    with _opened(browser, server, "/account/password") as (page, errors):
        typed = {
            "current_password": "not the current one",
            "new_password": "one new password",
            "repeat_password": "another new password",
        }
        for name, value in typed.items():
            page.fill(f"input[name={name}]", value)
        page.click("button[type=submit]")
        error = page.locator("#password-error")
        error.wait_for(state="visible")
        assert "“New password” and “New password again” do not match" in error.inner_text()
        for name, value in typed.items():
            assert page.input_value(f"input[name={name}]") == value, name
        invalid = page.locator("[aria-invalid=true]")
        assert sorted(invalid.evaluate_all("els => els.map(e => e.name)")) == [
            "new_password",
            "repeat_password",
        ]
        screenshot(page, "password-mismatch")
        # Matching, but the current password is wrong: the server refuses, the fields stay.
        page.fill("input[name=repeat_password]", typed["new_password"])
        page.click("button[type=submit]")
        page.wait_for_selector("#password-error:text-is('The current password is wrong.')")
        assert page.input_value("input[name=new_password]") == typed["new_password"]
        assert page.input_value("input[name=current_password]") == typed["current_password"]
        assert invalid.evaluate_all("els => els.map(e => e.name)") == ["current_password"]
        assert page.url.endswith("/account/password")
    assert errors == []
