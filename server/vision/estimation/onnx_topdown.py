"""A generic top-down ONNX keypoint model (e.g. COCO-17 heatmaps or RTMPose SimCC).

The BlazePose detector finds the person; the keypoint model runs on an axis-aligned crop of
the person's box resized to the model's input (RGB, mean/std normalised, NCHW). Two output
kinds are decoded, told apart by their shapes:

- heatmaps ``(1, K, h, w)``: arg-max per channel with a quarter-pixel shift towards the
  higher neighbour, score = the peak value;
- SimCC ``(1, K, W * r)`` and ``(1, K, H * r)``: arg-max of each 1-D distribution divided by
  the split ratio ``r``, score = the lower of the two peaks.

Keypoints map to COCO-18 through the configured layout. The next frame's box comes from the
confident keypoints, so the detector runs only when too few are left (and every
``redetect_every`` frames for newcomers); every person in view is followed
(:mod:`server.vision.estimation.tracking`).
"""

from __future__ import annotations

import logging
import math
import time
from dataclasses import dataclass

import cv2
import numpy as np
from numpy.typing import NDArray

from server.vision.estimation.blazepose import BlazePoseDetector, detection_roi
from server.vision.estimation.estimator import ModelLoadError, OnnxTopDownConfig
from server.vision.estimation.one_euro import OneEuroParams
from server.vision.estimation.onnx_session import check_input, open_session
from server.vision.estimation.tracking import MultiPersonTracker
from server.vision.observation import Box as BoxXY
from server.vision.skeleton import DEFAULT_CONFIDENCE_THRESHOLD, NUM_JOINTS, Skeleton

logger = logging.getLogger(__name__)

_WHAT = "top-down keypoint"


@dataclass(frozen=True, slots=True)
class Box:
    """An axis-aligned box in frame pixels: centre and size."""

    cx: float
    cy: float
    w: float
    h: float


