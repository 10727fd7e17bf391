"""Whether the arms are held still: a static pose is *held*, not passed through.

A movement passes through positions that look like static poses on single frames (the
moulinet through arms crossed, a jumping jack through hands up, a swim stroke through
arms forward). A static pose counts only while the arms are still: no wrist or elbow
moved more than :data:`MOVED_SW` shoulder widths (in the body frame, so a body swaying or
twisting with the hands on the hips stays still) within the last :data:`RECENT_S` seconds.

Keypoint jitter stays within about 0.1 shoulder widths from frame to frame; an arm on its
way somewhere moves a wrist 1.5 shoulder widths a second or more, i.e. 0.4 in 0.25 s. The
bound sits between, so a child holding a pose with a small tremor still holds it.
"""

from __future__ import annotations

import threading
from collections import deque

import numpy as np
from numpy.typing import NDArray

from server.vision.recognition.features import to_body_frame
from server.vision.skeleton import Joint, Skeleton

RECENT_S = 0.25
MOVED_SW = 0.3

_LIMBS = (Joint.RIGHT_ELBOW, Joint.RIGHT_WRIST, Joint.LEFT_ELBOW, Joint.LEFT_WRIST)


class Stillness:
    """Follows the arms frame by frame; says whether they are still now."""

    def __init__(self, recent_s: float = RECENT_S, moved_sw: float = MOVED_SW) -> None:
        self.recent_s = recent_s
        self.moved_sw = moved_sw
        self._recent: deque[tuple[float, NDArray[np.float64]]] = deque()
        self._lock = threading.Lock()

    def reset(self) -> None:
        """Forget the frames seen (thread-safe)."""
        with self._lock:
            self._recent.clear()

    def update(self, t: float, sk: Skeleton | None) -> bool:
        """Add the frame at ``t``; whether the arms have been still over the recent frames
        (True when nothing can be told: nobody, or too few joints seen)."""
        limbs = to_body_frame(sk, _LIMBS) if sk is not None else None
        with self._lock:
            if self._recent and t < self._recent[-1][0]:
                self._recent.clear()
            if limbs is not None:
                self._recent.append((t, limbs))
            while self._recent and self._recent[0][0] < t - self.recent_s:
                self._recent.popleft()
            if len(self._recent) < 2:
                return True
            stack = np.stack([p for _, p in self._recent])
        # A joint unseen on some frames is measured on the others (fmax/fmin skip NaN).
        span = np.fmax.reduce(stack, axis=0) - np.fmin.reduce(stack, axis=0)
        moved = np.hypot(span[:, 0], span[:, 1])
        moved = moved[np.isfinite(moved)]
        return not (len(moved) and float(moved.max()) > self.moved_sw)
