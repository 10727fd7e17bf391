"""Every dashboard command shows at once that it was taken, then when it took effect (or why
it was refused), and no command is sent twice while one is pending; the session panel and
the command bar show the timer, the running score and the next line.

The server is conftest.py's paced_server (the simulated robot takes its real time to
demonstrate); the page is the laptop's 1366x768 in Debian's chromium (see browser.py).
"""

from __future__ import annotations

import re
import time
from pathlib import Path
from typing import TYPE_CHECKING, Any

from tests.web.browser import (
    LAPTOP,
    NEEDS_CHROMIUM,
    SCREENSHOT_DIR,
    browser_page,
    log_in,
    logged_in,
    press,
    screenshot,
    start_from_form,
    stop_session,
)

if TYPE_CHECKING:
    from playwright.sync_api import Page

pytestmark = NEEDS_CHROMIUM

# Every text the command feedback shows, with the buttons' state at that moment (a
# MutationObserver: a pending state may last only a few milliseconds).
WATCH_FEEDBACK = """(() => {
  window.feedbackSeen = [];
  const status = document.getElementById("command-status");
  new MutationObserver(() => {
    window.feedbackSeen.push({
      text: status.textContent,
      kind: status.dataset.kind || "",
      pauseDisabled: document.getElementById("btn-pause").disabled,
      repeatDisabled: document.querySelector('[data-action="repeat"]').disabled,
      estopDisabled: document.getElementById("btn-estop").disabled,
    });
  }).observe(status, { childList: true, characterData: true, subtree: true, attributes: true });
})()"""


def _seen(page: Page) -> list[dict[str, Any]]:
    seen: list[dict[str, Any]] = page.evaluate("window.feedbackSeen")
    return seen


def _wait_text(page: Page, selector: str, pattern: str, timeout_s: float = 20.0) -> str:
    """Poll (the page's CSP forbids wait_for_function) until ``selector`` matches."""
    end = time.monotonic() + timeout_s
    text = ""
    while time.monotonic() < end:
        text = page.locator(selector).inner_text()
        if re.search(pattern, text):
            return text
        time.sleep(0.1)
    raise AssertionError(f"{selector} never matched {pattern!r}: {text!r}")


def _texts_after(page: Page, start: int) -> list[str]:
    return [s["text"] for s in _seen(page)[start:] if s["text"]]


