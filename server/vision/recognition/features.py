"""Pose features: the study's normalisation (eq. 1) and a robust default.

Both turn a :class:`Skeleton` into a fixed-length float32 vector over the 8 upper-body
joints (nose, neck, shoulders, elbows, wrists). The robust vector marks a missing joint
with NaN instead of inventing a value, so the classifier can marginalise it out.
"""

from __future__ import annotations

import logging
import math
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from server.vision.skeleton import ARMS, Joint, Skeleton

logger = logging.getLogger(__name__)

FeatureKind = Literal["robust", "paper"]
FEATURE_KINDS: tuple[FeatureKind, ...] = ("robust", "paper")

UPPER_BODY: tuple[Joint, ...] = (Joint.NOSE, Joint.NECK, *ARMS)
# The robust frame puts the neck at the origin, so it carries no information there.
ROBUST_JOINTS: tuple[Joint, ...] = tuple(j for j in UPPER_BODY if j is not Joint.NECK)
PAPER_DIM = 2 * len(UPPER_BODY)
ROBUST_DIM = 2 * len(ROBUST_JOINTS)

# Shoulder width is about 2.0 neck-to-nose distances (adults ~2.3, small children ~1.7).
# Used only as a floor, so a body turned sideways (shoulders overlapping) cannot blow up.
_HEAD_TO_SHOULDER_WIDTH = 2.0
_MIN_SCALE_FROM_HEAD = 0.6
# A shoulder line steeper than this is not a camera tilt; do not de-rotate further.
_MAX_TILT_RAD = math.radians(40.0)


def paper_features(sk: Skeleton) -> NDArray[np.float32] | None:
    """The study's eq. 1 on joints 0-7, as written.

    The origin (x0, y0) is the intersection of the line through joints 1 and 2 (neck,
    right shoulder) with the line through joints 3 and 4 (right elbow, right wrist);
    ``x' = (x - x0) / |x1 - x2|`` and ``y' = (y - y0) / |y3 - y4|``.

    Args:
        sk: the skeleton, in image pixels.

    Returns:
        16 values ``x'0, y'0, ..., x'7, y'7``, or None when one of the 8 joints is
        missing, the two lines are parallel, or a scale is zero.
    """
    if not sk.present[list(UPPER_BODY)].all():
        return None
    p = sk.keypoints[:8, :2].astype(np.float64)
    origin = _line_intersection(p[1], p[2], p[3], p[4])
    sx = abs(p[1, 0] - p[2, 0])
    sy = abs(p[3, 1] - p[4, 1])
    if origin is None or sx < 1e-6 or sy < 1e-6:
        return None
    out: NDArray[np.float32] = ((p - origin) / np.array([sx, sy])).astype(np.float32).ravel()
    return out


def _line_intersection(
    a1: NDArray[np.float64],
    a2: NDArray[np.float64],
    b1: NDArray[np.float64],
    b2: NDArray[np.float64],
) -> NDArray[np.float64] | None:
    """Where the line through a1, a2 crosses the line through b1, b2 (None if parallel)."""
    da, db = a2 - a1, b2 - b1
    denom = da[0] * db[1] - da[1] * db[0]
    if abs(denom) < 1e-9 * max(1.0, float(np.dot(da, da) * np.dot(db, db))):
        return None
    diff = b1 - a1
    t = (diff[0] * db[1] - diff[1] * db[0]) / denom
    return np.asarray(a1 + t * da, dtype=np.float64)


