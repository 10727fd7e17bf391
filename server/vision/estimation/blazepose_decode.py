"""Decoding the BlazePose person detector: SSD anchors, boxes, keypoints, weighted NMS.

Numbers and algorithms are those of mediapipe's pose_detection graph (0.10.14):
SsdAnchorsCalculator, TensorsToDetectionsCalculator and NonMaxSuppressionCalculator with the
options in mediapipe/modules/pose_detection/pose_detection_cpu.pbtxt.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from numpy.typing import NDArray

INPUT_SIZE = 224
NUM_ANCHORS = 2254
NUM_COORDS = 12  # box (x_centre, y_centre, w, h) then 4 keypoints (x, y)
NUM_KEYPOINTS = 4
_STRIDES = (8, 16, 32, 32, 32)
_SCORE_CLIP = 100.0
_NMS_IOU = 0.3


@dataclass(frozen=True, slots=True)
class Detection:
    """One person found by the detector, in the detector's 224x224 input pixels.

    Attributes:
        score: sigmoid score in [0, 1].
        box: x_min, y_min, x_max, y_max. BlazePose's box is the face, not the body.
        keypoints: (4, 2): hip centre, full-body scale point, shoulder centre,
            upper-body scale point.
    """

    score: float
    box: NDArray[np.float32]
    keypoints: NDArray[np.float32]


@lru_cache(maxsize=1)
def anchors() -> NDArray[np.float32]:
    """SSD anchor centres (2254, 2) in [0, 1] for a 224x224 input.

    Fixed-size anchors (width = height = 1), offset 0.5, two anchors per cell and layer
    (aspect ratio 1 plus the interpolated one); layers with the same stride share a grid.
    """
    centres: list[tuple[float, float]] = []
    layer = 0
    while layer < len(_STRIDES):
        last = layer
        per_cell = 0
        while last < len(_STRIDES) and _STRIDES[last] == _STRIDES[layer]:
            per_cell += 2
            last += 1
        grid = math.ceil(INPUT_SIZE / _STRIDES[layer])
        for y in range(grid):
            for x in range(grid):
                centres.extend([((x + 0.5) / grid, (y + 0.5) / grid)] * per_cell)
        layer = last
    out = np.asarray(centres, dtype=np.float32)
    assert out.shape == (NUM_ANCHORS, 2)
    return out


def decode(
    raw_boxes: NDArray[np.float32], raw_scores: NDArray[np.float32], min_score: float
) -> list[Detection]:
    """Detections from the model's two outputs, after weighted non-maximum suppression.

    Args:
        raw_boxes: (1, 2254, 12) regressors.
        raw_scores: (1, 2254, 1) logits.
        min_score: keep detections scoring at least this after the sigmoid.

    Returns:
        Detections, highest score first, in 224x224 input pixels.
    """
    logits = np.clip(raw_scores.reshape(NUM_ANCHORS).astype(np.float64), -_SCORE_CLIP, _SCORE_CLIP)
    scores = 1.0 / (1.0 + np.exp(-logits))
    keep = np.flatnonzero(scores >= min_score)
    if keep.size == 0:
        return []
    reg = raw_boxes.reshape(NUM_ANCHORS, NUM_COORDS)[keep].astype(np.float32)
    anc = anchors()[keep] * INPUT_SIZE
    # Offsets are in input pixels relative to the anchor centre (fixed anchor size 1).
    pts = reg.reshape(-1, NUM_COORDS // 2, 2) + anc[:, None, :]
    centre, wh = pts[:, 0], reg[:, 2:4]
    boxes = np.concatenate([centre - wh / 2.0, centre + wh / 2.0], axis=1)
    return _weighted_nms(scores[keep], boxes, pts[:, 2:])


def _iou(box: NDArray[np.float32], boxes: NDArray[np.float32]) -> NDArray[np.float32]:
    x0 = np.maximum(box[0], boxes[:, 0])
    y0 = np.maximum(box[1], boxes[:, 1])
    x1 = np.minimum(box[2], boxes[:, 2])
    y1 = np.minimum(box[3], boxes[:, 3])
    inter = np.clip(x1 - x0, 0, None) * np.clip(y1 - y0, 0, None)
    area = (box[2] - box[0]) * (box[3] - box[1])
    areas = (boxes[:, 2] - boxes[:, 0]) * (boxes[:, 3] - boxes[:, 1])
    union = area + areas - inter
    return np.where(union > 0, inter / np.maximum(union, 1e-9), 0.0).astype(np.float32)


def _weighted_nms(
    scores: NDArray[np.floating], boxes: NDArray[np.float32], keypoints: NDArray[np.float32]
) -> list[Detection]:
    """mediapipe's WEIGHTED suppression: overlapping candidates are averaged by score."""
    order = np.argsort(-scores, kind="stable")
    remaining = order
    out: list[Detection] = []
    while remaining.size:
        top = remaining[0]
        overlap = _iou(boxes[top], boxes[remaining]) > _NMS_IOU
        overlap[0] = True  # even a degenerate box suppresses itself
        group = remaining[overlap]
        w = scores[group].astype(np.float32)
        w_sum = float(w.sum())
        box = (boxes[group] * w[:, None]).sum(axis=0) / w_sum
        kps = (keypoints[group] * w[:, None, None]).sum(axis=0) / w_sum
        out.append(Detection(float(scores[top]), box.astype(np.float32), kps.astype(np.float32)))
        remaining = remaining[~overlap]
    return out
