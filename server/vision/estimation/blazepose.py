"""BlazePose full on onnxruntime: person detector, landmark model, following everyone in view.

The pipeline is mediapipe's pose_landmark graph (0.10.14), re-done with OpenCV and numpy:

1. When needed (:mod:`server.vision.estimation.tracking`: nobody followed, someone lost, or every
   ``redetect_every`` frames for newcomers): the detector on a 224x224 letterbox of the frame (black
   padding, i.e. -1 after the [-1, 1] normalisation); its hip-centre and scale keypoints give
   a rotated square region (:func:`server.vision.estimation.crop.roi_from_points`).
2. The landmark model on a 256x256 crop of that region (replicated edges): 39 landmarks
   (33 body points + alignment points), a pose-presence score and 64x64 heatmaps that refine
   the points.
   One crop per person followed.
3. The alignment landmarks 33 and 34 give that person's next region, so the detector stays
   idle while people are followed; a presence under ``min_presence`` loses the person and
   the detector runs again on the same frame.
"""

from __future__ import annotations

import dataclasses
import logging
import math
import time
from pathlib import Path

import cv2
import numpy as np
from numpy.typing import NDArray

from server.vision.estimation.blazepose_decode import INPUT_SIZE as DETECTOR_SIZE
from server.vision.estimation.blazepose_decode import NUM_ANCHORS, Detection, decode
from server.vision.estimation.crop import Letterbox, Roi, crop, crop_to_image, roi_from_points
from server.vision.estimation.estimator import BlazePoseConfig
from server.vision.estimation.one_euro import OneEuroParams
from server.vision.estimation.onnx_session import check_input, find_outputs, open_session
from server.vision.estimation.tracking import MultiPersonTracker
from server.vision.observation import Box
from server.vision.skeleton import DEFAULT_CONFIDENCE_THRESHOLD, NUM_JOINTS, Skeleton

logger = logging.getLogger(__name__)

LANDMARK_SIZE = 256
NUM_LANDMARKS = 39  # 33 body landmarks, then alignment points (33: hip centre, 34: scale)
NUM_BODY = 33
HEATMAP_SIZE = 64
HEATMAP_KERNEL = 7
HEATMAP_MIN_CONFIDENCE = 0.5
MIN_ROI_PIXELS = 8.0
TILE_FRACTION = 0.6

# COCO-18 index -> BlazePose-33 index (-1: the neck, derived from the shoulders).
BLAZEPOSE_TO_COCO18: tuple[int, ...] = (
    0, -1, 12, 14, 16, 11, 13, 15, 24, 26, 28, 23, 25, 27, 5, 2, 8, 7,
)  # fmt: skip
_COCO_IDX = np.array([i for i, b in enumerate(BLAZEPOSE_TO_COCO18) if b >= 0])
_BP_IDX = np.array([b for b in BLAZEPOSE_TO_COCO18 if b >= 0])


def _sigmoid(x: NDArray[np.float32]) -> NDArray[np.float32]:
    return np.asarray(1.0 / (1.0 + np.exp(-np.clip(x, -80.0, 80.0))), dtype=np.float32)


