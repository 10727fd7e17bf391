"""The stop's own path: a latch kept on disk across restarts, set at once however busy the
server is, and a watchdog that stops the robot when the event loop freezes."""

from __future__ import annotations

import asyncio
import concurrent.futures
import json
import threading
import time
from pathlib import Path
from typing import Any

import pytest

from server.robot.backends.base import StopReport
from server.robot.backends.sim.robot import SimulatedRobot
from server.robot.worker import RobotStopped, RobotWorker
from server.safety.stop import LATCH_FILE, PRESSED, LoopWatchdog, StopLatch
from tests.robot.gestures import hands_up
from tests.robot.test_worker import Actions, run, until


class HeldStop(SimulatedRobot):
    """A robot whose stop takes as long as the test says (a robot far away on the network)."""

    held = threading.Event()

    def emergency_stop(self) -> StopReport:
        self.held.wait(10)
        return super().emergency_stop()


def test_a_latch_survives_a_restart_until_released(tmp_path: Path) -> None:
    path = tmp_path / LATCH_FILE
    latch = StopLatch(path)
    assert not latch.latched and not path.exists()
    assert latch.set("the watchdog stopped it") and not latch.set("pressed again")
    assert latch.write(latch.record()) == ""
    again = StopLatch(path)
    assert again.latched and again.reason == "the watchdog stopped it"
    assert again.since is not None
    # Read back, it is a stop of its own: a release named before the restart is not it.
    assert again.stop_id is not None and again.stop_id > latch.generation
    assert not again.clear(latch.generation) and again.latched
    assert again.clear(again.stop_id)
    again.write(again.record())
    back = StopLatch(path)
    assert not back.latched
    # The count goes on across the restart: a stamp from before it is still older.
    assert back.generation == again.generation > latch.generation


def test_a_release_clears_only_the_stop_it_names(tmp_path: Path) -> None:
    latch = StopLatch(tmp_path / LATCH_FILE)
    latch.set(PRESSED)
    first = latch.stop_id
    latch.set(PRESSED)  # pressed again: a newer stop
    assert first is not None and not latch.clear(first) and latch.latched
    assert latch.stop_id is not None and latch.clear(latch.stop_id)
    assert not latch.latched and not latch.clear(first)


@pytest.mark.parametrize("text", ["{not json", "[1, 2]", '{"latched": "yes"}', ""])
def test_a_damaged_latch_file_counts_as_latched(tmp_path: Path, text: str) -> None:
    path = tmp_path / LATCH_FILE
    path.write_text(text, encoding="utf-8")
    latch = StopLatch(path)
    assert latch.latched and "before the server restarted" in latch.reason


def test_a_latch_that_cannot_be_written_still_holds_in_memory(tmp_path: Path) -> None:
    blocker = tmp_path / "not-a-folder"
    blocker.write_text("a file where the data folder should be", encoding="utf-8")
    latch = StopLatch(blocker / LATCH_FILE)
    latch.set(PRESSED)
    # Said, never raised: the stop is not refused for a disk.
    assert "not-a-folder" in latch.write(latch.record())
    assert latch.latched


def test_a_worker_started_on_a_latched_file_connects_without_moving_and_refuses_motion(
    tmp_path: Path,
) -> None:
    path = tmp_path / LATCH_FILE
    path.write_text(json.dumps({"latched": True, "reason": "pressed yesterday"}), "utf-8")

    async def scenario(worker: RobotWorker, _robot: SimulatedRobot, actions: Actions) -> None:
        assert worker.stop_latched and worker.stop_reason == "pressed yesterday"
        for call in (worker.speak("hello", "en"), worker.perform_gesture(hands_up(), 1.0)):
            with pytest.raises(RobotStopped, match="refused"):
                await call
        await asyncio.sleep(0.1)
        # Reached, sent the stop again, and nothing else: no wake-up, no rest, no word.
        assert set(actions.names()) <= {"stop"}, actions.names()
        assert worker.release_stop() == ""
        assert not StopLatch(path).latched
        await asyncio.sleep(0.1)
        assert set(actions.names()) <= {"stop"}  # a release alone moves nothing
        await worker.speak("hello", "en")  # and the robot obeys again
        assert "speak" in actions.names()

    run(scenario, latch=StopLatch(path))


