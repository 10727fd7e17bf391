"""A child's face where a camera sees it: skeletons for the head-follow tests."""

from __future__ import annotations

import math

import numpy as np

from server.game.head.head_follow import CameraView
from server.vision.skeleton import Joint, Skeleton

SIZE = (640, 480)


def face_at(x: float, y: float) -> Skeleton:
    """A skeleton whose nose is at pixel (x, y), its neck 60 px below, nothing else seen."""
    kp = np.zeros((18, 3), np.float32)
    kp[Joint.NOSE] = (x, y, 0.9)
    kp[Joint.NECK] = (x, y + 60.0, 0.9)
    return Skeleton(kp)


def seen_from(view: CameraView, yaw: float, pitch: float) -> tuple[float, float]:
    """The pixel where a face at (yaw, pitch) from the camera's axis appears (640x480)."""
    focal = (SIZE[0] / 2.0) / math.tan(view.hfov_rad / 2.0)
    return SIZE[0] / 2.0 - focal * math.tan(yaw), SIZE[1] / 2.0 + focal * math.tan(pitch)