def test_commands_show_pending_then_their_effect_and_never_go_twice(paced_server: str) -> None:
    posts: list[str] = []
    with browser_page(LAPTOP) as (page, errors):
        page.on(
            "request",
            lambda r: posts.append(r.url.rsplit("/", 1)[1]) if r.method == "POST" else None,
        )
        log_in(page, paced_server)
        page.evaluate(WATCH_FEEDBACK)
        # The ladder is numbered from 0, by the names therapists use.
        rungs = page.locator("#rungs li").all_inner_texts()
        assert rungs == ["0 independent", "1 verbal", "2 gestural", "3 model / physical"]

        start_from_form(page, "Léa")
        _wait_text(page, "#command-status", r"^Started")
        assert _texts_after(page, 0)[0] == "Starting…"

        # A refusal says why, at once, and leaves nothing pending.
        mark = len(_seen(page))
        press(page, "ArrowLeft")
        _wait_text(page, "#command-error", "cannot go back: this is the first line")
        assert _texts_after(page, mark) == ["Going back a line…"]
        assert not page.locator("#btn-pause").is_disabled()

        # At a glance: the timer runs, nothing is scored yet, the next line is named.
        _wait_text(page, "#session-timer", r"^0:0[1-9] played$")
        assert page.locator("#session-score").inner_text() == "no trial scored yet"
        # The rhyme's words, and the pose's name in the interface's language.
        assert page.locator("#next-line").inner_text() == "Sur la tête (Hands on head)"
        assert "next: Sur la tête" in page.locator("#bar-glance").inner_text()
        page.wait_for_selector("#phase:text-is('waiting for the child')", timeout=60_000)

        # Pause: "Pausing…" at once (the buttons wait, the e-stop never does), then
        # "Paused" once the state says so. Space twice sends one pause, no resume.
        mark, sent = len(_seen(page)), len(posts)
        press(page, "Space")
        press(page, "Space")
        _wait_text(page, "#command-status", r"^Paused$")
        seen = _seen(page)[mark:]
        assert [s["text"] for s in seen if s["text"]] == ["Pausing…", "Paused"]
        pending = next(s for s in seen if s["text"] == "Pausing…")
        assert pending["kind"] == "pending"
        assert pending["pauseDisabled"] and pending["repeatDisabled"]
        assert not pending["estopDisabled"]
        assert posts[sent:] == ["pause"]
        assert page.locator("#session-status").inner_text() == "paused"
        assert not page.locator("#btn-pause").is_disabled()
        _wait_text(page, "#session-timer", r"played, 0:0[1-9] paused$")
        screenshot(page, "dashboard-feedback-paused")

        mark = len(_seen(page))
        press(page, "Space")
        _wait_text(page, "#command-status", r"^Playing again: line 1$")
        assert _texts_after(page, mark) == ["Resuming…", "Playing again: line 1"]
        # At once the button offers Pause again, and Space pauses: the robot is still
        # settling from the pause (the phase says so for seconds), the session runs.
        assert page.locator("#btn-pause").inner_text().startswith("Pause")
        assert page.locator("#phase").inner_text() != "paused"
        page.wait_for_timeout(450)  # past the double-press guard (400 ms), well inside 3 s
        mark = len(_seen(page))
        press(page, "Space")
        _wait_text(page, "#command-status", r"^Paused$")
        assert _texts_after(page, mark) == ["Pausing…", "Paused"]
        assert page.locator("#command-error").inner_text() == ""
        page.wait_for_timeout(450)
        press(page, "Space")
        _wait_text(page, "#command-status", r"^Playing again: line 1$")

        # Repeat during the demonstration: the line's demonstration visibly starts again.
        press(page, "s")
        _wait_text(page, "#command-status", r"^Skipped line 1$")
        _wait_text(page, "#session-score", r"^no trial scored yet, 1 skipped$")
        # The trial table names the level as the ladder does.
        headers = page.locator("#trial-log th").all_inner_texts()
        row = page.locator("#trials tr").first.locator("td").all_inner_texts()
        assert row[headers.index("Prompt level")] == "0 independent"
        page.wait_for_selector("#phase:text-is('robot demonstrates')", timeout=30_000)
        assert page.locator("#line-counter").inner_text() == "Line 2 of 8"
        mark = len(_seen(page))
        press(page, "r")
        _wait_text(page, "#command-status", r"starts again")
        assert _texts_after(page, mark) == [
            "Repeating line 2…",
            "Line 2 starts again: the robot demonstrates it again",
        ]
        assert page.locator("#phase").inner_text() == "robot demonstrates"
        assert page.locator("#rungs li.current").inner_text() == "0 independent"
        screenshot(page, "dashboard-feedback-repeat")

        # The emergency stop and its release say when they took effect.
        mark = len(_seen(page))
        press(page, "Escape")
        _wait_text(page, "#command-status", r"^Robot stopped")
        assert _texts_after(page, mark)[0] == "Stopping the robot…"
        page.click("#release-stop")
        page.click("#confirm-release")
        _wait_text(page, "#command-status", r"^Stop released")
        mark = len(_seen(page))
        stop_session(page)
        _wait_text(page, "#command-status", r"^Session stopped$")
        assert _texts_after(page, mark) == ["Stopping the session…", "Session stopped"]
        assert page.locator("#session-status").inner_text() == "ended"
    assert errors == []


def test_the_speech_bubble_wraps_inside_the_robot_drawing(paced_server: str) -> None:
    long = "Bonjour Alexandra-Marie ! On chante Mains en l'air ensemble ? Regarde-moi bien. " * 3
    with logged_in(paced_server, wait_for_rhymes=False) as (page, _):
        result = page.evaluate(
            """(text) => {
              const canvas = document.getElementById("robot");
              const ctx = canvas.getContext("2d");
              ctx.font = "14px sans-serif";
              const max = canvas.width - 24;
              const lines = window.PepperFigure.wrapLines(ctx, text, max, 4);
              const widest = Math.max(...lines.map((l) => ctx.measureText(l).width));
              const figure = window.comptineDashboard.ui.figure;
              figure.say(text);
              figure.draw();
              // Nothing of the bubble's frame is cut: its left and right edges are drawn.
              const row = ctx.getImageData(0, 20, canvas.width, 1).data;
              const dark = [];
              for (let x = 0; x < canvas.width; x++) if (row[x * 4 + 3] > 128 && row[x * 4] < 120) dark.push(x);
              return { lines, widest, max, width: canvas.width,
                       left: Math.min(...dark), right: Math.max(...dark) };
            }""",
            long,
        )
        assert len(result["lines"]) == 4 and result["lines"][-1].endswith("...")
        assert result["widest"] <= result["max"]
        assert result["left"] >= 4 and result["right"] <= result["width"] - 5
        if SCREENSHOT_DIR:
            page.locator("#robot").screenshot(
                path=str(Path(SCREENSHOT_DIR) / "dashboard-bubble.png")
            )
