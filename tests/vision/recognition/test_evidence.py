"""BlazePose's extra points (depth, index tips, mouth) settle what 2D joints cannot."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from server.vision.recognition.classifier import PoseClassifier, load_classifier
from server.vision.recognition.evidence import BLAZEPOSE, DEPTH, ruled_out
from server.vision.skeleton import Joint, Skeleton
from server.vision.synthetic import SyntheticConfig, generate_pose
from server.vision.synthetic.body import ViewRange

FACING = SyntheticConfig(
    seed=31, view=ViewRange(yaw_sd_deg=3.0, max_yaw_deg=5.0, pitch_deg=(-3.0, 3.0))
)
# COCO-18 joint -> BlazePose-33 landmark.
_BP = {
    Joint.NOSE: 0,
    Joint.RIGHT_SHOULDER: 12,
    Joint.LEFT_SHOULDER: 11,
    Joint.RIGHT_ELBOW: 14,
    Joint.LEFT_ELBOW: 13,
    Joint.RIGHT_WRIST: 16,
    Joint.LEFT_WRIST: 15,
    Joint.RIGHT_HIP: 24,
    Joint.LEFT_HIP: 23,
}


@pytest.fixture(scope="module")
def shipped() -> PoseClassifier:
    return load_classifier("mains-en-lair")


def with_extras(sk: Skeleton, *, ahead: float, index_to_mouth: float | None = None) -> Skeleton:
    """The skeleton as BlazePose would give it: 33 landmarks and their depth.

    Args:
        ahead: both wrists this many shoulder widths in front of their shoulders.
        index_to_mouth: the index tips this many shoulder widths under the mouth (None:
            at the wrists).
    """
    kp = sk.keypoints
    bp = np.zeros((33, 3), np.float32)
    for joint, i in _BP.items():
        bp[i] = kp[joint]
    width = float(np.hypot(*(kp[Joint.LEFT_SHOULDER, :2] - kp[Joint.RIGHT_SHOULDER, :2])))
    nose = kp[Joint.NOSE]
    for i, dx in ((9, 0.08), (10, -0.08)):  # mouth corners under the nose
        bp[i] = [nose[0] + dx * width, nose[1] + 0.15 * width, 0.9]
    for wrist, hand in ((16, (18, 20, 22)), (15, (17, 19, 21))):
        for i in hand:
            bp[i] = bp[wrist]
    if index_to_mouth is not None:
        for i in (19, 20):
            bp[i] = [nose[0], nose[1] + (0.15 + index_to_mouth) * width, 0.9]
    z = np.zeros((33, 3), np.float32)
    z[:, 2] = bp[:, 2]
    z[[15, 16], 0] = -ahead * width
    return dataclasses.replace(sk, extras={BLAZEPOSE: bp, DEPTH: z})


def _recall(clf: PoseClassifier, sks: list[Skeleton], pose_id: str) -> float:
    return float(np.mean([r.label == pose_id for r in clf.classify_many(sks)]))


def test_without_extras_nothing_is_ruled_out() -> None:
    sk = generate_pose("arms_forward", 1, FACING)[0]
    assert sk.extras is None and ruled_out(sk) == frozenset()


def test_depth_tells_arms_forward_from_arms_near_the_body(shipped: PoseClassifier) -> None:
    sks = [s for s in generate_pose("arms_forward", 40, FACING) if s.present[:8].all()]
    plain = _recall(shipped, sks, "arms_forward")
    assert plain >= 0.75
    forward = [with_extras(s, ahead=1.4) for s in sks]
    assert _recall(shipped, forward, "arms_forward") >= plain
    assert {r.label for r in shipped.classify_many(forward)} <= {"arms_forward", "none"}
    # The same 2D joints with the wrists at the shoulders' depth are not arms forward.
    flat = [with_extras(s, ahead=0.0) for s in sks]
    assert "arms_forward" in ruled_out(flat[0])
    assert all(r.label != "arms_forward" for r in shipped.classify_many(flat))


def test_the_index_tip_must_be_at_the_lips(shipped: PoseClassifier) -> None:
    sks = [s for s in generate_pose("finger_on_lips", 40, FACING) if s.present[:8].all()]
    plain = _recall(shipped, sks, "finger_on_lips")
    assert plain >= 0.75
    on_lips = [with_extras(s, ahead=0.4, index_to_mouth=0.05) for s in sks]
    assert _recall(shipped, on_lips, "finger_on_lips") == plain
    under_chin = [with_extras(s, ahead=0.4, index_to_mouth=1.2) for s in sks]
    assert all(r.label != "finger_on_lips" for r in shipped.classify_many(under_chin))
