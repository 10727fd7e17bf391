"""What the camera pipeline sees at one moment: every person in view, and the session's child.

The vision package's own type, consumed by the game: the game reads only the child's fields
(``person_visible``, ``skeleton``, ``scores``), so an adult in view never counts as the
child's response; ``people`` and ``child_id`` are for the dashboard's "who is who".
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Literal

import numpy as np

from server.vision.skeleton import Skeleton

if TYPE_CHECKING:  # the classifier is heavy to import; only its result type is named here
    from server.vision.recognition.classifier import PoseScores

# How the pipeline knows the child: "locked" (in view), "lost" (their track vanished: not in
# view until re-acquired), "waiting" (nobody chosen yet: the first person to appear is taken).
ChildState = Literal["locked", "lost", "waiting"]

Box = tuple[float, float, float, float]


def skeleton_box(sk: Skeleton) -> Box:
    """x_min, y_min, x_max, y_max of the skeleton's present joints (zeros when none)."""
    pts = sk.keypoints[sk.present, :2]
    if len(pts) == 0:
        return (0.0, 0.0, 0.0, 0.0)
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    return (float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1]))


@dataclass(frozen=True, slots=True)
class Person:
    """One person in view, followed across frames.

    Attributes:
        id: stable while the person stays tracked; never reused for someone else.
        skeleton: their COCO-18 skeleton (smoothed), frame pixels.
        box: x_min, y_min, x_max, y_max of their present joints, frame pixels.
    """

    id: int
    skeleton: Skeleton
    box: Box

    @classmethod
    def of(cls, person_id: int, skeleton: Skeleton) -> Person:
        """A person with the box of their skeleton's present joints."""
        return cls(person_id, skeleton, skeleton_box(skeleton))

    def to_payload(self, child_id: int | None) -> dict[str, Any]:
        """JSON-safe: id, box, skeleton and whether this is the session's child."""
        return {
            "id": self.id,
            "child": self.id == child_id,
            "box": [round(float(v), 1) for v in self.box],
            "skeleton": self.skeleton.to_dict(),
        }


@dataclass(frozen=True, slots=True)
class PoseObservation:
    """What the camera pipeline saw at one moment.

    Attributes:
        t: capture time, ``time.monotonic()`` seconds (the engine times trials with its own
            clock, on arrival).
        person_visible: the session's child is in view (not just anybody).
        skeleton: the child's skeleton, or None.
        scores: the recogniser's verdict on the child, or None when the child is not in view.
        people: everybody in view, the child among them (for display only).
        child_id: the child's person id, or None when no child is chosen yet.
        child_state: see :data:`ChildState`.
        image_size: (width, height) of the camera frame the pixels refer to, when known.
    """

    t: float
    person_visible: bool
    skeleton: Skeleton | None
    scores: PoseScores | None
    people: tuple[Person, ...] = ()
    child_id: int | None = None
    child_state: ChildState = "waiting"
    image_size: tuple[int, int] | None = None

    def to_payload(self) -> dict[str, Any]:
        """The ``observation`` topic payload (JSON-safe).

        The child's fields keep their names (``skeleton``, ``scores``, ...); ``people``
        lists everyone in view with ``child`` set on the child's entry.
        """
        scores = self.scores
        return {
            "t": round(self.t, 3),
            "person_visible": self.person_visible,
            "skeleton": self.skeleton.to_dict() if self.skeleton is not None else None,
            "scores": {k: round(float(v), 3) for k, v in scores.scores.items()} if scores else {},
            "label": scores.label if scores else "none",
            "confidence": round(float(scores.confidence), 3) if scores else 0.0,
            "mirrored": bool(scores.mirrored) if scores else False,
            "child_id": self.child_id,
            "child_state": self.child_state,
            "people": [p.to_payload(self.child_id) for p in self.people],
            **(
                {"width": self.image_size[0], "height": self.image_size[1]}
                if self.image_size is not None
                else {}
            ),
        }


def box_centre(box: Box) -> tuple[float, float]:
    """The centre of a box."""
    return ((box[0] + box[2]) / 2.0, (box[1] + box[3]) / 2.0)


def box_size(box: Box) -> float:
    """The larger side of a box (0 for an empty one)."""
    return float(max(box[2] - box[0], box[3] - box[1], 0.0))


def box_iou(a: Box, b: Box) -> float:
    """Intersection over union of two boxes (0 when either is empty)."""
    ix = max(0.0, min(a[2], b[2]) - max(a[0], b[0]))
    iy = max(0.0, min(a[3], b[3]) - max(a[1], b[1]))
    inter = ix * iy
    union = (a[2] - a[0]) * (a[3] - a[1]) + (b[2] - b[0]) * (b[3] - b[1]) - inter
    return float(inter / union) if union > 0 else 0.0


def iou_matrix(a: list[Box], b: list[Box]) -> np.ndarray[Any, np.dtype[np.float64]]:
    """Pairwise IoU, shape (len(a), len(b))."""
    out = np.zeros((len(a), len(b)), np.float64)
    for i, ba in enumerate(a):
        for j, bb in enumerate(b):
            out[i, j] = box_iou(ba, bb)
    return out
