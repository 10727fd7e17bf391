"""Issue 10 on the engine's side: the emergency stop holds, pause and skip act at once, and a
robot fault never strands a session. Real engine and robot worker on virtual time; the
simulated robot is the backend (a dying one where the robot must fail mid-call)."""

from __future__ import annotations

import asyncio
from collections.abc import Callable
from typing import Any

import pytest

from server.devices.errors import RobotError
from server.events import Publish
from server.game.session.engine import InvalidAction
from server.robot.backends.sim.robot import SimulatedRobot
from tests.game.harness import Harness, imitate_after, never, play

MOVES = frozenset({"speak", "audio", "gesture", "rest"})  # what the robot does, on "robot"


def moves_since(h: Harness, mark: int) -> list[str]:
    """The robot's motions and sounds published after the ``mark``-th event."""
    return [p["action"] for t, p in h.events[mark:] if t == "robot" and p["action"] in MOVES]


def test_an_emergency_stop_while_paused_for_the_camera_holds_when_the_camera_returns() -> None:
    async def scenario(h: Harness) -> None:
        await h.start_until("respond", 0)
        await h.lose_camera()
        await h.real_wait(lambda: not h.worker.busy)  # the pause's rest is done
        await h.manager.emergency_stop()
        mark = len(h.events)
        h.manager.set_camera_connected(True)
        await asyncio.sleep(30)
        state = h.session.snapshot().payload()
        assert (state["status"], state["paused_reasons"]) == ("paused", ["emergency"])
        assert state["stop_latched"] is True and state["camera_connected"] is True
        assert moves_since(h, mark) == [], "nothing moves after the camera returned"

    play(scenario)


def test_a_robot_that_comes_back_while_the_stop_is_latched_resumes_nothing() -> None:
    async def scenario(h: Harness) -> None:
        await h.start_until("respond", 0)
        await h.manager.emergency_stop()
        mark = len(h.events)
        h.robot.set_reachable(False)
        await h.real_wait(lambda: not h.session.robot_connected)
        h.robot.set_reachable(True)
        await h.real_wait(lambda: h.session.robot_connected)
        await asyncio.sleep(30)
        assert h.session.snapshot().payload()["paused_reasons"] == ["emergency"]
        assert moves_since(h, mark) == [], "a reconnect while stopped moves nothing"
        await h.manager.release_stop()
        await asyncio.sleep(5)
        assert h.session.status == "paused", "a release never restarts anything by itself"
        assert moves_since(h, mark) == []

    play(scenario)


def test_repeat_then_emergency_stop_from_two_requests_makes_no_gesture_after_the_stop() -> None:
    async def scenario(h: Harness) -> None:
        await h.start_until("respond", 0)
        # Two requests at once (gather makes each a task, in this order).
        repeated, _ = await asyncio.gather(
            h.session.repeat_line(), h.manager.emergency_stop(), return_exceptions=True
        )
        # The stop latches the moment it is asked: a repeat the session takes after that is
        # refused (it came before the stop, or it finds the stop latched), one it took
        # before is cut.
        if repeated is not None:
            assert isinstance(repeated, InvalidAction)
            assert "latched" in str(repeated) or "before the emergency stop" in str(repeated)
        stopped_at = max(
            i for i, (t, p) in enumerate(h.events) if t == "robot" and p["action"] == "stop"
        )
        await asyncio.sleep(30)
        assert moves_since(h, stopped_at + 1) == []
        assert h.session.snapshot().payload()["paused_reasons"] == ["emergency"]

    play(scenario)


def test_an_emergency_stop_during_a_pause_is_not_followed_by_the_pauses_rest() -> None:
    async def scenario(h: Harness) -> None:
        await h.start_until("demonstrate", 0)
        await asyncio.gather(h.session.pause(), h.manager.emergency_stop())
        mark = len(h.events)
        await asyncio.sleep(10)
        assert moves_since(h, mark) == []

    play(scenario)


def test_six_skips_between_lines_advance_six_lines() -> None:
    async def scenario(h: Harness) -> None:
        await h.start_until("between", 0)  # the child did the first line
        start = h.session.line_index
        for _ in range(6):
            await h.session.skip_line()
            await asyncio.sleep(0.7)
        assert h.session.line_index == start + 6

    h = play(scenario, imitate_after(1.0), between_lines_s=2.0)
    lines = [r.line_index for r in h.records()]
    assert lines == sorted(set(lines)), "one trial per line"
    assert [r.outcome for r in h.records()][1:] == ["skipped"] * (len(lines) - 1)


def test_a_skip_during_the_outro_is_refused_with_a_reason() -> None:
    async def scenario(h: Harness) -> None:
        await h.session.start()
        for i in range(8):
            await h.until_phase("respond", i)
            await h.session.skip_line()  # after the last line: the outro begins at once
        assert h.session.snapshot().payload()["line"] is None
        for command in (h.session.skip_line, h.session.repeat_line):
            with pytest.raises(InvalidAction, match="every line is played"):
                await command()
        await h.wait_for(lambda: h.session.status == "ended")

    slow_outro = lambda publish: SimulatedRobot(publish, time_scale=0.2)  # noqa: E731
    h = play(scenario, never, make_robot=slow_outro)
    assert [r.line_index for r in h.records()] == list(range(8))


