"""Arm forward kinematics and two-bone inverse kinematics in the body frame.

A free arm is given by the absolute directions of its upper arm and forearm; an arm that
touches the body (head, shoulder, hip, lips) by the wrist's target and a hint of where the
elbow points, solved as a two-bone chain.
"""

from __future__ import annotations

import math

import numpy as np

from server.vision.skeleton import NUM_JOINTS, Joint
from server.vision.synthetic.body import Body, Head, Vec, head_points


def direction(side: int, elevation_deg: float, azimuth_deg: float) -> Vec:
    """A unit vector for a limb segment.

    Args:
        side: RIGHT (-1) or LEFT (+1): mirrors the lateral component.
        elevation_deg: 0 straight down, 90 horizontal, 180 straight up.
        azimuth_deg: in the horizontal plane, 0 out to the side, 90 forward, negative
            behind, over 90 across the body.
    """
    e, a = math.radians(elevation_deg), math.radians(azimuth_deg)
    return np.array([side * math.sin(e) * math.cos(a), -math.cos(e), math.sin(e) * math.sin(a)])


def frontal_up(side: int, out_deg: float, forward_deg: float) -> Vec:
    """A unit vector pointing up, tilted outward (negative: toward the midline) and forward."""
    o, f = math.radians(out_deg), math.radians(forward_deg)
    v = np.array([side * math.sin(o) * math.cos(f), math.cos(o) * math.cos(f), math.sin(f)])
    return np.asarray(v / np.linalg.norm(v), dtype=np.float64)


def frontal_down(side: int, out_deg: float, forward_deg: float) -> Vec:
    """A unit vector pointing down, tilted outward (negative: toward the midline) and forward."""
    o, f = math.radians(out_deg), math.radians(forward_deg)
    v = np.array([side * math.sin(o) * math.cos(f), -math.cos(o) * math.cos(f), math.sin(f)])
    return np.asarray(v / np.linalg.norm(v), dtype=np.float64)


def free_arm(shoulder: Vec, upper: Vec, fore: Vec, lengths: tuple[float, float]) -> tuple[Vec, Vec]:
    """Elbow and wrist of an arm from its two segment directions."""
    elbow = shoulder + lengths[0] * upper
    return elbow, elbow + lengths[1] * fore


def reach(shoulder: Vec, target: Vec, hint: Vec, lengths: tuple[float, float]) -> tuple[Vec, Vec]:
    """Two-bone IK: elbow and wrist for a wrist target, the elbow bent toward ``hint``.

    A target out of reach is pulled in along the shoulder-target line, one too close is
    pushed out, so the chain always closes.
    """
    a, b = lengths
    d_vec = target - shoulder
    d = float(np.linalg.norm(d_vec))
    lo, hi = abs(a - b) + 1e-3, a + b - 1e-3
    n = d_vec / d if d > 1e-9 else np.array([0.0, -1.0, 0.0])
    d = min(max(d, lo), hi)
    wrist = shoulder + d * n
    along = (a * a - b * b + d * d) / (2.0 * d)
    radius = math.sqrt(max(a * a - along * along, 0.0))
    perp = hint - float(np.dot(hint, n)) * n
    norm = float(np.linalg.norm(perp))
    if norm < 1e-9:
        perp = np.array([0.0, -1.0, 0.0]) - n[1] * n
        norm = float(np.linalg.norm(perp)) or 1.0
    elbow = shoulder + along * n + radius * perp / norm
    return elbow, wrist


def assemble(
    body: Body,
    head: Head,
    arms: dict[int, tuple[Vec, Vec]],
    shoulders: dict[int, Vec],
    *,
    seated: bool = False,
) -> Vec:
    """All 18 COCO joints in the body frame from the arms, shoulders and head."""
    j = np.zeros((NUM_JOINTS, 3))
    hp = head_points(body, head)
    j[Joint.NOSE] = hp["nose"]
    j[Joint.NECK] = (shoulders[-1] + shoulders[1]) / 2.0
    j[Joint.RIGHT_EYE], j[Joint.LEFT_EYE] = hp["right_eye"], hp["left_eye"]
    j[Joint.RIGHT_EAR], j[Joint.LEFT_EAR] = hp["right_ear"], hp["left_ear"]
    for side, sj, ej, wj, hj, kj, aj in (
        (-1, Joint.RIGHT_SHOULDER, Joint.RIGHT_ELBOW, Joint.RIGHT_WRIST, Joint.RIGHT_HIP,
         Joint.RIGHT_KNEE, Joint.RIGHT_ANKLE),
        (1, Joint.LEFT_SHOULDER, Joint.LEFT_ELBOW, Joint.LEFT_WRIST, Joint.LEFT_HIP,
         Joint.LEFT_KNEE, Joint.LEFT_ANKLE),
    ):  # fmt: skip
        j[sj] = shoulders[side]
        j[ej], j[wj] = arms[side]
        hip = body.hip(side)
        j[hj] = hip
        if seated:
            j[kj] = hip + np.array([0.0, 0.0, body.thigh])
            j[aj] = j[kj] + np.array([0.0, -body.shin, 0.0])
        else:
            j[kj] = hip + np.array([0.0, -body.thigh, 0.02])
            j[aj] = j[kj] + np.array([0.0, -body.shin, -0.02])
    return j
