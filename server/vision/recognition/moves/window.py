"""The shared design of the movement recognisers: a sliding window of frames, scored whole.

A movement cannot be told from one frame. Every recogniser here keeps the last
``window_s`` seconds of skeletons (:class:`FrameWindow`: times and joints, NaN where a
joint was not seen) and scores the whole window in [0, 1] each frame, from the movement's
definition in plain words (rhymes/poses.yaml). A score is a product of parts, each a ramp
from "not at all" to "fully" on one measured fact of the definition (how many times the
hands met, how high the knee came, ...), so the weakest part decides and
:attr:`WindowRecogniser.last_details` says which part fell short: the coaching phrase
comes from it (server/vision/recognition/moves/coaching.py).

Lengths are in shoulder widths (the body's own size, so children and adults, near and far,
are measured alike); times in seconds, on the frames' own times, so a changing frame rate
only thins the data.
"""

from __future__ import annotations

import logging
import math
import threading
from collections import deque
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
from numpy.typing import NDArray

from server.library.shipped import movement_pose_id
from server.vision.skeleton import NUM_JOINTS, Joint, Skeleton

logger = logging.getLogger(__name__)

# A gap this long between frames is a break in the movement, not a slow camera.
MAX_GAP_S = 0.5


def ramp(value: float, bounds: tuple[float, float]) -> float:
    """0 at or below ``bounds[0]``, 1 at or above ``bounds[1]``, linear between (a falling
    ramp when the bounds are given high first)."""
    lo, hi = bounds
    if not math.isfinite(value):
        return 0.0
    return float(np.clip((value - lo) / (hi - lo), 0.0, 1.0))


@dataclass(frozen=True)
class FrameWindow:
    """The window's frames.

    Attributes:
        t: frame times, seconds, shape (N,).
        xy: joints in image pixels (y down), shape (N, 18, 2), NaN where not seen (and for
            every joint of a frame without anybody).
    """

    t: NDArray[np.float64]
    xy: NDArray[np.float64]

    @property
    def span(self) -> float:
        """Seconds from the first frame to the last."""
        return float(self.t[-1] - self.t[0]) if len(self.t) else 0.0

    def joint(self, joint: Joint) -> NDArray[np.float64]:
        """One joint's track, shape (N, 2)."""
        return self.xy[:, int(joint)]

    def seen(self, *joints: Joint) -> NDArray[np.bool_]:
        """Per frame, whether all of ``joints`` were seen."""
        return np.asarray(np.isfinite(self.xy[:, [int(j) for j in joints], 0]).all(axis=1))

    def shoulder_width(self) -> float:
        """The body's size over the window: the median shoulder width, pixels (NaN when
        the shoulders were never seen together).

        The median of the window, not each frame's, so that a body bending or turning for
        a moment keeps its size, and whole-body movements (a jump, a bow) are measured
        against the standing body.
        """
        rs, ls = self.joint(Joint.RIGHT_SHOULDER), self.joint(Joint.LEFT_SHOULDER)
        width = np.hypot(*(ls - rs).T)
        width = width[np.isfinite(width)]
        if not len(width):
            return math.nan
        # A turned body shows narrow shoulders: the upper half of the widths is the body's.
        return float(np.percentile(width, 75))

    def relative(self, joint: Joint, to: Joint) -> NDArray[np.float64]:
        """``joint`` from ``to`` in each frame, in shoulder widths (y down), shape (N, 2)."""
        return (self.joint(joint) - self.joint(to)) / self.shoulder_width()


class WindowRecogniser:
    """The base of every movement recogniser: the window kept, the score computed by the
    subclass's :meth:`score`.

    :meth:`update` runs on the camera thread; :meth:`reset` may be called from any thread
    (the game clears the window when a line's response window opens).

    Class attributes a subclass sets:
        generator: the name its pose entry gives as its generator (rhymes/poses.yaml); the
            pose it answers is that entry's, whatever the library calls it.
        window_s: how many seconds of frames the score looks at.
        min_frames: fewest frames with somebody in view before anything is scored.
        score_every_s: the window is scored again only this long after the last score (the
            frames between keep the last score): a movement takes a second or more and the
            game's hold half a second, so scoring ten times a second loses nothing and keeps
            twenty recognisers cheap at 30 frames a second.
    """

    generator: ClassVar[str]
    window_s: ClassVar[float] = 3.0
    min_frames: ClassVar[int] = 10
    score_every_s: ClassVar[float] = 0.1

    def __init__(self) -> None:
        self.pose_id = movement_pose_id(self.generator)
        self._frames: deque[tuple[float, NDArray[np.float64]]] = deque()
        self._lock = threading.Lock()
        self.last_details: dict[str, float] = {}
        self._scored_at: float | None = None
        self._score = 0.0

    def reset(self) -> None:
        """Forget every frame: the next score only sees frames given after this call."""
        with self._lock:
            self._frames.clear()
            self.last_details = {}
            self._scored_at = None
            self._score = 0.0

    def update(self, t: float, sk: Skeleton | None) -> float:
        """Add the frame at time ``t`` (None: nobody in view); return the window's score."""
        xy = np.full((NUM_JOINTS, 2), np.nan)
        if sk is not None:
            present = sk.present
            xy[present] = sk.keypoints[present, :2]
        with self._lock:
            if self._frames and t < self._frames[-1][0]:
                logger.debug("time went back from %s to %s: window reset", self._frames[-1][0], t)
                self._frames.clear()
            if self._frames and t - self._frames[-1][0] > MAX_GAP_S:
                self._frames.clear()
            self._frames.append((t, xy))
            while self._frames and self._frames[0][0] < t - self.window_s:
                self._frames.popleft()
            if (
                self._scored_at is not None
                and self._scored_at <= t < self._scored_at + self.score_every_s
            ):
                return self._score
            self._scored_at = t
            frames = list(self._frames)
        score = self._score_frames(frames)
        with self._lock:
            self._score = score
        return score

    def _score_frames(self, frames: list[tuple[float, NDArray[np.float64]]]) -> float:
        seen = sum(1 for _, f in frames if np.isfinite(f[int(Joint.NECK), 0]))
        if seen < self.min_frames:
            self.last_details = {}
            return 0.0
        window = FrameWindow(np.array([t for t, _ in frames]), np.stack([f for _, f in frames]))
        if not math.isfinite(window.shoulder_width()) or window.shoulder_width() <= 0:
            self.last_details = {}
            return 0.0
        score, details = self.score(window)
        self.last_details = {**details, "score": score}
        return score

    def score(self, window: FrameWindow) -> tuple[float, dict[str, float]]:
        """The window's score in [0, 1] and the measured parts behind it."""
        raise NotImplementedError
