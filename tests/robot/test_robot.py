"""The robot worker, the simulated robot and the backend factory."""

from __future__ import annotations

import asyncio
import threading
import time
from pathlib import Path
from typing import Any

import pytest

from server.devices.errors import RobotError
from server.library.gestures import Gesture
from server.robot.backends.base import Robot
from server.robot.backends.naoqi.config import NaoqiRobotConfig
from server.robot.backends.registry import make_robot
from server.robot.backends.sim.robot import SimulatedRobot
from server.robot.worker import RobotCallError, RobotStopped, RobotWorker
from tests.robot.gestures import hands_up


class Recorder:
    def __init__(self) -> None:
        self.events: list[tuple[str, dict[str, Any]]] = []
        self.threads: dict[str, set[str]] = {}  # by action: the threads that published it

    def __call__(self, topic: str, payload: dict[str, Any]) -> None:
        self.events.append((topic, payload))
        action = str(payload.get("action", topic))
        self.threads.setdefault(action, set()).add(threading.current_thread().name)

    def actions(self) -> list[str]:
        return [p["action"] for t, p in self.events if t == "robot"]


def test_the_simulated_robot_publishes_what_it_does() -> None:
    rec = Recorder()
    robot = SimulatedRobot(rec, time_scale=0.0)
    assert isinstance(robot, Robot)
    robot.connect()
    robot.speak("Bonjour", "fr")
    robot.perform_gesture(hands_up(), 0.5)
    robot.play_audio(Path("rhymes/hands-up/song.ogg"), 1.0, 3.5)
    robot.rest()
    assert robot.emergency_stop().acknowledged
    assert rec.actions() == ["rest", "speak", "gesture", "audio", "rest", "stop"]
    speak = rec.events[1][1]
    assert speak["text"] == "Bonjour" and speak["language"] == "fr" and speak["duration_s"] > 0.5
    gesture = rec.events[2][1]
    assert gesture["speed"] == 0.5
    assert gesture["gesture"]["names"][0] == "LShoulderPitch"
    assert gesture["gesture"]["keyframes"][0]["angles"]["LShoulderPitch"] == -1.5
    audio = rec.events[3][1]
    assert audio["duration_s"] == 2.5 and audio["file"] == "song.ogg"
    assert audio["url"] == "/rhymes/hands-up/song.ogg"
    with pytest.raises(RobotError, match="emergency stop"):
        robot.perform_gesture(hands_up(), 1.0)  # the stop holds until released
    robot.release_stop()
    with pytest.raises(ValueError):
        robot.perform_gesture(hands_up(), 1.5)


def test_simulated_speech_takes_as_long_as_saying_it() -> None:
    robot = SimulatedRobot(Recorder(), time_scale=0.05)
    robot.connect()
    started = time.monotonic()
    robot.speak("Bonjour Léo ! On joue ensemble ?", "fr")
    took = time.monotonic() - started
    assert 0.05 * 2.5 < took < 0.05 * 3.5 + 0.1  # ~3 s of speech, scaled


class SlowRobot(SimulatedRobot):
    """A robot whose speech lasts ``speak_s`` and that fails on a gesture."""

    speak_s = 0.2

    def speak(self, text: str, language: str) -> None:
        super().speak(text, language)
        self._interrupt.wait(self.speak_s)

    def perform_gesture(self, gesture: Gesture, speed: float) -> None:
        del gesture, speed
        raise RobotError("motor overheated")


def test_a_stop_pressed_while_the_simulated_robot_sends_a_rest_comes_after_it() -> None:
    """The stop never lands between a call's check and its send: what the pages (and the
    invariants' test) see is the rest then the stop, never a rest after the stop."""
    events: list[str] = []
    stopper: list[threading.Thread] = []

    def publish(_topic: str, payload: dict[str, Any]) -> None:
        if payload["action"] == "rest" and not stopper:  # the send under way: stop now
            stopper.append(threading.Thread(target=robot.emergency_stop))
            stopper[0].start()
            time.sleep(0.2)  # the stop's thread has all the time it needs to land
        events.append(payload["action"])

    robot = SimulatedRobot(publish, time_scale=0.0)
    robot.connect(move=False)
    robot.rest()
    stopper[0].join(5.0)
    assert events == ["rest", "stop"]
    with pytest.raises(RobotError, match="emergency stop"):
        robot.rest()


