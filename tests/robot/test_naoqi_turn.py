"""Base turns and the attention sound on the NAOqi backend, against the fake Pepper over qi.

A turn is ``ALMotion.moveTo(0, 0, theta, [["MaxVelTheta", v]])``: rotation only, bounded in
angle and speed before anything is sent, and cut by the emergency stop (and a pause) like
every motion; after the stop none starts until the release.
"""

from __future__ import annotations

import asyncio
import math
import time

import pytest

pytest.importorskip("qi", reason="the qi package (pip install 'comptine[naoqi]') is not installed")
# Each test talks to a fake Pepper in a process of its own (`make test-quick` leaves them out).
pytestmark = pytest.mark.qi_process

from server.devices.errors import RobotError  # noqa: E402
from server.game.session.getters import SOUND_URL  # noqa: E402
from server.robot.worker import (  # noqa: E402
    RobotCallError,
    RobotInterrupted,
    RobotStopped,
)
from server.safety.envelope import MAX_TURN_RAD, MAX_TURN_SPEED_RAD_S  # noqa: E402
from tests.robot.fakenaoqi import FakeNaoqi, robot_for  # noqa: E402
from tests.robot.workers import running_worker  # noqa: E402

SLOW = 0.1  # rad/s: a turn long enough to be cut in the middle


def test_a_turn_is_a_rotation_on_the_spot_within_its_bounds(fake: FakeNaoqi) -> None:
    async def main() -> None:
        async with running_worker(robot_for(fake)) as worker:
            fake.clear()
            begun = time.monotonic()
            await worker.turn_base(math.radians(15), math.radians(20))
            took = time.monotonic() - begun
            (move,) = fake.calls("ALMotion.moveTo")
            x, y, theta, config = move["args"]
            assert x == 0.0 and y == 0.0, "never a translation"
            assert theta == pytest.approx(math.radians(15), abs=1e-5)
            assert dict(config) == {"MaxVelTheta": pytest.approx(math.radians(20), abs=1e-5)}
            assert fake.ends("ALMotion.moveTo")[-1]["cut"] is False
            assert took >= 0.7, "it waited for the turn (15° at 20°/s)"
            assert not fake.calls("ALMotion.moveToward")

    asyncio.run(main())


def test_a_turn_too_large_or_too_fast_is_refused_before_it_reaches_the_robot(
    fake: FakeNaoqi,
) -> None:
    async def main() -> None:
        async with running_worker(robot_for(fake)) as worker:
            fake.clear()
            with pytest.raises(RobotCallError, match="within ±20°"):
                await worker.turn_base(MAX_TURN_RAD + 0.01, 0.2)
            with pytest.raises(RobotCallError, match="speed"):
                await worker.turn_base(0.2, MAX_TURN_SPEED_RAD_S + 0.01)
            assert fake.calls("ALMotion.moveTo") == []

    asyncio.run(main())


def test_the_emergency_stop_cuts_a_turn_and_none_starts_until_the_release(
    fake: FakeNaoqi,
) -> None:
    robot = robot_for(fake)

    async def main() -> None:
        async with running_worker(robot) as worker:
            fake.clear()
            turn = asyncio.ensure_future(worker.turn_base(MAX_TURN_RAD, SLOW))  # 3.5 s
            (move,) = await asyncio.to_thread(fake.wait_call, "ALMotion.moveTo")
            assert (await asyncio.to_thread(worker.emergency_stop)).acknowledged
            with pytest.raises(RobotStopped):
                await asyncio.wait_for(turn, 2.0)
            ends = await asyncio.to_thread(fake.ends, "ALMotion.moveTo")
            assert ends and ends[-1]["cut"] is True, "the base stopped mid-turn"
            assert ends[-1]["t"] - move["t"] < 2.0, "a whole turn would take 3.5 s"
            assert fake.calls("ALMotion.stopMove") and fake.calls("ALMotion.killAll")
            # Latched: the worker refuses a turn, and so does the backend on its own.
            with pytest.raises(RobotStopped):
                await worker.turn_base(0.1, SLOW)
            with pytest.raises(RobotError, match="emergency stop"):
                robot.turn_base(0.1, SLOW)
            await asyncio.sleep(0.3)
            assert len(fake.calls("ALMotion.moveTo")) == 1, "no turn started after the stop"
            worker.release_stop()
            await asyncio.sleep(0.3)
            assert len(fake.calls("ALMotion.moveTo")) == 1, "the release moves nothing"
            await worker.turn_base(-0.1, 0.3)
            assert fake.calls("ALMotion.moveTo")[-1]["args"][2] == pytest.approx(-0.1, abs=1e-5)

    asyncio.run(main())


