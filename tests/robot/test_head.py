"""The head's robot call: within limits and the speed cap, latest target wins, stopped by the latch.

Against the simulated robot on a started worker, at real pace (what it does is what it
publishes: the pages draw each ``look`` event over its ``duration_s``).
"""

from __future__ import annotations

import asyncio

import pytest

from server.robot.backends.sim.robot import SimulatedRobot
from server.robot.head import HeadPose, fraction_max_speed
from server.robot.worker import RobotInterrupted, RobotStopped, RobotWorker
from server.safety.envelope import JOINT_LIMITS, MAX_JOINT_SPEED, PEAK_TO_MEAN
from tests.robot.test_worker import LONG, Actions, run, until


def looks(actions: Actions) -> list[dict[str, float]]:
    return [e for e in list(actions.events) if e["action"] == "look"]


def peak_speed(start: HeadPose, event: dict[str, float]) -> float:
    """The eased motion's peak joint speed, as the pages draw it."""
    distance = max(abs(event["yaw"] - start.yaw), abs(event["pitch"] - start.pitch))
    return PEAK_TO_MEAN * distance / event["duration_s"] if distance else 0.0


def test_head_targets_are_clamped_to_the_limits_and_never_beat_the_speed_cap() -> None:
    async def scenario(worker: RobotWorker, _robot: SimulatedRobot, actions: Actions) -> None:
        await worker.look_at(5.0, -3.0, 10.0)  # far outside the limits, 4x the cap
        await until(lambda: len(looks(actions)) == 1)
        event = looks(actions)[0]
        assert (event["yaw"], event["pitch"]) == (JOINT_LIMITS["HeadYaw"][1], -0.7069)
        # From the neutral head (yaw 0, pitch -0.1): the eased motion's peak at the cap.
        speed = peak_speed(HeadPose(0.0, -0.1), event)
        assert speed == pytest.approx(MAX_JOINT_SPEED, rel=1e-3)
        with pytest.raises(ValueError, match="positive"):
            worker.look_at(0.0, 0.0, 0.0)
        with pytest.raises(ValueError, match="finite"):
            worker.look_at(float("nan"), 0.0, 1.0)

    run(scenario)


def test_a_new_target_mid_motion_starts_from_where_the_head_is_so_the_cap_holds() -> None:
    async def scenario(worker: RobotWorker, _robot: SimulatedRobot, actions: Actions) -> None:
        await worker.look_at(1.0, -0.1, 1.0)  # 1.5 s to get there
        await asyncio.sleep(0.75)  # half-way in time: the eased profile is at 0.5
        await worker.look_at(-1.0, -0.1, 1.0)
        first, second = looks(actions)
        assert first["duration_s"] == pytest.approx(1.5)
        # 1.5 rad from where the head is (about 0.5), not 2 from the last target.
        assert second["duration_s"] == pytest.approx(1.5 * 1.5, rel=0.05)

    run(scenario)


def test_head_targets_do_not_queue_behind_each_other_the_latest_wins() -> None:
    async def scenario(worker: RobotWorker, _robot: SimulatedRobot, actions: Actions) -> None:
        speech = asyncio.ensure_future(worker.speak("Bonjour Léo, on chante ?", "fr"))
        await until(lambda: "speak" in actions.names())
        # The robot is busy speaking: twenty head targets wait, only the last one runs.
        futures = [worker.look_at(0.02 * i, 0.0, 1.0) for i in range(20)]
        await asyncio.gather(*futures)
        await speech
        assert [round(e["yaw"], 3) for e in looks(actions)] == [0.38]

    run(scenario)


def test_a_stream_of_head_targets_never_delays_a_pause() -> None:
    async def scenario(worker: RobotWorker, _robot: SimulatedRobot, actions: Actions) -> None:
        speech = asyncio.ensure_future(worker.speak(LONG, "en"))
        await until(lambda: "speak" in actions.names())
        futures = [worker.look_at(0.001 * i, 0.0, 1.0) for i in range(200)]
        await asyncio.sleep(0)
        loop = asyncio.get_running_loop()
        paused = loop.time()
        worker.interrupt()
        with pytest.raises(RobotInterrupted):
            await speech
        took = loop.time() - paused
        # One target was waiting (the latest): the pause dropped it; the others had made way.
        outcomes = await asyncio.gather(*futures, return_exceptions=True)
        assert outcomes[:-1] == [None] * 199
        assert isinstance(outcomes[-1], RobotInterrupted)
        assert took < 0.5, took  # liveness bound: the speech was cut, not said to the end
        assert looks(actions) == []

    run(scenario)


def test_the_latched_stop_refuses_head_targets_and_drops_a_waiting_one() -> None:
    async def scenario(worker: RobotWorker, robot: SimulatedRobot, actions: Actions) -> None:
        speech = asyncio.ensure_future(worker.speak(LONG, "en"))
        await until(lambda: "speak" in actions.names())
        waiting = worker.look_at(0.5, 0.0, 1.0)
        worker.emergency_stop()
        with pytest.raises(RobotStopped, match="dropped by the emergency stop"):
            await waiting
        with pytest.raises(RobotStopped):
            await speech
        with pytest.raises(RobotStopped, match="refused"):
            worker.look_at(0.5, 0.0, 1.0)
        # A call that slipped past the worker: the backend's own latch refuses it too.
        with pytest.raises(Exception, match="emergency stop"):
            robot.look_at(0.5, 0.0, 1.0)
        assert looks(actions) == []
        worker.release_stop()
        await worker.look_at(0.5, 0.0, 1.0)
        assert [e["yaw"] for e in looks(actions)] == [0.5]

    run(scenario)


def test_naoqi_fraction_keeps_both_head_motors_under_the_asked_speed() -> None:
    # setAngles moves each joint at fraction x its own top speed (HeadPitch's is the higher).
    assert fraction_max_speed(1.0) * 9.22756 == pytest.approx(1.0)
    assert fraction_max_speed(100.0) * 9.22756 == pytest.approx(MAX_JOINT_SPEED)