class BlazePoseDetector:
    """The BlazePose person detector on full frames, results in frame pixels.

    Also used by :mod:`server.vision.estimation.onnx_topdown` to find the person box.
    """

    def __init__(self, path: Path, *, threads: int, min_score: float) -> None:
        """Open and check the model.

        Raises:
            ModelLoadError: the file is missing, unreadable, or not the detector.
        """
        self.path = path
        self.min_score = min_score
        self._session = open_session(self.path, threads=threads, what="BlazePose detector")
        what = "BlazePose detector"
        self._input = check_input(
            self._session, self.path, what, (1, DETECTOR_SIZE, DETECTOR_SIZE, 3)
        )
        self._outputs = find_outputs(
            self._session, self.path, what, [(1, NUM_ANCHORS, 12), (1, NUM_ANCHORS, 1)]
        )
        self._rgb = np.empty((DETECTOR_SIZE, DETECTOR_SIZE, 3), np.uint8)
        self._tensor = np.empty((1, DETECTOR_SIZE, DETECTOR_SIZE, 3), np.float32)
        self.runs = 0

    def warm_up(self) -> None:
        """One inference on zeros (not counted as a run)."""
        self._session.run(self._outputs, {self._input: np.zeros_like(self._tensor)})

    def detect_all(self, frame_bgr: NDArray[np.uint8], look: int | None = None) -> list[Detection]:
        """Everyone the detector finds: on the whole frame and on two overlapping halves.

        BlazePose's detector is made for one prominent person: on the whole (letterboxed)
        frame a second person often scores under the threshold. On a landscape frame it
        also looks at the left and right 60 % (people twice as large for it). Best first,
        frame pixels; the same person may be found more than once (the tracker keeps one:
        a detection is only a candidate until the landmark model confirms it).

        Args:
            frame_bgr: the frame.
            look: only one of the looks (taken modulo their number: whole, left, right),
                so that a tracker spreads them over frames; all of them when None.
        """
        h, w = frame_bgr.shape[:2]
        tile = int(w * TILE_FRACTION)
        looks = [(0, w)] + ([(0, tile), (w - tile, w)] if w > h * 1.2 else [])
        if look is not None:
            looks = [looks[look % len(looks)]]
        found: list[Detection] = []
        for x0, x1 in looks:
            shift = np.array([x0, 0], np.float32)
            for d in self.detect(frame_bgr[:, x0:x1] if (x0, x1) != (0, w) else frame_bgr):
                found.append(Detection(d.score, d.box + np.tile(shift, 2), d.keypoints + shift))
        found.sort(key=lambda d: -d.score)
        return found

    def detect(self, frame_bgr: NDArray[np.uint8]) -> list[Detection]:
        """People in the frame, best first, box and keypoints in frame pixels."""
        h, w = frame_bgr.shape[:2]
        lb = Letterbox.fit(w, h, DETECTOR_SIZE)
        boxed = cv2.warpAffine(
            frame_bgr,
            lb.matrix(),
            (DETECTOR_SIZE, DETECTOR_SIZE),
            flags=cv2.INTER_LINEAR,
            borderMode=cv2.BORDER_CONSTANT,
            borderValue=(0, 0, 0),
        )
        cv2.cvtColor(boxed, cv2.COLOR_BGR2RGB, dst=self._rgb)
        np.multiply(self._rgb, np.float32(1.0 / 127.5), out=self._tensor[0])
        self._tensor -= np.float32(1.0)
        raw_boxes, raw_scores = self._session.run(self._outputs, {self._input: self._tensor})
        self.runs += 1
        found = decode(raw_boxes, raw_scores, self.min_score)
        return [
            Detection(
                d.score,
                lb.to_image(d.box.reshape(2, 2)).reshape(4),
                lb.to_image(d.keypoints),
            )
            for d in found
        ]


def detection_roi(det: Detection) -> Roi:
    """The landmark model's region for a detection (hip centre and full-body scale point)."""
    return roi_from_points(det.keypoints[0], det.keypoints[1])


def roi_box(roi: Roi) -> Box:
    """The axis-aligned box of a region (its rotation ignored: the square's own extent)."""
    half = roi.size / 2.0
    return (roi.cx - half, roi.cy - half, roi.cx + half, roi.cy + half)


