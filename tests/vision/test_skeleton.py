"""The COCO-18 skeleton contract: missing joints, derived neck, mirror."""

import numpy as np
import pytest

from server.vision.skeleton import JOINT_NAMES, Joint, Skeleton


def _kp() -> np.ndarray:
    kp = np.zeros((18, 3), dtype=np.float32)
    kp[Joint.RIGHT_SHOULDER] = (100, 200, 0.9)
    kp[Joint.LEFT_SHOULDER] = (200, 210, 0.8)
    kp[Joint.RIGHT_WRIST] = (90, 100, 0.95)
    kp[Joint.LEFT_WRIST] = (300, 50, 0.3)  # under the threshold: missing
    return kp


def test_names_follow_openpose_coco18_order() -> None:
    assert JOINT_NAMES[:5] == ("nose", "neck", "right_shoulder", "right_elbow", "right_wrist")
    assert JOINT_NAMES[-1] == "left_ear" and len(JOINT_NAMES) == 18


def test_neck_is_the_shoulders_midpoint_when_the_estimator_has_none() -> None:
    sk = Skeleton.from_array(_kp())
    assert sk.point(Joint.NECK) == pytest.approx((150.0, 205.0))


def test_a_joint_under_the_threshold_is_missing_not_zero() -> None:
    sk = Skeleton.from_array(_kp())
    assert sk.point(Joint.LEFT_WRIST) is None
    assert sk.to_dict()["left_wrist"] is None
    assert sk.to_dict()["right_wrist"] == [90.0, 100.0, 0.95]


def test_mirror_swaps_sides_and_reflects_about_the_neck() -> None:
    sk = Skeleton.from_array(_kp()).mirrored()
    # the right wrist (x=90) becomes a left wrist reflected about the neck at x=150
    assert sk.point(Joint.LEFT_WRIST) == pytest.approx((210.0, 100.0))
    assert sk.point(Joint.RIGHT_WRIST) is None
    assert sk.mirrored().point(Joint.RIGHT_WRIST) == pytest.approx((90.0, 100.0))


def test_wrong_shape_is_refused() -> None:
    with pytest.raises(ValueError, match="18, 3"):
        Skeleton(np.zeros((17, 3), dtype=np.float32))
