"""What every robot backend promises the game (server/robot/backends/base.py), checked on each
one: the simulated robot, and Pepper over NAOqi against the fake Pepper over qi on loopback.

A backend added to the registry runs these too once it has a rig (tests/robot/contract/rigs.py);
docs/backends.md says how, and tests/test_guides.py follows it with a dummy backend.
"""

from __future__ import annotations

import asyncio
import math
import time
from collections.abc import Awaitable, Callable, Iterator

import pytest

from server.devices.errors import RobotError
from server.robot.backends.base import Robot
from server.robot.backends.registry import ROBOT_TYPES
from server.robot.worker import RobotCallError
from server.safety.envelope import MAX_TURN_RAD
from tests.device_params import check_every_kind_has_a_rig, device_params
from tests.robot.contract.rigs import RIGS, Rig
from tests.robot.gestures import hands_up
from tests.robot.workers import running_worker


@pytest.fixture(params=device_params(ROBOT_TYPES))
def rig(request: pytest.FixtureRequest) -> Iterator[Rig]:
    name: str = request.param
    with RIGS[name]() as made:
        yield made


def grows(actions: Callable[[], list[str]], since: int, within: float = 5.0) -> bool:
    """Whether more actions than ``since`` reach the robot within ``within`` s (a call that
    returns at once, a gesture, reaches a real robot a moment later)."""
    end = time.monotonic() + within
    while time.monotonic() < end:
        if len(actions()) > since:
            return True
        time.sleep(0.02)
    return len(actions()) > since


def moving_calls(robot: Robot) -> list[tuple[str, Callable[[], object]]]:
    """Each call that moves the robot or makes it sound, with harmless arguments."""
    return [
        ("speak", lambda: robot.speak("Bonjour !", "fr")),
        ("gesture", lambda: robot.perform_gesture(hands_up(), 1.0)),
        ("rest", robot.rest),
        ("look", lambda: robot.look_at(0.2, 0.0, 1.0)),
        ("turn", lambda: robot.turn_base(0.1, 0.5)),
        ("sound", lambda: robot.play_sound("/static/sounds/chime.wav", 0.05)),
    ]


def test_every_registered_backend_has_a_rig() -> None:
    check_every_kind_has_a_rig(
        "robot backend(s)", ROBOT_TYPES, RIGS, "tests/robot/contract/rigs.py"
    )


def test_building_reaches_nothing_and_connect_without_moving_moves_nothing(rig: Rig) -> None:
    assert isinstance(rig.robot, Robot)
    assert not rig.robot.is_connected
    rig.robot.connect(move=False)  # how the worker reconnects under a latched stop
    assert rig.robot.is_connected
    time.sleep(0.3)
    assert rig.actions() == []
    rig.robot.disconnect()
    assert not rig.robot.is_connected


def test_each_call_that_moves_or_sounds_reaches_the_robot(rig: Rig) -> None:
    robot = rig.robot
    robot.connect()
    for what, call in moving_calls(robot):
        before = len(rig.actions())
        call()
        assert grows(rig.actions, before), f"{what} did not reach the robot"


def test_the_stop_holds_every_moving_call_until_the_release(rig: Rig) -> None:
    robot = rig.robot
    robot.connect()
    report = robot.emergency_stop()
    assert report.acknowledged, report.message
    time.sleep(0.3)
    stopped_at = len(rig.actions())
    for what, call in moving_calls(robot):
        robot.clear_interrupt()  # as the worker does before each call: the stop outlasts it
        with pytest.raises(RobotError):
            call()
        assert len(rig.actions()) == stopped_at, f"{what} reached the robot under the stop"
    robot.stop_audio()  # cutting sound is always allowed
    heading = robot.base_heading()  # reading the odometry moves nothing
    assert heading is None or math.isfinite(heading)
    assert robot.emergency_stop().acknowledged  # pressing again is harmless
    time.sleep(0.3)
    assert len(rig.actions()) == stopped_at
    robot.release_stop()
    time.sleep(0.3)
    assert len(rig.actions()) == stopped_at, "the release moved the robot by itself"
    robot.speak("On reprend.", "fr")
    assert grows(rig.actions, stopped_at)


def test_an_interrupt_refuses_calls_until_cleared(rig: Rig) -> None:
    robot = rig.robot
    robot.connect()
    robot.interrupt()
    with pytest.raises(RobotError):
        robot.speak("Bonjour !", "fr")
    robot.clear_interrupt()
    before = len(rig.actions())
    robot.speak("Bonjour !", "fr")
    assert grows(rig.actions, before)


def test_the_worker_holds_every_backend_to_the_envelope(rig: Rig) -> None:
    """A backend needs no safety code for the envelope: the worker refuses a motion out of
    it before the backend is called."""

    async def main() -> None:
        async with running_worker(rig.robot) as worker:
            await worker.rest()
            await asyncio.sleep(0.3)
            before = len(rig.actions())
            refused: list[Callable[[], Awaitable[None]]] = [
                lambda: worker.perform_gesture(hands_up(), 1.5),  # faster than authored
                lambda: worker.perform_gesture(hands_up(), 0.0),
                lambda: worker.turn_base(MAX_TURN_RAD * 2, 0.5),
            ]
            for call in refused:
                with pytest.raises(RobotCallError):
                    await call()
            # A head target is queued without a coroutine: a bad one is refused at once.
            with pytest.raises(ValueError):
                worker.look_at(math.nan, 0.0, 1.0)
            with pytest.raises(ValueError):
                worker.look_at(0.0, 0.0, 0.0)
            await asyncio.sleep(0.3)
            assert len(rig.actions()) == before

    asyncio.run(main())


def test_a_robot_that_vanishes_raises_a_robot_error(rig: Rig) -> None:
    robot = rig.robot
    robot.connect()
    rig.cut_off()
    with pytest.raises(RobotError):
        for _ in range(50):  # a real robot is found gone by the next call or its heartbeat
            robot.speak("Bonjour !", "fr")
            time.sleep(0.1)
    with pytest.raises(RobotError):
        robot.connect()
    assert not robot.is_connected
