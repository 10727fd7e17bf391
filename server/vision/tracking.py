"""The two-stage tracking step shared by the top-down estimators.

A person detector is slow and a landmark model on the person's crop is fast, so a top-down
estimator follows the person: it runs the landmark model on the region derived from the last
frame, and runs the detector only when there is no region or the person was lost in it — then
on the same frame, so a lost person costs one frame's extra latency, not a missed frame.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import TypeVar

import numpy as np
from numpy.typing import NDArray

from server.vision.skeleton import Skeleton

Region = TypeVar("Region")


def usable_frame(frame_bgr: NDArray[np.uint8]) -> bool:
    """Whether a frame can hold a person: False for an empty image.

    Raises:
        ValueError: the frame is not H x W x 3.
    """
    if frame_bgr.ndim != 3 or frame_bgr.shape[2] != 3:
        raise ValueError(f"expected an H x W x 3 BGR image, got shape {frame_bgr.shape}")
    return bool(frame_bgr.shape[0] > 0 and frame_bgr.shape[1] > 0)


def follow_or_detect(
    tracked: Region | None,
    detect: Callable[[], Region | None],
    follow: Callable[[Region], Skeleton | None],
    timings: dict[str, float],
) -> Skeleton | None:
    """One frame of tracking.

    Args:
        tracked: the region the person was followed into from the last frame, if any.
        detect: runs the person detector on this frame; the region of the person, or None.
        follow: runs the landmark model on a region; the skeleton, or None when nobody is
            there. On success it also records the region for the next frame (the caller's
            tracking state); on None the caller must forget it.
        timings: the detector's time is added to ``timings["detector"]`` (milliseconds).

    Returns:
        The person's skeleton, or None when nobody was found.
    """
    if tracked is not None:
        skeleton = follow(tracked)
        if skeleton is not None:
            return skeleton
    t0 = time.perf_counter()
    region = detect()
    timings["detector"] += (time.perf_counter() - t0) * 1000.0
    return None if region is None else follow(region)
