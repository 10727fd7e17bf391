"""The two-stage tracking step shared by the top-down estimators.

A person detector is slow and a landmark model on the person's crop is fast, so a top-down
estimator follows the person: it runs the landmark model on the region derived from the last
frame, and runs the detector only when there is no region or the person was lost in it — then
on the same frame, so a lost person costs one frame's extra latency, not a missed frame.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Generic, TypeVar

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


def stage_timings() -> dict[str, float]:
    """Zeroed per-stage times of one frame (ms): detector, landmarks, postprocess."""
    return {"detector": 0.0, "landmarks": 0.0, "postprocess": 0.0}


class TrackingEstimator(Generic[Region]):
    """The frame loop of a top-down estimator that follows one person.

    Subclasses give the person detector (:meth:`_detect`) and the landmark model on a region
    (:meth:`_follow`, which records the region to follow next in ``self._tracked``).

    Attributes:
        last_timings: ms of the last :meth:`estimate` per stage (``detector``,
            ``landmarks``, ``postprocess``).
    """

    def __init__(self) -> None:
        self._tracked: Region | None = None
        self.last_timings: dict[str, float] = stage_timings()

    def reset(self) -> None:
        """Forget the tracked person: the next frame runs the detector."""
        self._tracked = None

    def estimate(self, frame_bgr: NDArray[np.uint8]) -> list[Skeleton]:
        """The tracked (or newly detected) person's skeleton, or ``[]``.

        Args:
            frame_bgr: H x W x 3 uint8 BGR image.

        Returns:
            At most one COCO-18 skeleton in frame pixels.

        Raises:
            ValueError: the frame is not H x W x 3.
        """
        timings = stage_timings()
        self.last_timings = timings
        skeleton = None
        if usable_frame(frame_bgr):
            skeleton = follow_or_detect(
                self._tracked,
                lambda: self._detect(frame_bgr),
                lambda region: self._follow(frame_bgr, region, timings),
                timings,
            )
        if skeleton is None:
            self._tracked = None
            return []
        return [skeleton]

    def _detect(self, frame_bgr: NDArray[np.uint8]) -> Region | None:
        """The region of the person the detector finds in the frame, or None."""
        raise NotImplementedError

    def _follow(
        self, frame_bgr: NDArray[np.uint8], region: Region, timings: dict[str, float]
    ) -> Skeleton | None:
        """The skeleton in ``region`` (setting ``self._tracked`` for the next frame), or None."""
        raise NotImplementedError
