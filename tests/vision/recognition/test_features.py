"""Features: the study's eq. 1 as written, and the robust default's invariances."""

from __future__ import annotations

import math

import numpy as np
import pytest

from server.vision.recognition.features import (
    ROBUST_DIM,
    paper_features,
    robust_features,
    to_body_frame,
)
from server.vision.skeleton import NUM_JOINTS, Joint, Skeleton


def _skeleton(points: dict[Joint, tuple[float, float]]) -> Skeleton:
    kp = np.zeros((NUM_JOINTS, 3), dtype=np.float32)
    for joint, (x, y) in points.items():
        kp[joint] = (x, y, 0.9)
    return Skeleton.from_array(kp, fill_neck=False)


UPPER: dict[Joint, tuple[float, float]] = {
    Joint.NOSE: (100.0, 60.0),
    Joint.NECK: (100.0, 100.0),
    Joint.RIGHT_SHOULDER: (80.0, 100.0),
    Joint.RIGHT_ELBOW: (70.0, 120.0),
    Joint.RIGHT_WRIST: (70.0, 160.0),
    Joint.LEFT_SHOULDER: (120.0, 100.0),
    Joint.LEFT_ELBOW: (130.0, 130.0),
    Joint.LEFT_WRIST: (140.0, 150.0),
    Joint.RIGHT_HIP: (90.0, 180.0),
    Joint.LEFT_HIP: (110.0, 180.0),
}


def test_paper_features_match_a_hand_computed_example() -> None:
    # Line 1-2 is y = 100, line 3-4 is x = 70: origin (70, 100); |x1 - x2| = 20, |y3 - y4| = 40.
    f = paper_features(_skeleton(UPPER))
    assert f is not None and f.shape == (16,)
    expected = [
        (1.5, -1.0),  # nose (100, 60)
        (1.5, 0.0),  # neck
        (0.5, 0.0),  # right shoulder
        (0.0, 0.5),
        (0.0, 1.5),
        (2.5, 0.0),
        (3.0, 0.75),
        (3.5, 1.25),
    ]
    np.testing.assert_allclose(f.reshape(8, 2), expected, atol=1e-6)


def test_paper_features_need_all_eight_joints_and_crossing_lines() -> None:
    pts = dict(UPPER)
    del pts[Joint.LEFT_WRIST]
    assert paper_features(_skeleton(pts)) is None
    parallel = dict(UPPER)
    parallel[Joint.RIGHT_ELBOW], parallel[Joint.RIGHT_WRIST] = (60.0, 130.0), (40.0, 130.0)
    assert paper_features(_skeleton(parallel)) is None


def _transform(
    points: dict[Joint, tuple[float, float]],
    scale: float,
    angle_deg: float,
    shift: tuple[float, float],
) -> dict[Joint, tuple[float, float]]:
    a = math.radians(angle_deg)
    c, s = math.cos(a), math.sin(a)
    return {
        j: (scale * (c * x - s * y) + shift[0], scale * (s * x + c * y) + shift[1])
        for j, (x, y) in points.items()
    }


@pytest.mark.parametrize(
    ("scale", "angle", "shift"),
    [
        (1.0, 0.0, (250.0, -40.0)),
        (0.3, 0.0, (0.0, 0.0)),
        (2.5, 0.0, (10.0, 10.0)),
        (1.0, 12.0, (5.0, 0.0)),
        (0.5, -8.0, (300.0, 200.0)),
    ],
)
def test_robust_features_ignore_position_size_and_camera_tilt(
    scale: float, angle: float, shift: tuple[float, float]
) -> None:
    base = robust_features(_skeleton(UPPER))
    moved = robust_features(_skeleton(_transform(UPPER, scale, angle, shift)))
    assert base is not None and moved is not None
    np.testing.assert_allclose(moved, base, atol=1e-4)


def test_robust_features_survive_hips_and_one_shoulder_out_of_view() -> None:
    pts: dict[Joint, tuple[float, float]] = {
        j: p for j, p in UPPER.items() if j not in (Joint.RIGHT_HIP, Joint.LEFT_HIP)
    }
    full = robust_features(_skeleton(pts))
    assert full is not None and full.shape == (ROBUST_DIM,) and not np.isnan(full).any()
    del pts[Joint.LEFT_SHOULDER]
    partial = robust_features(_skeleton(pts))
    assert partial is not None
    # The missing shoulder is marked missing (NaN), never read as (0, 0).
    assert np.isnan(partial[8:10]).all()
    # Scale from twice neck-to-right-shoulder: the right wrist lands where it did.
    np.testing.assert_allclose(partial[6:8], full[6:8], atol=1e-5)


def test_robust_features_refuse_a_skeleton_without_shoulders_or_arms() -> None:
    no_shoulders: dict[Joint, tuple[float, float]] = {
        j: p
        for j, p in UPPER.items()
        if j not in (Joint.RIGHT_SHOULDER, Joint.LEFT_SHOULDER, Joint.NECK)
    }
    assert robust_features(_skeleton(no_shoulders)) is None
    no_arms: dict[Joint, tuple[float, float]] = {
        j: UPPER[j] for j in (Joint.NOSE, Joint.NECK, Joint.RIGHT_SHOULDER, Joint.LEFT_SHOULDER)
    }
    assert robust_features(_skeleton(no_arms)) is None


def test_a_person_seen_in_a_mirrored_image_is_not_turned_upside_down() -> None:
    swapped = dict(UPPER)
    swapped[Joint.RIGHT_SHOULDER], swapped[Joint.LEFT_SHOULDER] = (
        UPPER[Joint.LEFT_SHOULDER],
        UPPER[Joint.RIGHT_SHOULDER],
    )
    pts = to_body_frame(_skeleton(swapped), (Joint.NOSE,))
    assert pts is not None and pts[0, 1] < 0  # the nose stays above the neck
