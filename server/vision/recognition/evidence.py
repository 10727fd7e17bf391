"""What an estimator's extra points rule out: BlazePose's depth, hands and mouth.

COCO-18 has no depth, no finger and no mouth, so in 2D arms held toward the camera look
short, like hands on the shoulders, and a hand near the chin looks like a finger on the
lips. BlazePose gives more (``Skeleton.extras``): its 33 landmarks (``"blazepose33"``: x,
y, confidence, with the mouth corners, index, pinky and thumb points), and when the
estimator passes it on, each landmark's depth (``"blazepose33_z"``: z in image pixels on
the same scale as x, smaller is nearer the camera, in column 0; the confidence in column 2).

:func:`ruled_out` turns that into the poses the extra points contradict, by the same
definitions as rhymes/poses.yaml, with margins wide enough for the estimator's noise:
the classifier then decides among the others. Which poses each test concerns is theirs to
say: a pose entry's ``evidence`` (what the points must show) and ``near_body`` fields. Skeletons without extras (OpenPose files,
Kinect) rule nothing out and are judged on their 2D joints alone.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from server.library.shipped import near_body_poses, poses_needing
from server.vision.skeleton import Skeleton

BLAZEPOSE = "blazepose33"
DEPTH = "blazepose33_z"

# BlazePose-33 landmark indices (right/left are the person's).
_MOUTH = (9, 10)
_SHOULDER = {"right": 12, "left": 11}
_WRIST = {"right": 16, "left": 15}
_HAND = {"right": (16, 18, 20, 22), "left": (15, 17, 19, 21)}  # wrist, pinky, index, thumb
_INDEX = {"right": 20, "left": 19}

# In shoulder widths. A finger on the lips puts the index tip on the mouth; a hand on the
# shoulder puts the hand's centre on it: beyond these the pose is not being made.
LIPS_FAR = 0.9
SHOULDER_FAR = 0.9
# Depth (wrist in front of its shoulder, shoulder widths). Arms forward put the wrists a
# shoulder width or more in front; every other pose keeps them within about 0.8.
NOT_FORWARD = 0.35
CLEARLY_FORWARD = 1.1


def _points(sk: Skeleton, key: str) -> NDArray[np.float32] | None:
    extras = sk.extras or {}
    pts = extras.get(key)
    if pts is None or pts.ndim != 2 or pts.shape[0] < 33 or pts.shape[1] < 3:
        return None
    return pts


def ruled_out(sk: Skeleton) -> frozenset[str]:
    """Pose ids the skeleton's extra points contradict (empty without extras).

    The tests are symmetric in left and right, so they hold for the mirror image too.
    """
    bp = _points(sk, BLAZEPOSE)
    if bp is None:
        return frozenset()
    seen = bp[:, 2] >= sk.threshold
    rs, ls = _SHOULDER["right"], _SHOULDER["left"]
    if not (seen[rs] and seen[ls]):
        return frozenset()
    width = float(np.hypot(*(bp[ls, :2] - bp[rs, :2])))
    if width < 1e-6:
        return frozenset()
    out: set[str] = set()

    def dist(a: NDArray[np.float32], b: NDArray[np.float32]) -> float:
        return float(np.hypot(*(a[:2] - b[:2]))) / width

    if seen[list(_MOUTH)].all() and all(seen[i] for i in _INDEX.values()):
        mouth = bp[list(_MOUTH), :2].mean(axis=0)
        if min(dist(bp[i], mouth) for i in _INDEX.values()) > LIPS_FAR:
            out |= poses_needing("index_at_lips")
    for side, shoulder in _SHOULDER.items():
        hand = [i for i in _HAND[side] if seen[i]]
        if hand and dist(bp[hand, :2].mean(axis=0), bp[shoulder]) > SHOULDER_FAR:
            out |= poses_needing("hands_at_shoulders")
    depth = _points(sk, DEPTH)
    if depth is not None:
        ahead = [
            (float(depth[_SHOULDER[s], 0]) - float(depth[_WRIST[s], 0])) / width
            for s in ("right", "left")
            if seen[_SHOULDER[s]] and seen[_WRIST[s]] and depth[_WRIST[s], 2] >= sk.threshold
        ]
        if len(ahead) == 2:
            if min(ahead) < NOT_FORWARD:
                out |= poses_needing("wrists_forward")
            if min(ahead) > CLEARLY_FORWARD:
                out |= near_body_poses()  # the library's `near_body` poses
    return frozenset(out)