def test_the_stop_latches_at_once_while_the_robot_takes_its_time_to_answer(
    tmp_path: Path,
) -> None:
    path = tmp_path / LATCH_FILE
    HeldStop.held.clear()

    async def scenario(worker: RobotWorker, _robot: SimulatedRobot, actions: Actions) -> None:
        try:
            speech = asyncio.ensure_future(worker.speak("a long sentence " * 8, "en"))
            queued = asyncio.ensure_future(worker.perform_gesture(hands_up(), 1.0))
            await until(lambda: "speak" in actions.names())
            # The default pool is full (a slow database): the stop must not need it.
            loop = asyncio.get_running_loop()
            gate = threading.Event()
            blockers = [loop.run_in_executor(None, gate.wait, 10) for _ in range(64)]
            answer = worker.stop_now()
            # Done on return: latched, the queue dropped, before the robot has answered.
            assert worker.stop_latched and not answer.done()
            # On disk before the robot is told: a server killed now comes back stopped.
            await until(lambda: StopLatch(path).latched)
            with pytest.raises(RobotStopped, match="dropped"):
                await queued
            with pytest.raises(RobotStopped):
                await worker.speak("after the stop", "en")
            HeldStop.held.set()
            report = await asyncio.wrap_future(answer)
            assert report.acknowledged
            with pytest.raises(RobotStopped):
                await speech
            assert StopLatch(path).latched
            gate.set()
            await asyncio.gather(*blockers)
        finally:
            HeldStop.held.set()

    run(scenario, HeldStop, StopLatch(path))


def test_a_stop_behind_a_queued_release_is_never_swallowed(tmp_path: Path) -> None:
    """Stop, release, stop, with the robot slow to answer the first: the release waits on
    the stop's thread behind the first stop, and by then a newer stop holds."""
    path = tmp_path / LATCH_FILE
    HeldStop.held.clear()

    async def scenario(worker: RobotWorker, robot: SimulatedRobot, _actions: Actions) -> None:
        try:
            first = worker.stop_now()
            release = worker.release_now()  # names the first stop, the one that holds now
            second = worker.stop_now()
            HeldStop.held.set()
            await asyncio.wrap_future(first)
            assert "pressed again" in await asyncio.wrap_future(release)
            await asyncio.wrap_future(second)
            # Worker, robot and disk agree: stopped.
            assert worker.stop_latched and StopLatch(path).latched
            with pytest.raises(RobotStopped):
                await worker.speak("hello", "en")
            assert robot._halted.is_set()
            assert worker.release_stop() == ""  # the stop that holds now is released
            assert not worker.stop_latched and not robot._halted.is_set()
            assert "not latched" in worker.release_stop()
        finally:
            HeldStop.held.set()

    run(scenario, HeldStop, StopLatch(path))


def test_a_stop_that_cannot_be_kept_on_disk_is_said_and_not_released(tmp_path: Path) -> None:
    folder = tmp_path / "data"
    folder.mkdir()
    path = folder / LATCH_FILE

    async def scenario(worker: RobotWorker, _robot: SimulatedRobot, _actions: Actions) -> None:
        folder.rmdir()  # the data folder is gone, a file in its place: nothing can be written
        folder.write_text("not a folder", encoding="utf-8")
        report = await asyncio.wrap_future(worker.stop_now())
        assert report.acknowledged  # the robot stopped all the same
        assert str(path) in worker.stop_unsaved
        assert "could not be kept on disk" in worker.release_stop()
        assert worker.stop_latched
        folder.unlink()  # mended
        folder.mkdir()
        assert worker.release_stop() == ""  # written at last, then released
        assert not worker.stop_latched and not worker.stop_unsaved

    run(scenario, latch=StopLatch(path))


def test_a_stop_pressed_while_the_robot_is_away_is_sent_again_when_it_comes_back(
    tmp_path: Path,
) -> None:
    async def scenario(worker: RobotWorker, robot: SimulatedRobot, actions: Actions) -> None:
        robot.set_reachable(False)
        await until(lambda: not worker.is_connected)
        report = await asyncio.wrap_future(worker.stop_now())
        assert not report.acknowledged  # honest: it may still be moving
        mark = len(actions.names())
        robot.set_reachable(True)
        await until(lambda: worker.is_connected)
        await until(lambda: "stop" in actions.since(mark))
        assert actions.moving_since(mark) == []

    run(scenario, latch=StopLatch(tmp_path / LATCH_FILE))


def held_loop(hold_s: float, limit_s: float) -> dict[str, Any]:
    """Run a loop with a watchdog, hold it for ``hold_s``, and say what the watchdog did."""
    seen: dict[str, Any] = {}
    fired = threading.Event()

    def on_silent(silence: float) -> None:
        seen["fired_at"] = time.monotonic()
        seen["silence"] = silence
        fired.set()

    async def main() -> None:
        loop = asyncio.get_running_loop()
        back: asyncio.Future[float] = loop.create_future()
        watchdog = LoopWatchdog(
            loop, on_silent, limit_s=limit_s, on_back=lambda s: back.set_result(s)
        )
        watchdog.start()
        try:
            await asyncio.sleep(0.3)  # beating normally: nothing fires
            assert not fired.is_set()
            seen["held_at"] = time.monotonic()
            time.sleep(hold_s)  # noqa: ASYNC251 -- the frozen loop under test
            seen["back_after"] = await asyncio.wait_for(back, 2.0)
        finally:
            watchdog.stop()

    asyncio.run(main())
    return seen