def test_a_pause_cuts_a_turn_too(fake: FakeNaoqi) -> None:
    async def main() -> None:
        async with running_worker(robot_for(fake)) as worker:
            fake.clear()
            turn = asyncio.ensure_future(worker.turn_base(MAX_TURN_RAD, SLOW))
            await asyncio.to_thread(fake.wait_call, "ALMotion.moveTo")
            cut = worker.interrupt()
            with pytest.raises(RobotInterrupted):
                await asyncio.wait_for(turn, 2.0)
            await asyncio.wrap_future(cut)
            await asyncio.to_thread(fake.wait_call, "ALMotion.stopMove")
            ends = await asyncio.to_thread(fake.ends, "ALMotion.moveTo")
            assert ends and ends[-1]["cut"] is True
            assert not worker.stop_latched

    asyncio.run(main())


def test_the_attention_sound_is_streamed_from_the_server(fake: FakeNaoqi) -> None:
    robot = robot_for(fake, tablet_base_url="http://10.0.0.5:8123")
    robot.connect()
    try:
        fake.clear()
        robot.play_sound(SOUND_URL, 0.8)
        (played,) = fake.calls("ALAudioPlayer.playWebStream")
        assert played["args"][0] == "http://10.0.0.5:8123/static/sounds/chime.wav"
        robot.emergency_stop()
        with pytest.raises(RobotError, match="emergency stop"):
            robot.play_sound(SOUND_URL, 0.8)
    finally:
        robot.release_stop()
        robot.disconnect()


def test_the_heading_counts_what_the_base_did_by_its_odometry(fake: FakeNaoqi) -> None:
    """Three 20° turns each paused a quarter of a second in, then a moveTo that fails: the
    heading is what the robot measured (a few degrees each), never the 20° asked, and the
    way home brings the base back to where it was set down."""

    async def main() -> None:
        async with running_worker(robot_for(fake)) as worker:
            await worker.rest()  # awake
            for i in range(3):
                turn = asyncio.ensure_future(worker.turn_base(-MAX_TURN_RAD, SLOW * 2))
                await asyncio.to_thread(fake.wait_call, "ALMotion.moveTo", 10.0, i + 1)
                await asyncio.sleep(0.25)
                await asyncio.wrap_future(worker.interrupt())
                with pytest.raises(RobotInterrupted):
                    await turn
                # The cut's own stopMove is in before the next turn (late, it would end it).
                await asyncio.to_thread(fake.wait_call, "ALMotion.stopMove", 10.0, i + 1)
            made = worker.heading_rad
            assert made is not None
            # 0.2 rad/s for about 0.25 s each time: some 3° each, nowhere near 3 x 20°.
            assert math.radians(-15) < made < 0.0, math.degrees(made)
            fake.fail("ALMotion.moveTo", "the base is blocked")
            with pytest.raises(RobotCallError, match="blocked"):
                await worker.turn_base(-MAX_TURN_RAD, SLOW * 2)
            assert worker.heading_rad == pytest.approx(made, abs=1e-3), "nothing turned"
            fake.fail("ALMotion.moveTo", "")
            await worker.turn_home(MAX_TURN_SPEED_RAD_S)
            assert worker.heading_rad == pytest.approx(0.0, abs=math.radians(1))

    asyncio.run(main())