class OnnxTopDownEstimator(MultiPersonTracker[Box]):
    """A top-down ONNX keypoint model on BlazePose person boxes, following everyone in view.

    Attributes:
        name: ``"onnx-topdown"``.
        last_timings: ms of the last :meth:`estimate` per stage (``detector``, ``landmarks``
            for crop and keypoint model, ``postprocess``).
    """

    name = "onnx-topdown"

    def __init__(
        self, config: OnnxTopDownConfig, *, threshold: float = DEFAULT_CONFIDENCE_THRESHOLD
    ) -> None:
        """Open the detector and the keypoint model, check shapes, warm both up once.

        The warm-up runs each model on zeros because onnxruntime's first run allocates and
        prepares kernels, several times slower than the next; it must not land on a frame.

        Raises:
            ModelLoadError: a model file is missing, unreadable, or its inputs/outputs do not
                fit the configuration.
        """
        self.config = config
        self.threshold = threshold
        path = config.model_path
        try:
            self.mapping = config.mapping()
        except ValueError as exc:
            raise ModelLoadError(f"{path}: {exc}") from exc
        self.detector = BlazePoseDetector(
            config.detector_path, threads=config.threads, min_score=config.min_detection_score
        )
        self._session = open_session(path, threads=config.threads, what=_WHAT)
        shape = self._session.get_inputs()[0].shape if self._session.get_inputs() else []
        size = config.input_size
        if size is None and len(shape) == 4 and all(isinstance(d, int) for d in shape[2:]):
            size = (int(shape[3]), int(shape[2]))
        if size is None:
            raise ModelLoadError(
                f"{path}: input size is not fixed in the model ({shape}); set input_size"
            )
        self.input_w, self.input_h = size
        self._input = check_input(self._session, path, _WHAT, (1, 3, self.input_h, self.input_w))
        self._outputs, self._kind, self.num_keypoints = self._check_outputs()
        if max(self.mapping) >= self.num_keypoints:
            raise ModelLoadError(
                f"{path}: keypoint layout needs index {max(self.mapping)}, "
                f"the model has {self.num_keypoints} keypoints"
            )
        self._mean = np.asarray(config.mean, np.float32)
        self._inv_std = 1.0 / np.asarray(config.std, np.float32)
        super().__init__(
            max_people=config.max_people,
            redetect_every=config.redetect_every,
            smoothing=OneEuroParams(config.min_cutoff, config.beta) if config.smoothing else None,
        )
        self.detector.warm_up()
        zeros = np.zeros((1, 3, self.input_h, self.input_w), np.float32)
        self._session.run(self._outputs, {self._input: zeros})
        logger.info(
            "top-down model loaded: %s (%s, %d keypoints)", path, self._kind, self.num_keypoints
        )

    def _check_outputs(self) -> tuple[list[str], str, int]:
        path = self.config.model_path
        outs = [(str(o.name), list(o.shape)) for o in self._session.get_outputs()]
        if len(outs) == 1 and len(outs[0][1]) == 4:
            return [outs[0][0]], "heatmap", int(outs[0][1][1])
        if len(outs) >= 2 and all(len(s) == 3 for _, s in outs[:2]):
            (nx, sx), (ny, sy) = outs[0], outs[1]
            r = self.config.simcc_split_ratio
            if sx[2] == round(self.input_w * r) and sy[2] == round(self.input_h * r):
                return [nx, ny], "simcc", int(sx[1])
        raise ModelLoadError(
            f"{path} is not a {_WHAT} model: expected heatmaps (1, K, h, w) or SimCC outputs "
            f"(1, K, {round(self.input_w * self.config.simcc_split_ratio)}) and "
            f"(1, K, {round(self.input_h * self.config.simcc_split_ratio)}), found {outs}"
        )

    @property
    def detector_runs(self) -> int:
        """Detector inferences since load (the warm-up is not counted)."""
        return self.detector.runs

    def _detect(self, frame_bgr: NDArray[np.uint8], look: int | None) -> list[Box]:
        """Square boxes around the people the detector finds, most confident first."""
        boxes = []
        for det in self.detector.detect_all(frame_bgr, look):
            roi = detection_roi(det)
            # The ROI already holds mediapipe's 1.25 margin around the whole body.
            boxes.append(Box(roi.cx, roi.cy, roi.size, roi.size))
        return boxes

    def _region_box(self, region: Box) -> BoxXY:
        return (
            region.cx - region.w / 2,
            region.cy - region.h / 2,
            region.cx + region.w / 2,
            region.cy + region.h / 2,
        )

    def _follow(
        self, frame_bgr: NDArray[np.uint8], box: Box, timings: dict[str, float]
    ) -> tuple[Skeleton, Box] | None:
        t0 = time.perf_counter()
        # Widen the box to the model's aspect ratio so that the crop is not distorted.
        aspect = self.input_w / self.input_h
        w, h = (box.h * aspect, box.h) if box.w / box.h < aspect else (box.w, box.w / aspect)
        if not (w > 1.0 and h > 1.0 and math.isfinite(box.cx + box.cy)):
            return None
        sx, sy = self.input_w / w, self.input_h / h
        m = np.array(
            [[sx, 0.0, self.input_w / 2 - sx * box.cx], [0.0, sy, self.input_h / 2 - sy * box.cy]]
        )
        patch = cv2.warpAffine(
            frame_bgr,
            m,
            (self.input_w, self.input_h),
            flags=cv2.INTER_LINEAR,
            borderMode=cv2.BORDER_CONSTANT,
            borderValue=(0, 0, 0),
        )
        rgb = cv2.cvtColor(patch, cv2.COLOR_BGR2RGB).astype(np.float32)
        tensor = ((rgb - self._mean) * self._inv_std).transpose(2, 0, 1)[None]
        outs = self._session.run(self._outputs, {self._input: np.ascontiguousarray(tensor)})
        t1 = time.perf_counter()
        timings["landmarks"] += (t1 - t0) * 1000.0

        if self._kind == "heatmap":
            xy, conf = decode_heatmaps(np.asarray(outs[0], np.float32)[0])
            hm_h, hm_w = np.asarray(outs[0]).shape[2:]
            xy = xy * np.array([self.input_w / hm_w, self.input_h / hm_h], np.float32)
        else:
            xy, conf = decode_simcc(
                np.asarray(outs[0], np.float32)[0],
                np.asarray(outs[1], np.float32)[0],
                self.config.simcc_split_ratio,
            )
        # Model input pixels -> frame pixels.
        img = np.stack(
            [
                (xy[:, 0] - self.input_w / 2) / sx + box.cx,
                (xy[:, 1] - self.input_h / 2) / sy + box.cy,
            ],
            axis=1,
        )
        conf = np.clip(conf, 0.0, 1.0)
        kp = np.zeros((NUM_JOINTS, 3), np.float32)
        for coco, idx in enumerate(self.mapping):
            if idx >= 0:
                kp[coco] = (img[idx, 0], img[idx, 1], conf[idx])
        skeleton = Skeleton.from_array(kp, self.threshold)
        good = conf >= self.threshold
        if int(good.sum()) < self.config.min_keypoints:
            timings["postprocess"] += (time.perf_counter() - t1) * 1000.0
            return None
        lo, hi = img[good].min(axis=0), img[good].max(axis=0)
        side = float(max(hi[0] - lo[0], hi[1] - lo[1])) * self.config.box_padding
        timings["postprocess"] += (time.perf_counter() - t1) * 1000.0
        return skeleton, Box(float(lo[0] + hi[0]) / 2, float(lo[1] + hi[1]) / 2, side, side)


