"""Skeletons of a child whose body and way of moving the shipped model has not seen."""

from __future__ import annotations

import numpy as np

from server.vision.recognition.features import UPPER_BODY
from server.vision.skeleton import Joint, Skeleton
from server.vision.synthetic import SyntheticConfig, generate_pose

ARMS = (
    (Joint.RIGHT_SHOULDER, Joint.RIGHT_ELBOW, Joint.RIGHT_WRIST, 1.0),
    (Joint.LEFT_SHOULDER, Joint.LEFT_ELBOW, Joint.LEFT_WRIST, -1.0),
)


def unusual(sk: Skeleton, angle_deg: float = 25.0, forearm: float = 0.7) -> Skeleton:
    """The same pose made with short forearms and arms held lower (rotated toward the hips)."""
    kp = sk.keypoints.copy()
    for shoulder, elbow, wrist, sign in ARMS:
        s, e, w = kp[shoulder, :2], kp[elbow, :2].copy(), kp[wrist, :2].copy()
        w = e + forearm * (w - e)
        a = np.deg2rad(angle_deg) * sign
        rot = np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]], dtype=np.float32)
        kp[elbow, :2] = s + rot @ (e - s)
        kp[wrist, :2] = s + rot @ (w - s)
    return Skeleton(kp, sk.threshold)


def child_samples(pose_ids: tuple[str, ...], n: int, seed: int = 7) -> dict[str, list[Skeleton]]:
    """``n`` skeletons per pose of the unusual child (children's proportions only).

    Only skeletons with every upper-body joint seen, as a therapist keeps when capturing
    samples (the generator hides crossed arms' hands often, which would leave a fold of
    20 samples too few complete ones to fit).
    """
    config = SyntheticConfig(seed=seed, child_fraction=1.0)
    upper = [int(j) for j in UPPER_BODY]
    out = {}
    for p in pose_ids:
        seen = [sk for sk in generate_pose(p, 3 * n, config) if sk.present[upper].all()]
        out[p] = [unusual(sk) for sk in seen[:n]]
    return out
