"""The robot worker's contract: a latched emergency stop, an immediate interrupt, cancellation.

Against the simulated robot (what it does is what it publishes), at real pace where a call
must be blocking when the stop or the interrupt comes.
"""

from __future__ import annotations

import asyncio
import threading
import time
from collections.abc import Awaitable, Callable
from pathlib import Path
from typing import Any

import pytest

from server.devices.errors import RobotError
from server.robot.backends.base import StopReport
from server.robot.backends.sim.robot import SimulatedRobot
from server.robot.worker import (
    CUT_WAIT_S,
    RobotCallError,
    RobotInterrupted,
    RobotStopped,
    RobotWorker,
)
from server.safety.envelope import MAX_TURN_RAD
from server.safety.heading import Heading
from server.safety.stop import StopLatch
from tests.robot.gestures import hands_up

LONG = "A long sentence that the robot says slowly, word after word, for the children."


class Actions:
    """What the simulated robot published, with a way to wait for one."""

    def __init__(self) -> None:
        self.events: list[dict[str, Any]] = []
        self._lock = threading.Lock()

    def __call__(self, topic: str, payload: dict[str, Any]) -> None:
        if topic == "robot":
            with self._lock:
                self.events.append(payload)

    def names(self) -> list[str]:
        with self._lock:
            return [e["action"] for e in self.events]

    def since(self, mark: int) -> list[str]:
        return self.names()[mark:]

    def moving_since(self, mark: int) -> list[str]:
        """Actions that move or sound (the "stop" events are not)."""
        return [a for a in self.since(mark) if a not in ("stop", "stop_audio")]


async def until(condition: Callable[[], bool], within: float = 5.0) -> None:
    deadline = asyncio.get_running_loop().time() + within
    while not condition():
        if asyncio.get_running_loop().time() > deadline:
            raise AssertionError("timed out")
        await asyncio.sleep(0.005)


def run(
    test: Callable[[RobotWorker, SimulatedRobot, Actions], Awaitable[None]],
    robot_class: type[SimulatedRobot] = SimulatedRobot,
    latch: StopLatch | None = None,
    heading: Heading | None = None,
) -> None:
    """Run ``test`` with a started worker on a simulated robot (of ``robot_class``) at real
    pace, with ``latch`` as its stop's latch and ``heading`` its heading (default: in
    memory)."""
    actions = Actions()
    robot = robot_class(actions, time_scale=1.0)
    worker = RobotWorker(robot, latch=latch, heading=heading, poll_s=0.02, reconnect_max_s=0.05)

    async def main() -> None:
        worker.start()
        try:
            await until(lambda: worker.is_connected)
            await test(worker, robot, actions)
        finally:
            await asyncio.to_thread(worker.stop)

    asyncio.run(main())


def test_the_stop_latches_refuses_new_calls_and_cuts_the_running_one() -> None:
    async def scenario(worker: RobotWorker, _robot: SimulatedRobot, actions: Actions) -> None:
        speech = asyncio.ensure_future(worker.speak(LONG, "en"))
        await until(lambda: "speak" in actions.names())
        report = worker.emergency_stop()
        assert report == StopReport(True, "the robot has stopped")
        assert worker.stop_latched
        with pytest.raises(RobotStopped, match="cut by the emergency stop"):
            await asyncio.wait_for(speech, 2.0)  # liveness bound, not a speed goal
        mark = len(actions.names())
        for call in (
            worker.speak("hello", "en"),
            worker.perform_gesture(hands_up(), 1.0),
            worker.play_audio(Path("song.ogg"), None, 1.0),
            worker.rest(),
            worker.turn_base(0.1, 0.2),
            worker.play_sound("/static/sounds/chime.wav", 0.8),
        ):
            with pytest.raises(RobotStopped, match="refused"):
                await call
        # Harmless calls still pass: cutting sound, and the tablet (it neither moves nor speaks).
        await worker.stop_audio()
        await worker.show_on_tablet("http://x/tablet")
        assert actions.moving_since(mark) == []

    run(scenario)


def test_calls_queued_before_the_stop_are_dropped_and_never_run() -> None:
    async def scenario(worker: RobotWorker, _robot: SimulatedRobot, actions: Actions) -> None:
        first = asyncio.ensure_future(worker.speak(LONG, "en"))
        queued = [
            asyncio.ensure_future(worker.perform_gesture(hands_up(), 1.0)),
            asyncio.ensure_future(worker.speak("never said", "en")),
            asyncio.ensure_future(worker.rest()),
        ]
        await until(lambda: "speak" in actions.names())
        mark = len(actions.names())
        worker.emergency_stop()
        for call in queued:
            with pytest.raises(RobotStopped, match="dropped by the emergency stop"):
                await call
        with pytest.raises(RobotStopped):
            await first
        await asyncio.sleep(0.1)
        assert actions.moving_since(mark) == []
        assert not worker.busy

    run(scenario)


