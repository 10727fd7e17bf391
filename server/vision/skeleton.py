"""The skeleton contract: OpenPose COCO-18 joints in source-image pixels.

Every estimator converts its own keypoint layout into :class:`Skeleton`; everything
downstream (features, recognisers, the dashboard, skeleton files) reads only this.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import IntEnum

import numpy as np
from numpy.typing import NDArray

DEFAULT_CONFIDENCE_THRESHOLD = 0.5


class Joint(IntEnum):
    """OpenPose COCO-18 joint indices (docs/design.md, "Contracts")."""

    NOSE = 0
    NECK = 1
    RIGHT_SHOULDER = 2
    RIGHT_ELBOW = 3
    RIGHT_WRIST = 4
    LEFT_SHOULDER = 5
    LEFT_ELBOW = 6
    LEFT_WRIST = 7
    RIGHT_HIP = 8
    RIGHT_KNEE = 9
    RIGHT_ANKLE = 10
    LEFT_HIP = 11
    LEFT_KNEE = 12
    LEFT_ANKLE = 13
    RIGHT_EYE = 14
    LEFT_EYE = 15
    RIGHT_EAR = 16
    LEFT_EAR = 17


JOINT_NAMES: tuple[str, ...] = tuple(j.name.lower() for j in Joint)
NUM_JOINTS = len(JOINT_NAMES)

# Left/right swap of COCO-18, used to score mirror imitation.
ARMS: tuple[Joint, ...] = (
    Joint.RIGHT_SHOULDER,
    Joint.RIGHT_ELBOW,
    Joint.RIGHT_WRIST,
    Joint.LEFT_SHOULDER,
    Joint.LEFT_ELBOW,
    Joint.LEFT_WRIST,
)
"""Both arms, shoulder to wrist, the right one first."""
MIRROR_PERMUTATION: tuple[int, ...] = (0, 1, 5, 6, 7, 2, 3, 4, 11, 12, 13, 8, 9, 10, 15, 14, 17, 16)

# Bones drawn by previews and pictograms.
BONES: tuple[tuple[Joint, Joint], ...] = (
    (Joint.NECK, Joint.NOSE),
    (Joint.NECK, Joint.RIGHT_SHOULDER),
    (Joint.RIGHT_SHOULDER, Joint.RIGHT_ELBOW),
    (Joint.RIGHT_ELBOW, Joint.RIGHT_WRIST),
    (Joint.NECK, Joint.LEFT_SHOULDER),
    (Joint.LEFT_SHOULDER, Joint.LEFT_ELBOW),
    (Joint.LEFT_ELBOW, Joint.LEFT_WRIST),
    (Joint.NECK, Joint.RIGHT_HIP),
    (Joint.RIGHT_HIP, Joint.RIGHT_KNEE),
    (Joint.RIGHT_KNEE, Joint.RIGHT_ANKLE),
    (Joint.NECK, Joint.LEFT_HIP),
    (Joint.LEFT_HIP, Joint.LEFT_KNEE),
    (Joint.LEFT_KNEE, Joint.LEFT_ANKLE),
    (Joint.NOSE, Joint.RIGHT_EYE),
    (Joint.RIGHT_EYE, Joint.RIGHT_EAR),
    (Joint.NOSE, Joint.LEFT_EYE),
    (Joint.LEFT_EYE, Joint.LEFT_EAR),
)


@dataclass(frozen=True, slots=True)
class Skeleton:
    """One person's COCO-18 joints.

    Attributes:
        keypoints: float32 array of shape (18, 3): x, y in source-image pixels (y down)
            and a confidence in [0, 1]. A joint whose confidence is under ``threshold``
            is *missing*: its x, y are meaningless and must not be read as zero.
        threshold: the confidence under which a joint counts as missing.
        extras: optional estimator-specific points (e.g. BlazePose hand points) in the
            same (N, 3) layout, keyed by name; recognisers may use them when present.
    """

    keypoints: NDArray[np.float32]
    threshold: float = DEFAULT_CONFIDENCE_THRESHOLD
    extras: dict[str, NDArray[np.float32]] | None = None

    def __post_init__(self) -> None:
        if self.keypoints.shape != (NUM_JOINTS, 3):
            raise ValueError(f"a skeleton needs shape (18, 3), got {self.keypoints.shape}")

    @classmethod
    def from_array(
        cls,
        keypoints: NDArray[np.floating] | list[list[float]],
        threshold: float = DEFAULT_CONFIDENCE_THRESHOLD,
        *,
        fill_neck: bool = True,
    ) -> Skeleton:
        """Build a skeleton from an (18, 3) array, deriving the neck from the shoulders.

        Args:
            keypoints: x, y, confidence per COCO-18 joint.
            threshold: confidence under which a joint is missing.
            fill_neck: when the neck is missing and both shoulders are present, put it at
                their midpoint with the lower of their confidences (docs/design.md).
        """
        kp = np.array(keypoints, dtype=np.float32).reshape(NUM_JOINTS, 3)
        if fill_neck and kp[Joint.NECK, 2] < threshold:
            r, left = kp[Joint.RIGHT_SHOULDER], kp[Joint.LEFT_SHOULDER]
            if r[2] >= threshold and left[2] >= threshold:
                kp[Joint.NECK, :2] = (r[:2] + left[:2]) / 2.0
                kp[Joint.NECK, 2] = min(r[2], left[2])
        return cls(kp, threshold)

    @property
    def present(self) -> NDArray[np.bool_]:
        """Boolean mask of the joints at or over the confidence threshold."""
        return np.asarray(self.keypoints[:, 2] >= self.threshold)

    def point(self, joint: Joint) -> tuple[float, float] | None:
        """The joint's (x, y), or None when it is missing."""
        x, y, c = self.keypoints[joint]
        if c < self.threshold:
            return None
        return float(x), float(y)

    def points(self, *joints: Joint) -> tuple[tuple[float, float] | None, ...]:
        """Each joint's (x, y) as :meth:`point` gives it, in the order asked."""
        return tuple(self.point(joint) for joint in joints)

    def mirrored(self, image_width: float | None = None) -> Skeleton:
        """The left-right mirror image: joints swapped and x reflected.

        Args:
            image_width: reflect about this width (``x' = width - x``); by default about
                the skeleton's own neck, or the centre of its present joints.
        """
        kp = self.keypoints[list(MIRROR_PERMUTATION)].copy()
        if image_width is not None:
            axis2 = float(image_width)
        else:
            pres = self.present
            neck = self.point(Joint.NECK)
            if neck is not None:
                axis2 = 2.0 * neck[0]
            elif pres.any():
                axis2 = 2.0 * float(self.keypoints[pres, 0].mean())
            else:
                axis2 = 0.0
        kp[:, 0] = axis2 - kp[:, 0]
        return Skeleton(kp, self.threshold)

    def to_dict(self) -> dict[str, list[float] | None]:
        """Joint name → [x, y, confidence], or None for a missing joint."""
        out: dict[str, list[float] | None] = {}
        for joint, (x, y, c) in zip(Joint, self.keypoints, strict=True):
            out[JOINT_NAMES[joint]] = (
                None
                if c < self.threshold
                else [round(float(x), 1), round(float(y), 1), round(float(c), 3)]
            )
        return out
