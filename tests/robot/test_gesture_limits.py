"""Every gesture of every shipped rhyme, as written and timed to its words, stays within Pepper's joint limits and speed cap.

The cap bounds the peak joint speed on the robot: the plan sent to ``angleInterpolation``
stretches any segment whose eased peak (1.5x its mean, see
:data:`server.robot.backends.naoqi.motion.PEAK_TO_MEAN`) would pass it.
"""

from __future__ import annotations

import pytest

from server.library.gestures import Gesture, Keyframe
from server.library.loading import load_library
from server.paths import RHYMES_DIR
from server.robot.backends.naoqi.motion import MotionPlan, plan_gesture
from server.safety.envelope import JOINT_LIMITS, NEUTRAL_POSTURE, eased, speed_cap

TOL = 1e-6


def shipped_gestures() -> list[tuple[str, Gesture]]:
    library = load_library(RHYMES_DIR)
    assert not library.errors, library.errors
    found = [(f"pose {pid}", pose.gesture) for pid, pose in library.poses.items()]
    for rid, rhyme in library.rhymes.items():
        for i, line in enumerate(rhyme.lines):
            found.append((f"{rid} line {i + 1}", library.gesture_for(line)))
            # and as the robot plays it, timed to the words
            found.append((f"{rid} line {i + 1} timed", library.timed_line(rhyme, line).gesture))
    return found


GESTURES = shipped_gestures()


def peak_speeds(plan: MotionPlan, start: dict[str, float], steps: int = 200) -> dict[str, float]:
    """Each joint's fastest speed along the plan, sampled on the eased profile."""
    peaks: dict[str, float] = {}
    for joint, angles, times in zip(plan.names, plan.angles, plan.times, strict=True):
        here, t0, peak = start[joint], 0.0, 0.0
        for angle, t in zip(angles, times, strict=True):
            dt = (t - t0) / steps
            for k in range(steps):
                step = (eased((k + 1) / steps) - eased(k / steps)) * (angle - here)
                peak = max(peak, abs(step) / dt)
            here, t0 = angle, t
        peaks[joint] = peak
    return peaks


@pytest.mark.parametrize(("where", "gesture"), GESTURES, ids=[w for w, _ in GESTURES])
def test_the_gesture_is_within_limits_and_its_mean_speed_under_the_cap(
    where: str, gesture: Gesture
) -> None:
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
def test_the_robot_plays_it_as_authored_only_slower_and_never_past_the_cap(
    where: str, gesture: Gesture, speed: float
) -> None:
    plan = plan_gesture(gesture, speed)
    authored = [kf.t / speed for kf in gesture.keyframes]
    for joint, angles, times in zip(plan.names, plan.angles, plan.times, strict=True):
        assert angles == pytest.approx([kf.angles[joint] for kf in gesture.keyframes]), where
        assert all(t >= a - 1e-3 for t, a in zip(times, authored, strict=True)), where
        if speed == 0.5:
            assert times == pytest.approx(authored, abs=1e-3), where  # slow: no stretching
    for joint, peak in peak_speeds(plan, NEUTRAL_POSTURE).items():
        assert peak <= speed_cap(joint) * (1 + 1e-3), f"{where}: {joint} peaks at {peak:.2f}/s"


def test_a_gesture_whose_peak_would_pass_the_cap_is_stretched_to_it() -> None:
    # 2.55 rad in 1.2 s: a mean of 2.1 rad/s is under the 2.5 cap, the eased peak (3.2) is not.
    fast = Gesture.model_construct(
        keyframes=[Keyframe.model_construct(t=1.2, angles={"LShoulderPitch": -1.0})]
    )
    cap = speed_cap("LShoulderPitch")
    assert 2.55 / 1.2 < cap < 1.5 * 2.55 / 1.2
    plan = plan_gesture(fast, 1.0)
    assert plan.times[0][0] == pytest.approx(1.5 * 2.55 / cap, abs=1e-3)
    peak = peak_speeds(plan, NEUTRAL_POSTURE)["LShoulderPitch"]
    assert peak == pytest.approx(cap, rel=1e-3)


def test_every_shipped_rhyme_has_gestures() -> None:
    assert len(GESTURES) > len(load_library(RHYMES_DIR).poses)
