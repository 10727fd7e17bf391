"""Every gesture of every shipped rhyme stays within Pepper's joint limits and speed cap."""

from __future__ import annotations

import pytest

from server.paths import RHYMES_DIR
from server.rhymes import Gesture, load_library
from server.robot.joints import JOINT_LIMITS, NEUTRAL_POSTURE, speed_cap
from server.robot.naoqi_motion import plan_gesture

TOL = 1e-6


def shipped_gestures() -> list[tuple[str, Gesture]]:
    library = load_library(RHYMES_DIR)
    assert not library.errors, library.errors
    found = [(f"pose {pid}", pose.gesture) for pid, pose in library.poses.items()]
    for rid, rhyme in library.rhymes.items():
        for i, line in enumerate(rhyme.lines):
            found.append((f"{rid} line {i + 1}", library.gesture_for(line)))
    return found


GESTURES = shipped_gestures()


@pytest.mark.parametrize(("where", "gesture"), GESTURES, ids=[w for w, _ in GESTURES])
def test_the_gesture_is_within_limits_and_under_the_speed_cap(where: str, gesture: Gesture) -> None:
    prev_t, prev = 0.0, dict(NEUTRAL_POSTURE)
    for kf in gesture.keyframes:
        for joint, value in kf.angles.items():
            low, high = JOINT_LIMITS[joint]
            assert low - TOL <= value <= high + TOL, f"{where}: {joint} = {value}"
            speed = abs(value - prev[joint]) / (kf.t - prev_t)
            assert speed <= speed_cap(joint) + TOL, f"{where}: {joint} at {speed:.2f}/s"
        prev_t, prev = kf.t, {**prev, **kf.angles}


@pytest.mark.parametrize(("where", "gesture"), GESTURES, ids=[w for w, _ in GESTURES])
@pytest.mark.parametrize("speed", [1.0, 0.5])
def test_the_robot_plays_it_as_authored_only_slower(
    where: str, gesture: Gesture, speed: float
) -> None:
    plan = plan_gesture(gesture, speed)
    authored = [kf.t / speed for kf in gesture.keyframes]
    for joint, angles, times in zip(plan.names, plan.angles, plan.times, strict=True):
        assert angles == pytest.approx([kf.angles[joint] for kf in gesture.keyframes]), where
        assert times == pytest.approx(authored, abs=1e-3), where  # no stretching needed


def test_every_shipped_rhyme_has_gestures() -> None:
    assert len(GESTURES) > len(load_library(RHYMES_DIR).poses)
