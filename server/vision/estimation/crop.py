"""Rotated square regions of interest and the affine crops that feed the landmark model.

Conventions follow mediapipe (rect_transformation, image_to_tensor): the region's corners map
to the corners of the output tensor, the rotation is in radians, clockwise on screen (image
y points down), and 0 means the person is upright.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np
from numpy.typing import NDArray


@dataclass(frozen=True, slots=True)
class Roi:
    """A square region of the source image, in pixels.

    Attributes:
        cx, cy: centre.
        size: side length.
        rotation: radians; the crop is turned by this so that the person stands upright.
    """

    cx: float
    cy: float
    size: float
    rotation: float


def normalize_radians(angle: float) -> float:
    """``angle`` wrapped into [-pi, pi)."""
    return angle - 2.0 * math.pi * math.floor((angle + math.pi) / (2.0 * math.pi))


def roi_from_points(
    center: NDArray[np.floating], scale_point: NDArray[np.floating], *, enlarge: float = 1.25
) -> Roi:
    """The region mediapipe derives from two alignment points.

    As in AlignmentPointsRectsCalculator (target angle 90 degrees) followed by
    RectTransformationCalculator (square_long, scale 1.25): the square is centred on
    ``center``, its side is twice the distance to ``scale_point`` times ``enlarge``, and it is
    rotated so that ``scale_point`` lies straight above ``center``.

    Args:
        center: (x, y) pixels; BlazePose's hip centre.
        scale_point: (x, y) pixels; the point whose distance gives the person's extent.
        enlarge: factor on the side length.
    """
    x0, y0 = float(center[0]), float(center[1])
    x1, y1 = float(scale_point[0]), float(scale_point[1])
    size = 2.0 * math.hypot(x1 - x0, y1 - y0) * enlarge
    rotation = normalize_radians(math.pi / 2.0 - math.atan2(-(y1 - y0), x1 - x0))
    return Roi(x0, y0, size, rotation)


def crop_matrix(roi: Roi, out_size: int) -> NDArray[np.float64]:
    """The 2x3 affine matrix taking source pixels to ``out_size`` x ``out_size`` crop pixels."""
    c, s = math.cos(roi.rotation), math.sin(roi.rotation)
    k = out_size / roi.size
    # dst = k * R(-rotation) (src - centre) + out_size / 2
    a = np.array([[k * c, k * s], [-k * s, k * c]])
    half = out_size / 2.0
    b = np.array([half, half]) - a @ np.array([roi.cx, roi.cy])
    return np.hstack([a, b[:, None]])


def crop_to_image(points: NDArray[np.floating], roi: Roi, out_size: int) -> NDArray[np.float32]:
    """Crop pixel coordinates (N, 2) back to source-image pixels."""
    c, s = math.cos(roi.rotation), math.sin(roi.rotation)
    k = roi.size / out_size
    d = (np.asarray(points, dtype=np.float64) - out_size / 2.0) * k
    x = roi.cx + c * d[:, 0] - s * d[:, 1]
    y = roi.cy + s * d[:, 0] + c * d[:, 1]
    return np.stack([x, y], axis=1).astype(np.float32)


def crop(
    frame: NDArray[np.uint8], roi: Roi, out_size: int, out: NDArray[np.uint8] | None = None
) -> NDArray[np.uint8]:
    """The region as an ``out_size`` square, edges outside the image replicated.

    Replicated edges rather than black: black padding moved keypoints by ~27 px against
    mediapipe's own output, replicated edges ~3.6 px (pose-models note).

    Args:
        frame: source image.
        roi: the region.
        out_size: side of the result in pixels.
        out: optional buffer of shape (out_size, out_size, channels) to write into.
    """
    m = crop_matrix(roi, out_size)
    if out is None:
        return np.asarray(
            cv2.warpAffine(
                frame,
                m,
                (out_size, out_size),
                flags=cv2.INTER_LINEAR,
                borderMode=cv2.BORDER_REPLICATE,
            )
        )
    cv2.warpAffine(
        frame,
        m,
        (out_size, out_size),
        dst=out,
        flags=cv2.INTER_LINEAR,
        borderMode=cv2.BORDER_REPLICATE,
    )
    return out


@dataclass(frozen=True, slots=True)
class Letterbox:
    """Scale and offset that fit an image into a square, centred, aspect ratio kept."""

    scale: float
    pad_x: float
    pad_y: float

    @classmethod
    def fit(cls, width: int, height: int, size: int) -> Letterbox:
        scale = size / max(width, height)
        return cls(scale, (size - width * scale) / 2.0, (size - height * scale) / 2.0)

    def matrix(self) -> NDArray[np.float64]:
        """2x3 affine matrix from image pixels to letterboxed pixels."""
        return np.array([[self.scale, 0.0, self.pad_x], [0.0, self.scale, self.pad_y]])

    def to_image(self, points: NDArray[np.floating]) -> NDArray[np.float32]:
        """Letterboxed pixel coordinates (..., 2) back to image pixels."""
        p = np.asarray(points, dtype=np.float32)
        return np.stack(
            [(p[..., 0] - self.pad_x) / self.scale, (p[..., 1] - self.pad_y) / self.scale],
            axis=-1,
        ).astype(np.float32)