def test_the_worker_serialises_calls_on_one_thread_and_reports_failures() -> None:
    rec = Recorder()

    async def main() -> None:
        worker = RobotWorker(SlowRobot(rec, time_scale=0.0), poll_s=0.05)
        changes: list[bool] = []
        worker.add_connection_listener(changes.append)
        worker.start()
        try:
            await asyncio.gather(
                worker.speak("one", "en"), worker.speak("two", "en"), worker.rest()
            )
            assert rec.actions()[-3:] == ["speak", "speak", "rest"]
            with pytest.raises(RobotCallError, match="perform_gesture failed: motor overheated"):
                await worker.perform_gesture(hands_up(), 1.0)
            await worker.speak("still working", "en")  # a failure is not fatal
            await asyncio.sleep(0.05)
            assert changes == [True] and worker.is_connected
        finally:
            worker.stop()

    asyncio.run(main())
    # Every call on the worker's thread; only the shutdown's cut on the cut's own thread.
    assert rec.threads.pop("stop") == {"robot-cut_0"}
    assert set().union(*rec.threads.values()) == {"robot-worker"}


def test_the_worker_holds_every_gesture_to_the_envelope_whatever_the_backend() -> None:
    """A gesture that skipped the library's check (built, or changed, after loading) is
    refused by the worker before any backend sees it: past a joint's limit, or too fast."""
    from server.library.gestures import Keyframe

    events: list[dict[str, Any]] = []
    shipped = hands_up()
    first = shipped.keyframes[0]
    joint = next(iter(first.angles))
    too_far = Keyframe.model_construct(t=first.t, angles={**first.angles, joint: 9.0})
    beyond = Gesture.model_construct(keyframes=[too_far, *shipped.keyframes[1:]])
    hurried = [Keyframe.model_construct(t=kf.t / 50, angles=kf.angles) for kf in shipped.keyframes]
    rushed = Gesture.model_construct(keyframes=hurried)

    async def main() -> None:
        worker = RobotWorker(SimulatedRobot(lambda _t, p: events.append(p), time_scale=0.0))
        worker.start()
        try:
            with pytest.raises(RobotCallError, match="outside Pepper's limits"):
                await worker.perform_gesture(beyond, 1.0)
            with pytest.raises(RobotCallError, match="over the speed cap"):
                await worker.perform_gesture(rushed, 1.0)
            with pytest.raises(RobotCallError, match="speed must be in"):
                await worker.perform_gesture(shipped, 1.5)
            assert not [e for e in events if e["action"] == "gesture"], "none reached the robot"
            await worker.perform_gesture(shipped, 1.0)
            assert [e["action"] for e in events].count("gesture") == 1
        finally:
            worker.stop()

    asyncio.run(main())


def test_the_emergency_stop_skips_the_queue() -> None:
    rec = Recorder()

    async def main() -> None:
        robot = SlowRobot(rec, time_scale=0.0)
        robot.speak_s = 5.0
        worker = RobotWorker(robot)
        worker.start()
        try:
            first = asyncio.ensure_future(worker.speak("a long sentence", "en"))
            queued = asyncio.ensure_future(worker.speak("never said", "en"))
            await asyncio.sleep(0.1)
            started = time.monotonic()
            worker.emergency_stop()
            with pytest.raises(RobotStopped, match="dropped by the emergency stop"):
                await queued
            with pytest.raises(RobotStopped, match="cut by the emergency stop"):
                await first  # the speech in progress is cut short
            assert time.monotonic() - started < 1.0
        finally:
            worker.stop()

    asyncio.run(main())
    assert "stop" in rec.actions()
    assert not any(p.get("text") == "never said" for _, p in rec.events)


def test_the_worker_notices_a_lost_robot_and_reconnects() -> None:
    rec = Recorder()

    async def main() -> None:
        robot = SimulatedRobot(rec, time_scale=0.0)
        worker = RobotWorker(robot, poll_s=0.02, reconnect_max_s=0.05)
        changes: list[bool] = []
        worker.add_connection_listener(changes.append)
        worker.start()
        try:
            for expected in (True, False, True):
                if expected is False:
                    robot.set_reachable(False)
                elif changes:
                    robot.set_reachable(True)
                for _ in range(200):
                    if changes and changes[-1] is expected:
                        break
                    await asyncio.sleep(0.01)
            assert changes == [True, False, True]
        finally:
            worker.stop()

    asyncio.run(main())


def test_the_factory_builds_the_sim_robot_and_refuses_bad_ones() -> None:
    assert isinstance(make_robot("sim", Recorder()), SimulatedRobot)
    with pytest.raises(ValueError, match="not a NAOqi address"):
        make_robot(NaoqiRobotConfig(url="http://x"), Recorder())
    with pytest.raises(ValueError, match="unknown robot type"):
        make_robot("nao6", Recorder())