def decode_heatmaps(
    heatmaps: NDArray[np.float32],
) -> tuple[NDArray[np.float32], NDArray[np.float32]]:
    """(K, h, w) heatmaps -> (K, 2) heatmap-pixel positions and (K,) peak scores."""
    k, h, w = heatmaps.shape
    flat = heatmaps.reshape(k, -1)
    idx = flat.argmax(axis=1)
    conf = flat[np.arange(k), idx].astype(np.float32)
    x = (idx % w).astype(np.float32)
    y = (idx // w).astype(np.float32)
    xi, yi = x.astype(np.int64), y.astype(np.int64)
    ks = np.arange(k)
    # Quarter-pixel shift towards the higher neighbour (the usual heatmap refinement).
    inner_x = (xi > 0) & (xi < w - 1)
    inner_y = (yi > 0) & (yi < h - 1)
    dx = np.zeros(k, np.float32)
    dy = np.zeros(k, np.float32)
    cx = np.clip(xi, 1, w - 2) if w > 2 else xi
    cy = np.clip(yi, 1, h - 2) if h > 2 else yi
    if w > 2:
        dx = np.where(
            inner_x, np.sign(heatmaps[ks, yi, cx + 1] - heatmaps[ks, yi, cx - 1]) * 0.25, 0.0
        )
    if h > 2:
        dy = np.where(
            inner_y, np.sign(heatmaps[ks, cy + 1, xi] - heatmaps[ks, cy - 1, xi]) * 0.25, 0.0
        )
    return np.stack([x + dx, y + dy], axis=1).astype(np.float32), conf


def decode_simcc(
    simcc_x: NDArray[np.float32], simcc_y: NDArray[np.float32], split_ratio: float
) -> tuple[NDArray[np.float32], NDArray[np.float32]]:
    """SimCC (K, Wr) and (K, Hr) -> (K, 2) input-pixel positions and (K,) scores."""
    ix, iy = simcc_x.argmax(axis=1), simcc_y.argmax(axis=1)
    k = np.arange(simcc_x.shape[0])
    conf = np.minimum(simcc_x[k, ix], simcc_y[k, iy]).astype(np.float32)
    xy = np.stack([ix, iy], axis=1).astype(np.float32) / np.float32(split_ratio)
    return xy, conf