def test_a_loop_held_for_two_seconds_gets_the_robot_stopped_within_0_6_s() -> None:
    seen = held_loop(2.0, 0.5)
    assert seen["fired_at"] - seen["held_at"] <= 0.6, seen
    assert seen["silence"] >= 0.5
    assert seen["back_after"] >= 2.0  # told, once the loop is back, how long it was frozen


def test_the_watchdog_stops_the_robot_through_the_worker() -> None:
    async def scenario(worker: RobotWorker, _robot: SimulatedRobot, actions: Actions) -> None:
        loop = asyncio.get_running_loop()
        watchdog = LoopWatchdog(loop, lambda s: worker.stop_now(f"frozen for {s:.1f} s"))
        watchdog.start()
        try:
            speech = asyncio.ensure_future(worker.speak("a long sentence " * 8, "en"))
            await until(lambda: "speak" in actions.names())
            time.sleep(1.0)  # noqa: ASYNC251 -- the frozen loop under test
            with pytest.raises(RobotStopped, match="cut by the emergency stop"):
                await speech
            assert worker.stop_latched and worker.stop_reason.startswith("frozen for")
        finally:
            watchdog.stop()

    run(scenario)


def test_the_watchdog_refuses_a_limit_that_cannot_work() -> None:
    loop = asyncio.new_event_loop()
    try:
        with pytest.raises(ValueError, match="positive"):
            LoopWatchdog(loop, lambda _silence: None, limit_s=0.0)
    finally:
        loop.close()


def test_stop_now_is_safe_from_many_threads_at_once(tmp_path: Path) -> None:
    async def scenario(worker: RobotWorker, _robot: SimulatedRobot, _actions: Actions) -> None:
        with concurrent.futures.ThreadPoolExecutor(8) as pool:
            answers = list(pool.map(lambda _: worker.stop_now().result(5), range(16)))
        assert all(a.acknowledged for a in answers)
        assert worker.stop_reason == PRESSED

    run(scenario, latch=StopLatch(tmp_path / LATCH_FILE))


def test_a_watchdog_with_nothing_to_stop_waits_and_fires_once_the_robot_may_move() -> None:
    fired: list[float] = []
    armed = {"now": False}

    async def main() -> None:
        loop = asyncio.get_running_loop()
        watchdog = LoopWatchdog(loop, fired.append, limit_s=0.3, armed=lambda: armed["now"])
        watchdog.start()
        try:
            time.sleep(0.8)  # noqa: ASYNC251 -- a slow start-up, the robot idle
            await asyncio.sleep(0.1)
            assert fired == []
            armed["now"] = True
            time.sleep(0.8)  # noqa: ASYNC251 -- frozen while the robot may be moving
            await asyncio.sleep(0.1)
            assert len(fired) == 1
        finally:
            watchdog.stop()

    asyncio.run(main())


def test_the_worker_may_be_moving_while_a_call_runs_and_for_a_while_after(
    tmp_path: Path,
) -> None:
    async def scenario(worker: RobotWorker, _robot: SimulatedRobot, _actions: Actions) -> None:
        assert not worker.may_be_moving  # connected, asked nothing
        await worker.perform_gesture(hands_up(), 1.0)  # returns once started
        assert worker.may_be_moving  # the arms are still on their way

    run(scenario, latch=StopLatch(tmp_path / LATCH_FILE))


def test_a_stop_sent_again_on_reconnecting_never_lands_after_the_release(tmp_path: Path) -> None:
    HeldStop.held.clear()

    async def scenario(worker: RobotWorker, robot: SimulatedRobot, actions: Actions) -> None:
        try:
            stopping = worker.stop_now()  # the robot is slow to answer it
            robot.set_reachable(False)
            await until(lambda: not worker.is_connected)
            robot.set_reachable(True)
            await until(lambda: worker.is_connected)  # the stop is sent again, queued
            released = worker.release_now()  # the therapist releases meanwhile
            HeldStop.held.set()
            await asyncio.wrap_future(stopping)
            await asyncio.wrap_future(released)
            await asyncio.sleep(0.2)
            assert not worker.stop_latched
            await worker.speak("hello", "en")  # the robot obeys: no stop landed after
            await asyncio.sleep(0.2)
            assert actions.names()[-1] == "speak", actions.names()
        finally:
            HeldStop.held.set()

    run(scenario, HeldStop, StopLatch(tmp_path / LATCH_FILE))
