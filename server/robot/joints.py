"""Pepper's arm and head joints: limits, the neutral posture and the gesture speed cap.

Limits are the robot's URDF values (../shared/notes/naoqi.md), in radians (hands: 0 closed,
1 open). Every gesture a rhyme ships is checked against them before it can reach a robot.
"""

from __future__ import annotations

import logging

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