class BlazePoseEstimator(MultiPersonTracker[Roi]):
    """BlazePose full, following everyone in view (module docstrings here and in
    :mod:`server.vision.estimation.tracking`). Its skeletons carry
    BlazePose's 33 landmarks in ``extras["blazepose33"]`` (x, y, confidence).

    Attributes:
        name: ``"blazepose"``.
        last_timings: ms of the last :meth:`estimate` per stage (``detector``, ``landmarks``,
            ``postprocess``).
        detector_runs: detector inferences since load.
    """

    name = "blazepose"

    def __init__(
        self, config: BlazePoseConfig, *, threshold: float = DEFAULT_CONFIDENCE_THRESHOLD
    ) -> None:
        """Open both models, check their shapes, and warm them up.

        The warm-up runs each model once on zeros: onnxruntime allocates its memory arenas
        and prepares kernels on the first run, which takes several times longer than the
        next ones, and that pause must not land on the first camera frame.

        Raises:
            ModelLoadError: a model file is missing, unreadable, or of the wrong shape.
        """
        self.config = config
        self.threshold = threshold
        self.detector = BlazePoseDetector(
            config.detector_path, threads=config.threads, min_score=config.min_detection_score
        )
        # The looks for newcomers while people are followed: one thread, run on the
        # low-priority thread of server/vision/estimation/detect_ahead.py (its own buffers, too).
        self._ahead_detector = BlazePoseDetector(
            config.detector_path, threads=1, min_score=config.min_detection_score
        )
        path = config.landmark_path
        what = "BlazePose landmark"
        self._session = open_session(path, threads=config.threads, what=what)
        self._input = check_input(self._session, path, what, (1, LANDMARK_SIZE, LANDMARK_SIZE, 3))
        self._outputs = find_outputs(
            self._session,
            path,
            what,
            [(1, NUM_LANDMARKS * 5), (1, 1), (1, HEATMAP_SIZE, HEATMAP_SIZE, NUM_LANDMARKS)],
        )
        # A model with a symbolic batch dimension takes every followed person's crop at once.
        self._batches = not isinstance(self._session.get_inputs()[0].shape[0], int)
        self._crop = np.empty((LANDMARK_SIZE, LANDMARK_SIZE, 3), np.uint8)
        self._rgb = np.empty_like(self._crop)
        slots = config.max_people if self._batches else 1
        self._tensor = np.empty((slots, LANDMARK_SIZE, LANDMARK_SIZE, 3), np.float32)
        super().__init__(
            max_people=config.max_people,
            redetect_every=config.redetect_every,
            smoothing=OneEuroParams(config.min_cutoff, config.beta) if config.smoothing else None,
        )
        self.detector.warm_up()
        self._ahead_detector.warm_up()
        self._session.run(self._outputs, {self._input: np.zeros_like(self._tensor[:1])})
        if self._batches:  # each batch size allocates its own buffers on its first run
            for n in range(2, slots + 1):
                self._session.run(self._outputs, {self._input: np.zeros_like(self._tensor[:n])})
        logger.info("BlazePose loaded: %s, %s", config.detector_path, path)

    @property
    def detector_runs(self) -> int:
        """Detector inferences since load (the warm-up is not counted)."""
        return self.detector.runs + self._ahead_detector.runs

    def _detect(self, frame_bgr: NDArray[np.uint8], look: int | None) -> list[Roi]:
        """The regions of the people the detector finds, most confident first."""
        return [detection_roi(d) for d in self.detector.detect_all(frame_bgr, look)]

    def _detect_ahead(self, frame_bgr: NDArray[np.uint8], look: int | None) -> list[Roi]:
        return [detection_roi(d) for d in self._ahead_detector.detect_all(frame_bgr, look)]

    def _region_box(self, region: Roi) -> Box:
        return roi_box(region)

    def _shift(self, region: Roi, dx: float, dy: float) -> Roi:
        return dataclasses.replace(
            region, cx=region.cx + dx * region.size, cy=region.cy + dy * region.size
        )

    def _follow(
        self, frame_bgr: NDArray[np.uint8], roi: Roi, timings: dict[str, float]
    ) -> tuple[Skeleton, Roi] | None:
        """The landmark model on ``roi``: the skeleton and the next frame's region, or None
        when nobody is there."""
        return self._follow_all(frame_bgr, [roi], timings)[0]

    def _follow_all(
        self, frame_bgr: NDArray[np.uint8], rois: list[Roi], timings: dict[str, float]
    ) -> list[tuple[Skeleton, Roi] | None]:
        """The landmark model on every region at once: one inference on a batch of crops
        when the model takes a batch (two inferences of one crop each cost more, on two
        cores, than one of two), else one inference per crop."""
        usable = [i for i, roi in enumerate(rois) if _usable(roi)]
        results: list[tuple[Skeleton, Roi] | None] = [None] * len(rois)
        step = len(self._tensor)  # the batch the model takes: 1, or max_people
        for start in range(0, len(usable), step):
            chunk = usable[start : start + step]
            t0 = time.perf_counter()
            tensor = self._tensor[: len(chunk)]
            for slot, i in enumerate(chunk):
                self._fill(frame_bgr, rois[i], tensor[slot])
            raw, flag, heatmap = self._session.run(self._outputs, {self._input: tensor})
            t1 = time.perf_counter()
            timings["landmarks"] += (t1 - t0) * 1000.0
            for slot, i in enumerate(chunk):
                results[i] = self._decode(
                    np.asarray(raw)[slot],
                    np.asarray(flag)[slot],
                    np.asarray(heatmap)[slot],
                    rois[i],
                )
            timings["postprocess"] += (time.perf_counter() - t1) * 1000.0
        return results

    def _fill(self, frame_bgr: NDArray[np.uint8], roi: Roi, out: NDArray[np.float32]) -> None:
        """The model's input for one region: the crop, RGB, in [0, 1]."""
        crop(frame_bgr, roi, LANDMARK_SIZE, out=self._crop)
        cv2.cvtColor(self._crop, cv2.COLOR_BGR2RGB, dst=self._rgb)
        np.multiply(self._rgb, np.float32(1.0 / 255.0), out=out)

    def _decode(
        self,
        raw: NDArray[np.float32],
        flag: NDArray[np.float32],
        heatmap: NDArray[np.float32],
        roi: Roi,
    ) -> tuple[Skeleton, Roi] | None:
        """One crop's outputs to the skeleton in frame pixels and the next region."""
        presence = float(np.asarray(flag).reshape(-1)[0])
        if not presence >= self.config.min_presence:
            return None
        lms = np.asarray(raw, dtype=np.float32).reshape(NUM_LANDMARKS, 5)
        xy = (lms[:, :2] * np.float32(1.0 / LANDMARK_SIZE)).astype(np.float32)
        if self.config.refine_with_heatmap:
            xy = refine_from_heatmap(xy, np.asarray(heatmap, dtype=np.float32))
        points = crop_to_image(xy * LANDMARK_SIZE, roi, LANDMARK_SIZE)
        conf = np.minimum(_sigmoid(lms[:NUM_BODY, 3]), _sigmoid(lms[:NUM_BODY, 4]))
        body = np.concatenate([points[:NUM_BODY], conf[:, None]], axis=1).astype(np.float32)
        # Depth is on the crop's x scale: to image pixels like x (server/vision/recognition/evidence.py).
        depth = np.zeros((NUM_BODY, 3), np.float32)
        depth[:, 0] = lms[:NUM_BODY, 2] * np.float32(roi.size / LANDMARK_SIZE)
        depth[:, 2] = conf
        skeleton = to_skeleton(body, self.threshold, depth)
        return skeleton, roi_from_points(points[33], points[34])


