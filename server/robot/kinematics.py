"""Forward kinematics of Pepper's arms, for pictograms and the on-screen robot figure.

Robot frame: x forward (towards the child), y to the robot's left, z up, metres, origin
between the shoulders. The chain of each arm (NAOqi's): ShoulderPitch about y, ShoulderRoll
about z, ElbowYaw about the upper arm's axis (x), ElbowRoll about z, then the forearm along x.
At zero the arm points forward; ShoulderPitch +pi/2 is down, -pi/2 up. The dashboard's
JavaScript figure uses the same formulas, so a pictogram and the moving robot agree.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Mapping

from server.safety.envelope import NEUTRAL_POSTURE

logger = logging.getLogger(__name__)

Vec3 = tuple[float, float, float]

SHOULDER_HALF_WIDTH = 0.15
UPPER_ARM = 0.18
FOREARM = 0.22  # elbow to the middle of the hand
HEAD_CENTRE: Vec3 = (0.0, 0.0, 0.21)
HEAD_RADIUS = 0.11
HIP_HALF_WIDTH = 0.1
HIP_Z = -0.42


def _rot_x(v: Vec3, a: float) -> Vec3:
    c, s = math.cos(a), math.sin(a)
    return (v[0], c * v[1] - s * v[2], s * v[1] + c * v[2])


def _rot_y(v: Vec3, a: float) -> Vec3:
    c, s = math.cos(a), math.sin(a)
    return (c * v[0] + s * v[2], v[1], -s * v[0] + c * v[2])


def _rot_z(v: Vec3, a: float) -> Vec3:
    c, s = math.cos(a), math.sin(a)
    return (c * v[0] - s * v[1], s * v[0] + c * v[1], v[2])


def _add(a: Vec3, b: Vec3) -> Vec3:
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


def arm_points(angles: Mapping[str, float], side: str) -> tuple[Vec3, Vec3, Vec3]:
    """Shoulder, elbow and hand positions of one arm.

    Args:
        angles: joint name -> radians; a missing joint takes its neutral value.
        side: "L" or "R".

    Returns:
        (shoulder, elbow, hand) in the robot frame, metres.

    Raises:
        ValueError: side is neither "L" nor "R".
    """
    if side not in ("L", "R"):
        raise ValueError(f"side must be 'L' or 'R', not {side!r}")

    def angle(name: str) -> float:
        key = side + name
        return float(angles.get(key, NEUTRAL_POSTURE[key]))

    pitch, roll = angle("ShoulderPitch"), angle("ShoulderRoll")
    yaw, elbow = angle("ElbowYaw"), angle("ElbowRoll")
    shoulder: Vec3 = (0.0, SHOULDER_HALF_WIDTH if side == "L" else -SHOULDER_HALF_WIDTH, 0.0)

    def to_world(v: Vec3) -> Vec3:
        return _rot_y(_rot_z(v, roll), pitch)

    elbow_pos = _add(shoulder, to_world((UPPER_ARM, 0.0, 0.0)))
    forearm = _rot_x(_rot_z((FOREARM, 0.0, 0.0), elbow), yaw)
    hand = _add(elbow_pos, to_world(forearm))
    return shoulder, elbow_pos, hand


def project_front(p: Vec3, turn: float = 0.0) -> tuple[float, float, float]:
    """Where a point appears to a child facing the robot: (right, up, depth) in metres.

    The robot's left is the viewer's right; depth grows towards the viewer. ``turn``
    rotates the figure about the vertical axis first (radians; positive turns its front
    towards the viewer's right), so a drawing can show arms that point at the viewer.
    """
    x, y, z = _rot_z(p, turn)
    return (y, z, x)