def test_pause_cuts_the_robot_and_changes_the_state_before_it_answers() -> None:
    async def scenario(h: Harness) -> None:
        await h.session.start()
        await h.until_phase("intro", since=0)
        await h.real_wait(lambda: h.worker.busy)  # the greeting is being said
        await h.session.pause()
        assert h.topics("state")[-1]["status"] == "paused", "the dashboard is told at once"
        await h.real_wait(lambda: any(p.get("cause") == "interrupt" for p in h.topics("robot")))
        mark = len(h.events)
        await asyncio.sleep(5)
        assert set(moves_since(h, mark)) <= {"rest"}

    slow = lambda publish: SimulatedRobot(publish, time_scale=1.0)  # noqa: E731
    play(scenario, make_robot=slow)


class DyingRobot(SimulatedRobot):
    """A simulated robot that drops off the network inside one call (``dies(name, args)``)."""

    def __init__(self, publish: Publish, dies: Callable[[str, tuple[Any, ...]], bool]) -> None:
        super().__init__(publish, time_scale=0.0)
        self._dies = dies
        self.died = False

    def _maybe_die(self, name: str, *args: Any) -> None:
        if not self.died and self._dies(name, args):
            self.died = True
            self.set_reachable(False)
            raise RobotError("connection lost")

    def speak(self, text: str, language: str) -> None:
        self._maybe_die("speak", text)
        super().speak(text, language)

    def perform_gesture(self, gesture: Any, speed: float) -> None:
        self._maybe_die("perform_gesture", gesture)
        super().perform_gesture(gesture, speed)

    def rest(self) -> None:
        self._maybe_die("rest")
        super().rest()


def nth(name: str, n: int) -> Callable[[str, tuple[Any, ...]], bool]:
    """Die on the ``n``-th call of ``name`` (from 1)."""
    seen = {"count": 0}

    def dies(called: str, args: tuple[Any, ...]) -> bool:
        del args
        if called != name:
            return False
        seen["count"] += 1
        return seen["count"] == n

    return dies


def praising(called: str, args: tuple[Any, ...]) -> bool:
    return called == "speak" and str(args[0]).startswith(("Bravo", "Super", "Excellent"))


# Each makes a fresh "dies" (their counts are their own). No rhyme ships audio: no kill
# point inside play_audio here.
KILL_POINTS: dict[str, Callable[[], Callable[[str, tuple[Any, ...]], bool]]] = {
    "the greeting": lambda: nth("speak", 1),
    "a line's words": lambda: nth("speak", 6),
    "a gesture": lambda: nth("perform_gesture", 3),
    "the rest after a gesture": lambda: nth("rest", 2),
    "praise": lambda: praising,
}


async def resumed_once_back(h: Harness) -> None:
    """The robot is back: the session waits for the therapist, who resumes it."""
    await h.real_wait(lambda: h.session.snapshot().payload()["paused_reasons"] == ["therapist"])
    assert h.session.status == "paused", "a robot coming back restarts nothing by itself"
    await h.session.resume()
    await h.real_wait(lambda: h.session.status == "running")


@pytest.mark.parametrize("back_after_s", [1.0, 30.0])
@pytest.mark.parametrize("point", sorted(KILL_POINTS))
def test_a_robot_lost_inside_a_call_pauses_and_the_session_completes(
    point: str, back_after_s: float
) -> None:
    robot: dict[str, DyingRobot] = {}

    def make(publish: Publish) -> SimulatedRobot:
        robot["it"] = DyingRobot(publish, KILL_POINTS[point]())
        return robot["it"]

    async def scenario(h: Harness) -> None:
        await h.session.start()
        await h.wait_for(lambda: robot["it"].died)
        await h.real_wait(lambda: "robot" in h.session.snapshot().payload()["paused_reasons"])
        assert h.session.status == "paused", "never a running session that plays nothing"
        await asyncio.sleep(back_after_s)
        robot["it"].set_reachable(True)
        await resumed_once_back(h)
        await h.wait_for(lambda: h.session.status == "ended")

    h = play(scenario, imitate_after(1.0), make_robot=make)
    records = h.records()
    assert [r.line_index for r in records] == list(range(8)), "every line recorded once"
    assert [r.index for r in records] == list(range(8))


@pytest.mark.parametrize("back_after_s", [1.0, 30.0])
def test_a_robot_lost_during_the_response_window_pauses_and_the_session_completes(
    back_after_s: float,
) -> None:
    async def scenario(h: Harness) -> None:
        await h.start_until("respond", 2)
        h.robot.set_reachable(False)
        await h.real_wait(lambda: h.session.status == "paused")
        assert h.session.snapshot().payload()["paused_reasons"] == ["robot"]
        await asyncio.sleep(back_after_s)
        h.robot.set_reachable(True)
        await resumed_once_back(h)
        await h.wait_for(lambda: h.session.status == "ended")

    h = play(scenario, imitate_after(3.0))
    assert [r.line_index for r in h.records()] == list(range(8))