def _usable(roi: Roi) -> bool:
    """A region the landmark model can look at (big enough, finite)."""
    return roi.size >= MIN_ROI_PIXELS and math.isfinite(roi.cx + roi.cy + roi.rotation)


def refine_from_heatmap(
    xy: NDArray[np.float32],
    heatmap: NDArray[np.float32],
    kernel: int = HEATMAP_KERNEL,
    min_confidence: float = HEATMAP_MIN_CONFIDENCE,
) -> NDArray[np.float32]:
    """Landmarks moved to the score-weighted centre of their heatmap window.

    mediapipe's RefineLandmarksFromHeatmapCalculator: for each landmark, a ``kernel``-wide
    window of the sigmoid of its heatmap around the point; when the window's peak reaches
    ``min_confidence`` the point moves to the window's weighted mean. Points outside the
    heatmap stay.

    Args:
        xy: (N, 2) landmark positions in [0, 1] of the crop.
        heatmap: (H, W, N) logits.
    """
    h, w, n = heatmap.shape
    col = (xy[:, 0] * w).astype(np.int64)
    row = (xy[:, 1] * h).astype(np.int64)
    inside = (col >= 0) & (col < w) & (row >= 0) & (row < h)
    off = np.arange(kernel) - (kernel - 1) // 2
    rows = row[:, None] + off[None, :]
    cols = col[:, None] + off[None, :]
    valid = (
        ((rows >= 0) & (rows < h))[:, :, None]
        & ((cols >= 0) & (cols < w))[:, None, :]
        & inside[:, None, None]
    )
    ch = np.arange(n)[:, None, None]
    vals = heatmap[np.clip(rows, 0, h - 1)[:, :, None], np.clip(cols, 0, w - 1)[:, None, :], ch]
    conf = np.where(valid, _sigmoid(vals), 0.0)
    total = conf.sum(axis=(1, 2))
    peak = conf.max(axis=(1, 2))
    ok = (peak >= min_confidence) & (total > 0)
    safe = np.where(total > 0, total, 1.0)
    ref_x = (conf * cols[:, None, :]).sum(axis=(1, 2)) / safe / w
    ref_y = (conf * rows[:, :, None]).sum(axis=(1, 2)) / safe / h
    out = xy.copy()
    out[ok, 0] = ref_x[ok]
    out[ok, 1] = ref_y[ok]
    return out


def to_skeleton(
    body: NDArray[np.float32], threshold: float, depth: NDArray[np.float32] | None = None
) -> Skeleton:
    """A COCO-18 skeleton from BlazePose's 33 (x, y, confidence) rows.

    The neck is the shoulders' midpoint; all 33 points (hands, mouth corners, ...) are kept
    in ``extras["blazepose33"]`` for recognisers that look at the face and hands, and their
    depth, when given, in ``extras["blazepose33_z"]`` (z in image pixels in column 0,
    smaller is nearer; the confidence in column 2).
    """
    kp = np.zeros((NUM_JOINTS, 3), np.float32)
    kp[_COCO_IDX] = body[_BP_IDX]
    base = Skeleton.from_array(kp, threshold)
    extras = {"blazepose33": body}
    if depth is not None:
        extras["blazepose33_z"] = depth
    return Skeleton(base.keypoints, threshold, extras)
