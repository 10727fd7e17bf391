"""The head follower: the right direction, no jitter, and no oscillation with a camera that turns.

A closed loop without a robot: the camera sees the child from where the simulated head is
(:class:`HeadGlide` at the asked speed, or slower, lagging behind, as a real head may).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from server.game.head.head_follow import FOLLOW_SPEED, HeadFollower, camera_view, face_point
from server.robot.head import NEUTRAL_HEAD, HeadGlide, HeadPose
from server.safety.envelope import JOINT_LIMITS
from server.vision.skeleton import Joint, Skeleton
from tests.robot.faces import SIZE, face_at, seen_from

FPS = 15.0


def test_the_image_s_right_is_the_robot_s_right_and_below_centre_is_down() -> None:
    view = camera_view("webcam")
    assert not view.moves_with_head and math.degrees(view.hfov_rad) == pytest.approx(60.0)
    yaw, pitch = view.angles(640.0, 240.0, SIZE)  # the right edge, half the field of view
    assert yaw == pytest.approx(-math.radians(30.0)) and pitch == 0.0
    yaw, pitch = view.angles(320.0, 480.0, SIZE)
    assert yaw == 0.0 and pitch > 0.0  # look down
    pepper = camera_view("naoqi")
    assert pepper.moves_with_head and math.degrees(pepper.hfov_rad) == pytest.approx(57.2)
    assert math.degrees(camera_view("naoqi", 50.0).hfov_rad) == pytest.approx(50.0)


def test_the_face_is_the_nose_else_the_eyes_else_the_ears_else_the_neck() -> None:
    kp = np.zeros((18, 3), np.float32)
    kp[Joint.NECK] = (100, 200, 0.9)
    assert face_point(Skeleton(kp.copy())) == (100, 200)
    kp[Joint.RIGHT_EAR], kp[Joint.LEFT_EAR] = (90, 150, 0.9), (130, 150, 0.9)
    assert face_point(Skeleton(kp.copy())) == (110, 150)
    kp[Joint.RIGHT_EYE], kp[Joint.LEFT_EYE] = (100, 140, 0.9), (116, 140, 0.9)
    assert face_point(Skeleton(kp.copy())) == (108, 140)
    kp[Joint.NOSE] = (107, 150, 0.9)
    assert face_point(Skeleton(kp.copy())) == (107, 150)
    assert face_point(Skeleton(np.zeros((18, 3), np.float32))) is None


def test_a_fidgeting_child_does_not_jitter_the_head() -> None:
    follower = HeadFollower(camera_view("webcam"))
    rng = np.random.default_rng(3)
    x, y = seen_from(follower.view, 0.3, 0.05)
    commands = []
    for i in range(int(20 * FPS)):  # 20 s of a child swaying +-8 px around one place
        t = i / FPS
        sk = face_at(x + rng.uniform(-8, 8), y + rng.uniform(-8, 8))
        target = follower.update(sk, SIZE, t, t)
        if target is not None:
            commands.append(target)
    assert len(commands) == 1  # one turn to the child, then still
    assert commands[0].yaw == pytest.approx(0.3, abs=0.03)
    assert follower.update(None, SIZE, 21.0, 21.0) is None  # out of view: the head stays


def test_targets_stay_within_the_limits_and_come_at_most_five_times_a_second() -> None:
    follower = HeadFollower(camera_view("webcam", 170.0))  # a fish-eye: angles up to 85 deg
    times = []
    for i in range(int(10 * FPS)):
        t = i / FPS
        x = 0.0 if (i // 8) % 2 else 640.0  # the child jumps from edge to edge
        target = follower.update(face_at(x, 479.0), SIZE, t, t)
        if target is not None:
            times.append(t)
            assert JOINT_LIMITS["HeadYaw"][0] <= target.yaw <= JOINT_LIMITS["HeadYaw"][1]
            assert JOINT_LIMITS["HeadPitch"][0] <= target.pitch <= JOINT_LIMITS["HeadPitch"][1]
    assert len(times) > 5
    assert min(b - a for a, b in zip(times, times[1:], strict=False)) >= 0.2 - 1e-9


@pytest.mark.parametrize("lag", [1.0, 1.6])  # the head as modelled, or 60 % slower
def test_with_the_camera_on_the_head_the_head_settles_on_the_child_without_oscillating(
    lag: float,
) -> None:
    follower = HeadFollower(camera_view("naoqi"))
    follower.reset(NEUTRAL_HEAD, 0.0)
    head = HeadGlide.still(NEUTRAL_HEAD)
    yaws = []
    for i in range(int(8 * FPS)):
        t = i / FPS
        # At the edge of the frame, then the child walks further left, out of the first view.
        child = HeadPose(0.45, 0.2) if t < 3.0 else HeadPose(0.8, 0.2)
        now = head.at(t)
        x, y = seen_from(follower.view, child.yaw - now.yaw, child.pitch - now.pitch)
        if not 0 <= x <= SIZE[0]:
            continue  # out of the frame
        target = follower.update(face_at(x, y), SIZE, t, t)
        if target is not None:
            head = HeadGlide.towards(now, target, t, FOLLOW_SPEED / lag)
            yaws.append(target.yaw)
    assert head.target.distance(child) < 0.07  # settled on the child
    assert all(b >= a for a, b in zip(yaws, yaws[1:], strict=False))  # never turned back
    assert max(yaws) <= child.yaw + 0.07  # no overshoot
    assert len(yaws) <= 6
