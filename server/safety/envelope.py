"""The robot's envelope: Pepper's arm and head joints (limits, the neutral posture, the
gesture speed cap) and the bounds of a base turn.

Limits are the robot's URDF values (../shared/notes/naoqi.md), in radians (hands: 0 closed,
1 open). Every gesture a rhyme ships is checked against them before it can reach a robot.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Mapping, Sequence

logger = logging.getLogger(__name__)

JOINT_LIMITS: dict[str, tuple[float, float]] = {
    "HeadYaw": (-2.0857, 2.0857),
    "HeadPitch": (-0.7069, 0.6370),
    "LShoulderPitch": (-2.0857, 2.0857),
    "RShoulderPitch": (-2.0857, 2.0857),
    "LShoulderRoll": (0.0087, 1.5621),
    "RShoulderRoll": (-1.5621, -0.0087),
    "LElbowYaw": (-2.0857, 2.0857),
    "RElbowYaw": (-2.0857, 2.0857),
    "LElbowRoll": (-1.5621, -0.0087),
    "RElbowRoll": (0.0087, 1.5621),
    "LWristYaw": (-1.8239, 1.8239),
    "RWristYaw": (-1.8239, 1.8239),
    "LHand": (0.0, 1.0),
    "RHand": (0.0, 1.0),
    "HipRoll": (-0.5149, 0.5149),
    "HipPitch": (-1.0385, 1.0385),
    "KneePitch": (-0.5149, 0.5149),
}

# Arms down, elbows slightly bent, palms in: where every gesture starts and `rest()` returns.
NEUTRAL_POSTURE: dict[str, float] = {
    "HeadYaw": 0.0,
    "HeadPitch": -0.1,
    "LShoulderPitch": 1.55,
    "RShoulderPitch": 1.55,
    "LShoulderRoll": 0.12,
    "RShoulderRoll": -0.12,
    "LElbowYaw": -1.2,
    "RElbowYaw": 1.2,
    "LElbowRoll": -0.5,
    "RElbowRoll": 0.5,
    "LWristYaw": 0.0,
    "RWristYaw": 0.0,
    "LHand": 0.3,
    "RHand": 0.3,
    "HipRoll": 0.0,
    "HipPitch": 0.0,
    "KneePitch": 0.0,
}

# Fastest joint motion a shipped gesture may ask for (rad/s, hands in fraction/s). Pepper's
# motors go several times faster; a robot arm swinging near a child's face must not.
MAX_JOINT_SPEED = 2.5
MAX_HAND_SPEED = 2.0


def speed_cap(joint: str) -> float:
    """The speed cap of one joint (rad/s, or open-fraction/s for a hand)."""
    return MAX_HAND_SPEED if joint.endswith("Hand") else MAX_JOINT_SPEED


# Rounding in a gesture file (or a conversion to radians) may put a limit a hair over.
ANGLE_TOLERANCE = 1e-6


def check_keyframes(keyframes: Sequence[tuple[float, Mapping[str, float]]]) -> None:
    """Refuse keyframes (``(t, {joint: angle})``, from the neutral posture) that name a joint
    Pepper does not have, leave its limits or move a joint faster than its speed cap: what a
    rhyme's gesture is checked against when it is loaded, and every gesture the worker is
    given, whatever the backend.

    Raises:
        ValueError: the first fault, naming the keyframe and the joint.
    """
    if not keyframes:
        raise ValueError("a gesture needs at least one keyframe")
    names = set(keyframes[0][1])
    unknown = sorted(names - set(JOINT_LIMITS))
    if unknown:
        raise ValueError(f"unknown joint(s) {', '.join(unknown)}")
    prev_t, prev = 0.0, dict(NEUTRAL_POSTURE)
    for i, (t, angles) in enumerate(keyframes):
        if set(angles) != names:
            raise ValueError(f"keyframes[{i}] names other joints than keyframes[0]")
        if not (math.isfinite(t) and t > prev_t):
            raise ValueError(f"keyframes[{i}].t must come after the previous keyframe")
        for joint, value in angles.items():
            low, high = JOINT_LIMITS[joint]
            if not low - ANGLE_TOLERANCE <= value <= high + ANGLE_TOLERANCE:
                raise ValueError(
                    f"keyframes[{i}]: {joint} = {value} is outside Pepper's limits [{low}, {high}]"
                )
            speed = abs(value - prev[joint]) / (t - prev_t)
            if speed > speed_cap(joint) + ANGLE_TOLERANCE:
                raise ValueError(
                    f"keyframes[{i}]: {joint} would move at {speed:.2f}/s, over the "
                    f"speed cap {speed_cap(joint)}/s; give it more time"
                )
        prev_t, prev = t, {**prev, **angles}


# A base turn is a rotation on the spot (never a translation), small and slow: the robot
# stands close to a child. The game also bounds the session's total (server/game/session/getters.py,
# server/safety/heading.py).
MAX_TURN_RAD = math.radians(20.0)
MAX_TURN_SPEED_RAD_S = math.radians(30.0)


def check_turn(angle_rad: float, speed_rad_s: float) -> None:
    """Refuse a base turn larger than :data:`MAX_TURN_RAD` or faster than the speed cap.

    Raises:
        ValueError: no angle, too large an angle, or a speed outside (0, cap].
    """
    if not 0.0 < abs(angle_rad) <= MAX_TURN_RAD + 1e-9:
        raise ValueError(
            f"a base turn must be within ±{math.degrees(MAX_TURN_RAD):.0f}° and not zero, "
            f"not {math.degrees(angle_rad):.1f}°"
        )
    if not 0.0 < speed_rad_s <= MAX_TURN_SPEED_RAD_S + 1e-9:
        raise ValueError(
            f"a base turn's speed must be in (0, {math.degrees(MAX_TURN_SPEED_RAD_S):.0f}°/s], "
            f"not {math.degrees(speed_rad_s):.1f}°/s"
        )


# The speed cap bounds the PEAK joint speed, not a segment's mean. ``angleInterpolation`` is
# timed and smooth, but NAOqi's documentation does not name its velocity profile: the Joint
# control page says only that these APIs "provide interpolation to have more smooth
# behavior" (doc.aldebaran.com/2-1/naoqi/motion/control-joint.html; the NAO6 developer
# guide's Joint control page says the same). We plan for an eased cubic between keyframes,
# s(u) = 3u^2 - 2u^3 (at rest at each keyframe): its speed 6u(1 - u) peaks at u = 1/2 at 1.5
# times the mean, the ~1.5x the issue measured. A minimum-jerk quintic would peak at 1.875x:
# raise this if a robot is seen to move like one.
PEAK_TO_MEAN = 1.5


def eased(u: float) -> float:
    """The fraction of a segment done at time fraction ``u`` (the profile planned for)."""
    return 3 * u * u - 2 * u * u * u


def clamp(joint: str, value: float, *, warn: bool = True) -> float:
    """``value`` brought inside the joint's limits (a warning when a target had to be).

    Args:
        joint: the joint's name.
        value: radians (hands 0..1).
        warn: log a clamped value (not for sensor readings, which stray a little).
    """
    low, high = JOINT_LIMITS[joint]
    clamped = min(max(value, low), high)
    if warn and clamped != value:
        logger.warning(
            "%s = %.3f is outside Pepper's limits: clamped to %.3f", joint, value, clamped
        )
    return clamped