def test_an_emergency_stop_during_a_pause_is_not_followed_by_the_pause_rest() -> None:
    # The old pause queued stop_audio then rest() behind the sentence; the stop came meanwhile.
    async def scenario(worker: RobotWorker, _robot: SimulatedRobot, actions: Actions) -> None:
        speech = asyncio.ensure_future(worker.speak(LONG, "en"))
        hush = asyncio.ensure_future(worker.stop_audio())
        rest = asyncio.ensure_future(worker.rest())
        await until(lambda: "speak" in actions.names())
        mark = len(actions.names())
        worker.emergency_stop()
        results = await asyncio.gather(speech, hush, rest, return_exceptions=True)
        assert all(isinstance(r, RobotStopped) for r in results), results
        with pytest.raises(RobotStopped):
            await worker.rest()  # the pause's rest, arriving after the stop
        assert "rest" not in actions.since(mark)

    run(scenario)


def test_only_release_clears_the_latch_not_interrupts_nor_reconnects_nor_a_second_press() -> None:
    async def scenario(worker: RobotWorker, robot: SimulatedRobot, actions: Actions) -> None:
        worker.emergency_stop()
        worker.interrupt()
        assert worker.emergency_stop().acknowledged  # pressing again re-sends the stop
        robot.set_reachable(False)
        await until(lambda: not worker.is_connected)
        robot.set_reachable(True)
        await until(lambda: worker.is_connected)
        assert worker.stop_latched
        with pytest.raises(RobotStopped):
            await worker.speak("hello", "en")
        worker.release_stop()
        assert not worker.stop_latched
        await worker.speak("hello", "en")
        assert actions.names()[-1] == "speak"

    run(scenario)


def test_reconnecting_while_stopped_moves_nothing_and_release_moves_nothing_either() -> None:
    async def scenario(worker: RobotWorker, robot: SimulatedRobot, actions: Actions) -> None:
        robot.set_reachable(False)
        await until(lambda: not worker.is_connected)
        report = worker.emergency_stop()
        assert not report.acknowledged and "stop it by hand" in report.message
        mark = len(actions.names())
        robot.set_reachable(True)
        await until(lambda: worker.is_connected)
        await asyncio.sleep(0.1)
        worker.release_stop()
        await asyncio.sleep(0.1)
        assert actions.moving_since(mark) == []  # no wake-up posture on reconnect or release
        # The next motion call restores the posture first.
        await worker.perform_gesture(hands_up(), 1.0)
        assert actions.moving_since(mark) == ["rest", "gesture"]

    run(scenario)


def test_a_stop_the_backend_cannot_deliver_is_reported_unacknowledged() -> None:
    class Broken(SimulatedRobot):
        def emergency_stop(self) -> StopReport:
            raise RuntimeError("link down")

    async def main() -> None:
        worker = RobotWorker(Broken(Actions(), time_scale=0.0))
        report = worker.emergency_stop()  # not even started: a stop never queues
        assert not report.acknowledged
        assert report.message.startswith("robot unreachable: stop it by hand")
        assert worker.stop_latched

    asyncio.run(main())


def test_interrupt_cuts_the_running_call_drops_the_queue_and_does_not_latch() -> None:
    async def scenario(worker: RobotWorker, _robot: SimulatedRobot, actions: Actions) -> None:
        speech = asyncio.ensure_future(worker.speak(LONG, "en"))
        queued = asyncio.ensure_future(worker.perform_gesture(hands_up(), 1.0))
        await until(lambda: "speak" in actions.names())
        cut = worker.interrupt()  # returns at once: the worker thread is blocked in the speech
        await asyncio.wrap_future(cut)
        assert actions.names()[-1] == "stop"  # cut around the queue
        with pytest.raises(RobotInterrupted):
            await asyncio.wait_for(speech, 2.0)
        with pytest.raises(RobotInterrupted):
            await queued
        assert "gesture" not in actions.names()
        assert not worker.stop_latched
        await worker.speak("next line", "en")  # calls queued afterwards run
        assert actions.names()[-1] == "speak"

    run(scenario)


