"""Pepper's head following a child over qi: within limits and the speed cap, stopped by the stop.

The fake Pepper (tests/robot/fake_naoqi.py) records every ``ALMotion.setAngles``; the head
camera turns with the head, so each frame here shows the child where the fake's head last
went (a closed loop through the real follower, worker and backend).
"""

from __future__ import annotations

import asyncio
import time
from typing import Any

import pytest

pytest.importorskip("qi", reason="the qi package (pip install 'comptine[naoqi]') is not installed")
# Each test talks to a fake Pepper in a process of its own (`make test-quick` leaves them out).
pytestmark = pytest.mark.qi_process

from server.devices.errors import RobotError  # noqa: E402
from server.game.head.gaze import GazeDirector  # noqa: E402
from server.game.head.head_follow import HeadFollower, camera_view  # noqa: E402
from server.robot.head import HEAD_MOTOR_SPEED  # noqa: E402
from server.robot.worker import RobotStopped, RobotWorker  # noqa: E402
from server.safety.envelope import JOINT_LIMITS, MAX_JOINT_SPEED  # noqa: E402
from server.vision.observation import PoseObservation  # noqa: E402
from tests.robot.faces import SIZE, face_at, seen_from  # noqa: E402
from tests.robot.fakenaoqi import FakeNaoqi, robot_for  # noqa: E402
from tests.robot.workers import until  # noqa: E402
from tests.snapshots import snapshot  # noqa: E402

TOL = 1e-4  # qi.Float is 32-bit
CHILD = (0.5, 0.15)  # where the child is from the robot: to its left, a little below
RESPOND = snapshot(status="running", phase="respond", stop_latched=False)


def head_moves(fake: FakeNaoqi) -> list[list[Any]]:
    return [c["args"] for c in fake.calls("ALMotion.setAngles")]


def head_now(fake: FakeNaoqi) -> tuple[float, float]:
    """Where the head is: each setAngles moves each joint straight to its target at the
    fraction of its top speed it asked (the fake's own record keeps the instant only)."""
    head = {"HeadYaw": 0.0, "HeadPitch": -0.1}
    calls = fake.calls("ALMotion.setAngles")
    ends = [c["t"] for c in calls[1:]] + [time.time()]
    for call, end in zip(calls, ends, strict=False):  # no call yet: the neutral head
        names, angles, fraction = call["args"]
        for joint, target in zip(names, angles, strict=True):
            step = fraction * HEAD_MOTOR_SPEED[joint] * (end - call["t"])
            gap = target - head[joint]
            head[joint] += max(-step, min(step, gap))
    return head["HeadYaw"], head["HeadPitch"]


def frame(fake: FakeNaoqi, child: tuple[float, float] = CHILD) -> PoseObservation:
    """One camera frame: the child as Pepper's head camera sees them from the head's angle."""
    yaw, pitch = head_now(fake)
    view = camera_view("naoqi")
    x, y = seen_from(view, child[0] - yaw, child[1] - pitch)
    return PoseObservation(time.monotonic(), True, face_at(x, y), None, image_size=SIZE)


def test_the_head_turns_to_the_child_within_limits_and_cap_and_the_stop_stops_it(
    fake: FakeNaoqi,
) -> None:
    robot = robot_for(fake)

    async def main() -> None:
        worker = RobotWorker(robot, poll_s=0.1)
        worker.start()
        director = GazeDirector(worker, HeadFollower(camera_view("naoqi")))
        try:
            await until(lambda: worker.is_connected)
            await worker.rest()  # awake and at rest, as a session's greeting leaves it
            director.follow_state(RESPOND)
            for _ in range(45):  # three seconds at 15 fps
                director.observe(await asyncio.to_thread(frame, fake))
                await asyncio.sleep(1 / 15)
            moves = head_moves(fake)
            assert moves, "the head never moved"
            for names, (yaw, pitch), fraction in moves:
                assert names == ["HeadYaw", "HeadPitch"]
                low, high = JOINT_LIMITS["HeadYaw"]
                assert low - TOL <= yaw <= high + TOL
                low, high = JOINT_LIMITS["HeadPitch"]
                assert low - TOL <= pitch <= high + TOL
                assert fraction * max(HEAD_MOTOR_SPEED.values()) <= MAX_JOINT_SPEED + TOL
            # It ends facing the child, having turned their way without overshooting.
            yaws = [m[1][0] for m in moves]
            assert yaws[-1] == pytest.approx(CHILD[0], abs=0.08)
            assert max(yaws) <= CHILD[0] + 0.08
            assert moves[-1][1][1] == pytest.approx(CHILD[1], abs=0.08)

            # The child moves away to the right; the stop is pressed as the head turns.
            away = (-0.6, 0.15)
            director.observe(await asyncio.to_thread(frame, fake, away))
            report = await asyncio.to_thread(worker.emergency_stop)
            assert report.acknowledged
            count = len(head_moves(fake))
            assert fake.calls("ALMotion.killAll")
            for _ in range(15):  # the camera goes on seeing the child: nothing moves the head
                director.observe(await asyncio.to_thread(frame, fake, away))
                await asyncio.sleep(1 / 15)
            with pytest.raises(RobotStopped):
                worker.look_at(-0.6, 0.15, 1.0)
            with pytest.raises(RobotError, match="emergency stop"):
                robot.look_at(-0.6, 0.15, 1.0)  # past the worker: the backend refuses too
            assert len(head_moves(fake)) == count
            worker.release_stop()
            await worker.look_at(-0.6, 0.15, 1.0)  # after the release, a target goes again
            assert head_moves(fake)[-1][1] == pytest.approx([-0.6, 0.15], abs=TOL)
        finally:
            await asyncio.to_thread(worker.stop, 30.0)

    asyncio.run(main())
