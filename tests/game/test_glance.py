"""What the dashboard shows at a glance comes with each state: the session's timer (time
played, paused time apart) and the next line. Virtual time, real rhyme, simulated robot."""

from __future__ import annotations

from typing import Any

import pytest

from server.game.session.timer import SessionTimer
from tests.game.harness import Harness, never, play


async def _timer_after(h: Harness, seconds: float) -> dict[str, Any]:
    """The session's timer once ``seconds`` (virtual) have passed from now."""
    since = h.loop.time()
    await h.wait_for(lambda: h.loop.time() > since + seconds)
    timer: dict[str, Any] = h.session.snapshot().payload()["timer"]
    return timer


def _assert_timer(
    timer: dict[str, Any], counting: str, *, played_s: float, paused_s: float
) -> None:
    """The timer counts ``counting`` and has counted about ``played_s`` played (to a second)
    and ``paused_s`` paused (to half a second)."""
    assert timer["counting"] == counting
    assert timer["played_s"] == pytest.approx(played_s, abs=1.0)
    assert timer["paused_s"] == pytest.approx(paused_s, abs=0.5)


def test_paused_time_is_counted_apart_from_time_played() -> None:
    async def scenario(h: Harness) -> None:
        assert h.session.snapshot().payload()["timer"] == {
            "played_s": 0.0,
            "paused_s": 0.0,
            "counting": None,
        }, "a session not started counts nothing"
        await h.session.start()
        await _timer_after(h, 30.0)
        await h.session.pause()
        _assert_timer(await _timer_after(h, 40.0), "paused", played_s=30.0, paused_s=40.0)
        await h.session.resume()
        _assert_timer(await _timer_after(h, 10.0), "played", played_s=40.0, paused_s=40.0)
        await h.session.stop()
        ended = h.session.snapshot().payload()["timer"]
        assert await _timer_after(h, 20.0) == ended, "an ended session's clock stands still"
        assert ended["counting"] is None

    play(scenario, never)


def test_each_state_names_the_next_line_and_the_last_has_none() -> None:
    async def scenario(h: Harness) -> None:
        first = h.session.snapshot().payload()
        assert first["line"]["pose_id"] == "hands_up"
        assert first["next_line"]["words"] == h.session.rhyme.lines[1].words
        assert first["next_line"]["label"] == "Sur la tête"
        await h.session.start()
        for _ in range(7):
            await h.session.skip_line()
        last = h.session.snapshot().payload()
        assert last["line_index"] == 7 and last["line"]["pose_id"] == "finger_on_lips"
        assert last["next_line"] is None
        await h.session.stop()

    play(scenario, never)


def test_the_timer_gives_the_time_between_notes_to_the_status_noted_first() -> None:
    timer = SessionTimer()
    timer.note("ready", 0.0)
    timer.note("running", 5.0)
    timer.note("paused", 65.0)
    assert timer.payload(80.0) == {"played_s": 60.0, "paused_s": 15.0, "counting": "paused"}
    timer.note("running", 100.0)
    timer.note("ended", 130.0)
    assert timer.payload(500.0) == {"played_s": 90.0, "paused_s": 35.0, "counting": None}