def test_a_slow_backend_cut_never_lands_on_a_call_queued_after_the_interrupt() -> None:
    """A pause's cut that reaches the robot late (a slow network) must not cut the next
    session's greeting, queued a moment after the pause: nothing starts before the cut."""
    let_cut = threading.Event()

    class SlowCut(SimulatedRobot):
        def interrupt(self) -> None:
            let_cut.wait(5.0)
            super().interrupt()

    async def scenario(worker: RobotWorker, _robot: SimulatedRobot, actions: Actions) -> None:
        try:
            speech = asyncio.ensure_future(worker.speak(LONG, "en"))
            await until(lambda: "speak" in actions.names())
            cut = worker.interrupt()  # returns at once, the backend's cut still blocked
            greeting = asyncio.ensure_future(worker.speak("Hello Sam", "en"))
            await asyncio.sleep(0.2)
            assert not greeting.done() and actions.names().count("speak") == 1
            assert worker.busy  # a cut under way is work: nothing else starts meanwhile
            let_cut.set()
            await asyncio.wrap_future(cut)
            with pytest.raises(RobotInterrupted):
                await speech
            await asyncio.wait_for(greeting, 5.0)  # said in full, not cut
            assert actions.names()[-1] == "speak"
        finally:
            let_cut.set()

    run(scenario, SlowCut)


def test_a_backend_stuck_in_its_cut_holds_later_calls_back_only_a_moment() -> None:
    stuck = threading.Event()

    class StuckCut(SimulatedRobot):
        def interrupt(self) -> None:
            stuck.wait(30.0)

    async def scenario(worker: RobotWorker, _robot: SimulatedRobot, actions: Actions) -> None:
        try:
            loop = asyncio.get_running_loop()
            asked = loop.time()  # before the interrupt: its deadline counts from inside it
            worker.interrupt()
            speech = asyncio.ensure_future(worker.speak("still here", "en"))
            await until(lambda: "speak" in actions.names(), within=10.0)
            waited = loop.time() - asked  # until the call started
            assert CUT_WAIT_S <= waited < CUT_WAIT_S + 2.0, waited  # liveness bound
            await asyncio.wait_for(speech, 10.0)
        finally:
            stuck.set()

    run(scenario, StuckCut)


def test_a_cancelled_awaiter_drops_its_queued_call() -> None:
    async def scenario(worker: RobotWorker, _robot: SimulatedRobot, actions: Actions) -> None:
        first = asyncio.ensure_future(worker.speak("one moment", "en"))
        gesture = asyncio.ensure_future(worker.perform_gesture(hands_up(), 1.0))
        await until(lambda: "speak" in actions.names())
        gesture.cancel()
        await first
        await worker.speak("after", "en")
        assert "gesture" not in actions.names()
        with pytest.raises(asyncio.CancelledError):
            await gesture

    run(scenario)


def test_the_stop_cuts_a_base_turn_and_the_figure_keeps_its_heading() -> None:
    async def scenario(worker: RobotWorker, _robot: SimulatedRobot, actions: Actions) -> None:
        started = asyncio.get_running_loop().time()
        turn = asyncio.ensure_future(worker.turn_base(0.3, 0.1))  # 3 s
        await until(lambda: "turn_base" in actions.names())
        (shown,) = [e for e in actions.events if e["action"] == "turn_base"]
        assert shown["heading_rad"] == 0.3 and shown["duration_s"] == 3.0
        worker.emergency_stop()
        with pytest.raises(RobotStopped, match="cut by the emergency stop"):
            await turn
        assert asyncio.get_running_loop().time() - started < 1.0, "cut, not waited out"
        with pytest.raises(RobotStopped, match="refused"):
            await worker.turn_base(0.1, 0.1)
        assert actions.names().count("turn_base") == 1
        # Counted as made: the part of the 0.3 rad turned before the cut, not the 0.3 asked.
        made = worker.heading_rad
        assert made is not None and 0.0 < made < 0.1, made
        worker.release_stop()
        await worker.turn_base(-0.05, 0.5)
        assert actions.events[-1]["heading_rad"] == pytest.approx(made - 0.05, abs=1e-4)
        assert worker.heading_rad == pytest.approx(made - 0.05)

    run(scenario)


class SlowToRest(SimulatedRobot):
    """A robot whose rest at disconnect takes a while (a real one's may take 20 s)."""

    def disconnect(self) -> None:
        self._publish("robot", {"action": "disconnect_rest"})
        time.sleep(0.8)
        self._publish("robot", {"action": "at_rest"})
        super().disconnect()


def test_shutdown_halts_the_motion_first_then_waits_for_the_robot_to_be_at_rest() -> None:
    actions = Actions()
    robot = SlowToRest(actions, time_scale=1.0)
    worker = RobotWorker(robot, poll_s=0.02, reconnect_max_s=0.05)

    async def main() -> None:
        worker.start()
        await until(lambda: worker.is_connected)
        speech = asyncio.ensure_future(worker.speak(LONG, "en"))  # several seconds
        queued = asyncio.ensure_future(worker.perform_gesture(hands_up(), 1.0))
        await until(lambda: "speak" in actions.names())
        started = time.monotonic()
        await asyncio.to_thread(worker.stop)
        took = time.monotonic() - started
        # Cut at once (not the speech waited out), then the rest, and stop() returned after it.
        assert actions.names()[-3:] == ["stop", "disconnect_rest", "at_rest"], actions.names()
        assert 0.8 <= took < 2.5, took
        assert "gesture" not in actions.names()
        for call in (speech, queued):
            with pytest.raises(RobotCallError):
                await call

    asyncio.run(main())