def body_frame(sk: Skeleton) -> tuple[NDArray[np.float64], float, float] | None:
    """The robust frame: origin at the neck, unit = shoulder width, shoulder line level.

    The neck is the detected one, else the shoulders' midpoint. The scale is the shoulder
    width (twice neck-to-shoulder when one shoulder is out of view), floored by a head size
    (neck to nose) so a child turned sideways does not blow the features up. The frame is
    de-rotated by the tilt of the shoulder line (clamped to 40 degrees, and folded so a
    person seen from behind or in a mirrored image is never turned upside down).

    Args:
        sk: the skeleton, in image pixels.

    Returns:
        ``(origin_xy, scale_px, tilt_rad)``, or None when neither shoulder is visible or the
        neck cannot be placed.
    """
    rs, ls, neck, nose = sk.points(
        Joint.RIGHT_SHOULDER, Joint.LEFT_SHOULDER, Joint.NECK, Joint.NOSE
    )
    if rs is None and ls is None:
        return None
    if neck is None:
        if rs is None or ls is None:
            return None
        neck = ((rs[0] + ls[0]) / 2.0, (rs[1] + ls[1]) / 2.0)
    origin = np.array(neck, dtype=np.float64)
    if rs is not None and ls is not None:
        line = np.array(ls, dtype=np.float64) - np.array(rs, dtype=np.float64)
        scale = float(np.hypot(*line))
    else:
        shoulder = np.array(rs if rs is not None else ls, dtype=np.float64)
        half = shoulder - origin
        # Point the vector from right to left shoulder, as with both present.
        line = half if ls is not None else -half
        scale = 2.0 * float(np.hypot(*half))
    if nose is not None:
        head = _HEAD_TO_SHOULDER_WIDTH * float(np.hypot(nose[0] - origin[0], nose[1] - origin[1]))
        scale = max(scale, _MIN_SCALE_FROM_HEAD * head)
    if scale < 1e-6:
        return None
    if abs(line[0]) < 1e-9 and abs(line[1]) < 1e-9:
        tilt = 0.0
    else:
        # Fold into (-90, 90] degrees: only the tilt of the line matters, not its direction.
        tilt = math.atan(line[1] / line[0]) if abs(line[0]) > 1e-9 else math.pi / 2
        tilt = max(-_MAX_TILT_RAD, min(_MAX_TILT_RAD, tilt))
    return origin, scale, tilt


def to_body_frame(
    sk: Skeleton, joints: tuple[Joint, ...] = ROBUST_JOINTS
) -> NDArray[np.float64] | None:
    """The given joints in the robust body frame, shape (len(joints), 2), NaN when missing.

    Returns:
        x to the image right and y down, in shoulder widths from the neck; None when
        :func:`body_frame` finds no frame.
    """
    frame = body_frame(sk)
    if frame is None:
        return None
    origin, scale, tilt = frame
    c, s = math.cos(-tilt), math.sin(-tilt)
    rot = np.array([[c, -s], [s, c]])
    idx = list(joints)
    pts = (sk.keypoints[idx, :2].astype(np.float64) - origin) / scale
    pts = pts @ rot.T
    pts[~sk.present[idx]] = np.nan
    return np.asarray(pts, dtype=np.float64)


def robust_features(sk: Skeleton) -> NDArray[np.float32] | None:
    """The default features: 7 upper-body joints in the robust body frame (see body_frame).

    Nose, right shoulder, elbow, wrist, left shoulder, elbow, wrist as x, y pairs in
    shoulder widths from the neck, the shoulder line level. A missing joint is NaN (both of
    its values), so hips out of view change nothing and an occluded wrist is marginalised
    by the classifier rather than read as zero.

    Args:
        sk: the skeleton, in image pixels.

    Returns:
        14 float32 values, or None when too little is visible: no shoulder, no neck, or
        no elbow nor wrist.
    """
    arm_ends = [Joint.RIGHT_ELBOW, Joint.RIGHT_WRIST, Joint.LEFT_ELBOW, Joint.LEFT_WRIST]
    if not sk.present[arm_ends].any():
        return None
    pts = to_body_frame(sk)
    if pts is None:
        return None
    return pts.astype(np.float32).ravel()


def compute_features(sk: Skeleton, kind: FeatureKind) -> NDArray[np.float32] | None:
    """Dispatch to :func:`robust_features` or :func:`paper_features` by name.

    Raises:
        ValueError: for an unknown feature kind.
    """
    if kind == "robust":
        return robust_features(sk)
    if kind == "paper":
        return paper_features(sk)
    raise ValueError(f"unknown feature kind {kind!r}; expected one of {FEATURE_KINDS}")


def feature_dim(kind: FeatureKind) -> int:
    """Length of the vector :func:`compute_features` returns for this kind."""
    return ROBUST_DIM if kind == "robust" else PAPER_DIM
