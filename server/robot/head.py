"""The robot's head as a target: limits, the speed asked of a head motion, its time course.

``look_at(yaw, pitch, speed)`` (server/robot/backends/base.py) takes radians and a peak speed in rad/s.
Every backend brings the target inside the head's joint limits (server/safety/envelope.py) and
the speed under :data:`~server.safety.envelope.MAX_JOINT_SPEED`, with the helpers here:

- NAOqi's ``ALMotion.setAngles`` limits each joint to ``fractionMaxSpeed`` times that joint's
  own top speed (its velocity limit, :data:`HEAD_MOTOR_SPEED`), so one fraction computed
  against the faster head motor keeps both joints at or under the asked speed
  (:func:`fraction_max_speed`). It is a reactive call: a new target replaces the old one
  smoothly, which is what a follower sending a target several times a second needs.
- The simulated robot and the follower model the motion as :class:`HeadGlide`: the eased
  profile the pages draw (pepper.js and server/robot/backends/naoqi/motion.py share it), lasting long
  enough that its peak speed (:data:`~server.robot.backends.naoqi.motion.PEAK_TO_MEAN` times the mean)
  stays at the asked speed.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass

from server.safety.envelope import MAX_JOINT_SPEED, NEUTRAL_POSTURE, PEAK_TO_MEAN, clamp, eased

logger = logging.getLogger(__name__)

HEAD_JOINTS = ("HeadYaw", "HeadPitch")
# The head motors' own top speeds (rad/s): Pepper's URDF velocity limits, what NAOqi's
# fractionMaxSpeed is a fraction of.
HEAD_MOTOR_SPEED = {"HeadYaw": 7.33998, "HeadPitch": 9.22756}


@dataclass(frozen=True)
class HeadPose:
    """Head angles (radians): yaw positive turns left, pitch positive looks down (NAOqi's)."""

    yaw: float
    pitch: float

    def clamped(self) -> HeadPose:
        """The pose brought inside the head's joint limits (a warning when it had to be)."""
        return HeadPose(clamp("HeadYaw", self.yaw), clamp("HeadPitch", self.pitch))

    def distance(self, other: HeadPose) -> float:
        """The larger of the two joints' differences (radians)."""
        return max(abs(self.yaw - other.yaw), abs(self.pitch - other.pitch))


NEUTRAL_HEAD = HeadPose(NEUTRAL_POSTURE["HeadYaw"], NEUTRAL_POSTURE["HeadPitch"])


def head_speed(speed: float) -> float:
    """The peak speed a head motion may use: ``speed`` rad/s, at most the speed cap.

    Raises:
        ValueError: speed is not a positive number.
    """
    if not math.isfinite(speed) or speed <= 0.0:
        raise ValueError(f"head speed must be a positive number of rad/s, not {speed}")
    return min(speed, MAX_JOINT_SPEED)


def fraction_max_speed(speed: float) -> float:
    """NAOqi's ``fractionMaxSpeed`` that keeps both head joints at or under ``speed`` rad/s."""
    return head_speed(speed) / max(HEAD_MOTOR_SPEED.values())


def check_look(yaw: float, pitch: float, speed: float) -> None:
    """Refuse a ``look_at`` that no clamping can make sense of.

    Raises:
        ValueError: an angle is not a finite number, or the speed is not positive.
    """
    if not (math.isfinite(yaw) and math.isfinite(pitch)):
        raise ValueError(f"head angles must be finite numbers, not yaw={yaw}, pitch={pitch}")
    head_speed(speed)


def check_pose(yaw: float, pitch: float) -> HeadPose:
    """The target of a ``look_at``, inside the head's limits.

    Raises:
        ValueError: an angle is not a finite number.
    """
    check_look(yaw, pitch, 1.0)
    return HeadPose(yaw, pitch).clamped()


@dataclass(frozen=True)
class HeadGlide:
    """One head motion: from ``start`` at ``t0`` to ``target`` over ``duration_s``, eased."""

    start: HeadPose
    target: HeadPose
    t0: float
    duration_s: float

    @classmethod
    def towards(cls, start: HeadPose, target: HeadPose, t0: float, speed: float) -> HeadGlide:
        """The motion to ``target`` whose peak joint speed is ``speed`` rad/s (capped)."""
        duration = PEAK_TO_MEAN * start.distance(target) / head_speed(speed)
        return cls(start, target, t0, duration)

    @classmethod
    def still(cls, pose: HeadPose, t0: float = 0.0) -> HeadGlide:
        """The head resting at ``pose``."""
        return cls(pose, pose, t0, 0.0)

    def at(self, t: float) -> HeadPose:
        """Where the head is at time ``t`` (the start before ``t0``, the target after)."""
        if self.duration_s <= 0.0 or t >= self.t0 + self.duration_s:
            return self.target
        u = eased(max(0.0, (t - self.t0) / self.duration_s))
        return HeadPose(
            self.start.yaw + (self.target.yaw - self.start.yaw) * u,
            self.start.pitch + (self.target.pitch - self.start.pitch) * u,
        )