def test_the_heading_counts_only_turns_made_and_the_bound_holds_across_restarts(
    tmp_path: Path,
) -> None:
    kept = tmp_path / "robot-heading.json"

    async def scenario(worker: RobotWorker, _robot: SimulatedRobot, actions: Actions) -> None:
        await worker.turn_base(0.3, 0.5)
        worker.emergency_stop()
        with pytest.raises(RobotStopped):
            await worker.turn_base(0.2, 0.5)  # refused by the stop: never made, not counted
        worker.release_stop()
        assert worker.heading_rad == pytest.approx(0.3)
        await worker.turn_base(0.3, 0.5)
        with pytest.raises(RobotCallError, match="heading bound"):
            await worker.turn_base(0.3, 0.5)  # 0.9 rad would pass 45°
        assert actions.names().count("turn_base") == 2

    run(scenario, heading=Heading(kept, first_use=True))
    assert Heading(kept).rad == pytest.approx(0.6), "kept for the next server"

    async def home(worker: RobotWorker, _robot: SimulatedRobot, actions: Actions) -> None:
        await worker.turn_home(0.5)
        made = [e["angle_rad"] for e in actions.events if e["action"] == "turn_base"]
        assert made == [
            pytest.approx(-MAX_TURN_RAD, abs=1e-4),
            pytest.approx(MAX_TURN_RAD - 0.6, abs=1e-4),
        ]
        assert worker.heading_rad == pytest.approx(0.0, abs=1e-6)

    run(home, heading=Heading(kept))

    kept.write_text("{not json", encoding="utf-8")  # damaged: where the robot faces is unknown

    async def unknown(worker: RobotWorker, _robot: SimulatedRobot, actions: Actions) -> None:
        assert worker.heading_rad is None
        with pytest.raises(RobotCallError, match="unknown"):
            await worker.turn_base(0.05, 0.5)
        await worker.turn_home(0.5)  # nothing to go back by
        assert "turn_base" not in actions.names()

    run(unknown, heading=Heading(kept))


class FailingTurn(SimulatedRobot):
    """A robot whose base turns a third of the way, then the call fails (a bump, a fault)."""

    def turn_base(self, angle_rad: float, speed_rad_s: float) -> None:
        del speed_rad_s
        self._heading += angle_rad / 3
        raise RobotError("ALMotion.moveTo: the base was blocked")


def test_a_turn_that_fails_counts_what_the_base_did_and_two_servers_count_together(
    tmp_path: Path,
) -> None:
    kept = tmp_path / "robot-heading.json"

    async def scenario(worker: RobotWorker, _robot: SimulatedRobot, _actions: Actions) -> None:
        with pytest.raises(RobotCallError, match="blocked"):
            await worker.turn_base(0.3, 0.5)
        assert worker.heading_rad == pytest.approx(0.1), "a third made, a third counted"

    run(scenario, FailingTurn, heading=Heading(kept, first_use=True))
    # Two servers on one data folder: each reads the record before it turns, and adds to it.
    first, second = Heading(kept), Heading(kept)
    first.add(0.2)
    second.add(0.2)
    assert Heading(kept).rad == pytest.approx(0.5)
    assert not second.allows(0.3), "the other server's turns count toward the bound"
    # A record deleted is not a robot set down: no turns until the therapist says so.
    kept.unlink()
    lost = Heading(kept)
    assert lost.rad is None and "missing" in lost.why_unknown and not lost.allows(0.05)
    lost.set_down()
    assert Heading(kept).rad == 0.0


def test_a_turn_the_robot_cannot_measure_leaves_the_heading_unknown(tmp_path: Path) -> None:
    class Blind(SimulatedRobot):
        def base_heading(self) -> float | None:
            return None

    kept = tmp_path / "robot-heading.json"

    async def scenario(worker: RobotWorker, _robot: SimulatedRobot, actions: Actions) -> None:
        with pytest.raises(RobotCallError, match="cannot say"):
            await worker.turn_base(0.1, 0.5)
        assert "turn_base" not in actions.names() and worker.heading_rad is None
        assert worker.heading_unknown

    run(scenario, Blind, heading=Heading(kept, first_use=True))
    assert Heading(kept).rad is None, "unknown for the next server too"
