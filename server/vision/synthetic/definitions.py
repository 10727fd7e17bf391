"""Each static pose's definition as a test on a 3D body: what counts, in code.

``rhymes/poses.yaml`` says in words what counts for each pose (its ``definition``); this
module says the same thing as a predicate on the synthetic body's joints (body frame,
metres: x to the person's left, y up, z forward), and :mod:`.generators` gives each pose's
generator its predicate. The generator uses the predicates both ways: a pose sample must satisfy its own definition, and a negative sample (standing, one
arm up, a T, ...) is redrawn while it satisfies *any* definition, so `none` never learns
a legitimate variant of a pose. The margins below are therefore the boundary between a
pose and `none`, chosen from what a therapist would accept, not from any recording.

Each test also has a *loose* form (``loose=True``: wider margins) for the random negative
families: a random arm configuration stands for "clearly no pose", while the near misses
(one arm up, a T, a salute) have families of their own drawn right up to the boundary.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from server.vision.skeleton import Joint
from server.vision.synthetic.body import LEFT, RIGHT, Body, Vec

HeadPoints = dict[str, Vec]


@dataclass(frozen=True)
class Arm:
    """One arm's joints in the body frame, and its side (RIGHT -1, LEFT +1)."""

    side: int
    shoulder: Vec
    elbow: Vec
    wrist: Vec

    @property
    def bend_deg(self) -> float:
        """How far the elbow is bent: 0 straight, 90 a right angle."""
        u = self.elbow - self.shoulder
        f = self.wrist - self.elbow
        c = float(np.dot(u, f) / max(np.linalg.norm(u) * np.linalg.norm(f), 1e-9))
        return math.degrees(math.acos(max(-1.0, min(1.0, c))))

    @property
    def reach(self) -> float:
        """Shoulder to wrist distance."""
        return float(np.linalg.norm(self.wrist - self.shoulder))


def arms_of(joints: Vec) -> tuple[Arm, Arm]:
    """The right and left arm of 18 COCO joints in the body frame."""
    return (
        Arm(
            RIGHT,
            joints[Joint.RIGHT_SHOULDER],
            joints[Joint.RIGHT_ELBOW],
            joints[Joint.RIGHT_WRIST],
        ),
        Arm(LEFT, joints[Joint.LEFT_SHOULDER], joints[Joint.LEFT_ELBOW], joints[Joint.LEFT_WRIST]),
    )


def _dist(a: Vec, b: Vec) -> float:
    return float(np.linalg.norm(a - b))


# ----- per arm ---------------------------------------------------------------------------
def arm_up(body: Body, hp: HeadPoints, arm: Arm, loose: bool = False) -> bool:
    """Raised high: wrist above the brow, elbow above the shoulder, the arm within 60 degrees
    of vertical (straight up, or open in a V / Y)."""
    v = arm.wrist - arm.shoulder
    from_vertical = math.degrees(math.atan2(math.hypot(v[0], v[2]), v[1]))
    if loose:
        return bool(arm.wrist[1] > hp["nose"][1] - 0.03 * body.height and from_vertical <= 72)
    return bool(
        arm.wrist[1] > hp["forehead"][1] and arm.elbow[1] > arm.shoulder[1] and from_vertical <= 60
    )


def arm_on_head(body: Body, hp: HeadPoints, arm: Arm, loose: bool = False) -> bool:
    """The hand on the head: wrist within about a head's height of its top, above the nose."""
    reach = (1.5 if loose else 1.1) * body.head_height
    return bool(_dist(arm.wrist, hp["top"]) < reach and arm.wrist[1] > hp["nose"][1])


def arm_on_shoulder(body: Body, hp: HeadPoints, arm: Arm, loose: bool = False) -> bool:
    """The hand on its own shoulder: wrist near it, the elbow bent and down (at least a
    third of the upper arm's length under the shoulder)."""
    del hp
    if loose:
        return _dist(arm.wrist, arm.shoulder) < 0.16 * body.height
    return bool(
        _dist(arm.wrist, arm.shoulder) < 0.12 * body.height
        and arm.elbow[1] < arm.shoulder[1] - body.upper_arm / 3.0
        and arm.bend_deg > 100
    )


def arm_forward(body: Body, hp: HeadPoints, arm: Arm, loose: bool = False) -> bool:
    """Stretched forward: the wrist well in front of the shoulder, within about 35 degrees of
    horizontal and of straight ahead, the elbow straight or a little bent (under 50
    degrees). Arms rounded further, elbows out as in a hug, are not arms forward: seen from
    the front their elbows out and hands in look like hands on the hips or on the head."""
    del body, hp
    v = arm.wrist - arm.shoulder
    ahead = float(v[2])
    share, angle, bend = (0.35, 60.0, 90.0) if loose else (0.6, 40.0, 50.0)
    return bool(
        ahead > share * arm.reach
        and abs(float(v[1])) < math.tan(math.radians(angle)) * ahead
        and arm.bend_deg < bend
    )


def arm_across(body: Body, hp: HeadPoints, arm: Arm, loose: bool = False) -> bool:
    """The forearm across the trunk: wrist past the midline to the other side, in front of
    the body, between the collarbones and the belly."""
    del hp
    h = body.height
    w = arm.wrist
    past, low, high = (0.04, -0.36, 0.08) if loose else (-0.005, -0.30, 0.03)
    return bool(arm.side * w[0] < past * h and low * h < w[1] < high * h and w[2] > 0.0)


def arm_on_hip(body: Body, hp: HeadPoints, arm: Arm, loose: bool = False) -> bool:
    """The hand at the side of the waist or hip, the elbow bent out or back (not hanging)."""
    del hp
    h = body.height
    w = body.to_pelvis(arm.wrist)  # the waist turns with the pelvis, not the shoulders
    hip_y = -body.torso
    lateral = arm.side * w[0]
    m = 0.04 if loose else 0.0
    return bool(
        hip_y + (0.03 - m) * h < w[1] < hip_y + (0.18 + m) * h
        and (0.075 - m) * h < lateral < (0.22 + m) * h
        and abs(w[2]) < (0.10 + m) * h
        and arm.bend_deg > (20 if loose else 35)
    )


def hand_at_lips(body: Body, hp: HeadPoints, arm: Arm, loose: bool = False) -> bool:
    """A finger on the lips: the wrist a hand's length (or less) under or beside the mouth."""
    h = body.height
    reach = (0.18 if loose else 0.14) * h
    return bool(_dist(arm.wrist, hp["mouth"]) < reach and arm.wrist[1] < hp["mouth"][1] + 0.02 * h)


ArmTest = Callable[[Body, HeadPoints, Arm, bool], bool]
PoseTest = Callable[[Body, HeadPoints, Vec, bool], bool]


def both(test: ArmTest) -> PoseTest:
    """The pose test 'both arms pass ``test``'."""

    def pose(body: Body, hp: HeadPoints, joints: Vec, loose: bool = False) -> bool:
        return all(test(body, hp, arm, loose) for arm in arms_of(joints))

    return pose


def finger_on_lips(body: Body, hp: HeadPoints, joints: Vec, loose: bool = False) -> bool:
    """One finger on the lips, the other arm not raised (``loose``: either hand near the lips)."""
    right, left = arms_of(joints)
    if loose:
        return hand_at_lips(body, hp, right, True) or hand_at_lips(body, hp, left, True)
    # One hand is enough; the other must not be making another pose (e.g. raised).
    return (hand_at_lips(body, hp, right) and not arm_up(body, hp, left)) or (
        hand_at_lips(body, hp, left) and not arm_up(body, hp, right)
    )
