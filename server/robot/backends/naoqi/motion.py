"""Turn rhyme gestures into ALMotion keyframes: clamped to Pepper's limits, under the speed cap.

No ``qi`` here. A gesture is authored from the neutral posture, but the robot may be
elsewhere (a gesture cut short, a stop), so each plan starts from where the arms really are
and stretches any segment whose peak joint speed (on the eased profile of
:data:`server.safety.envelope.PEAK_TO_MEAN`) would pass its cap. A slower speed (the prompt
ladder) stretches the whole gesture.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from server.library.gestures import Gesture
from server.robot.backends.base import check_speed
from server.safety.envelope import NEUTRAL_POSTURE, PEAK_TO_MEAN, clamp, speed_cap

MIN_MOVE_S = 0.4  # shortest move to a posture: no snap even for a tiny distance


@dataclass(frozen=True)
class MotionPlan:
    """Arguments of ``ALMotion.angleInterpolation(names, angles, times, True)``.

    Attributes:
        names: joints, in order.
        angles: per joint, its keyframe angles (radians; hands 0..1).
        times: per joint, the keyframe times (seconds from the start, increasing).
    """

    names: list[str]
    angles: list[list[float]]
    times: list[list[float]]

    @property
    def duration_s(self) -> float:
        """How long the motion takes."""
        return max((t[-1] for t in self.times if t), default=0.0)


def _segment_s(start: Mapping[str, float], end: Mapping[str, float], wanted_s: float) -> float:
    """The segment's duration: as authored, or longer so no joint's peak beats its cap."""
    needed = max(PEAK_TO_MEAN * abs(end[j] - start[j]) / speed_cap(j) for j in end)
    return max(wanted_s, needed)


def plan_gesture(
    gesture: Gesture, speed: float, start: Mapping[str, float] | None = None
) -> MotionPlan:
    """The keyframes of ``gesture`` at ``speed``, starting from ``start``.

    Args:
        gesture: the rhyme's keyframes (times from the start, angles from the neutral posture).
        speed: in (0, 1]; 0.5 takes twice as long.
        start: the joints' current angles (the neutral posture when unknown).

    Returns:
        The plan, every angle within limits and every joint under its speed cap.

    Raises:
        ValueError: speed is not in (0, 1].
    """
    check_speed(speed)
    names = gesture.names
    here = {j: clamp(j, (start or {}).get(j, NEUTRAL_POSTURE[j]), warn=False) for j in names}
    angles: list[list[float]] = [[] for _ in names]
    times: list[list[float]] = [[] for _ in names]
    prev_t, now = 0.0, 0.0
    for kf in gesture.keyframes:
        target = {j: clamp(j, kf.angles[j]) for j in names}
        now += _segment_s(here, target, (kf.t - prev_t) / speed)
        for i, joint in enumerate(names):
            angles[i].append(target[joint])
            times[i].append(round(now, 4))
        prev_t, here = kf.t, target
    return MotionPlan(list(names), angles, times)


def plan_move(target: Mapping[str, float], start: Mapping[str, float] | None = None) -> MotionPlan:
    """One keyframe to ``target`` (e.g. the neutral posture), under the speed cap.

    Args:
        target: joint angles to reach.
        start: the joints' current angles (the neutral posture when unknown).
    """
    names = list(target)
    here = {j: clamp(j, (start or {}).get(j, NEUTRAL_POSTURE[j]), warn=False) for j in names}
    goal = {j: clamp(j, target[j]) for j in names}
    duration = round(_segment_s(here, goal, MIN_MOVE_S), 4)
    return MotionPlan(names, [[goal[j]] for j in names], [[duration] for _ in names])
