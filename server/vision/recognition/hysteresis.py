"""Hold-time hysteresis: a pose counts once it has been held long enough.

A recogniser's label flickers from frame to frame; the game wants "the child made the
pose": the same label, with confidence over a threshold, continuously for ``hold_s``
(docs/design.md: 0.5 s by default). A dropout shorter than ``grace_s`` (one or two bad frames)
does not break the hold.
"""

from __future__ import annotations

import logging

logger = logging.getLogger(__name__)

NONE_LABEL = "none"


# A dropout this short (a frame or two at 10 a second) does not break a hold.
GRACE_S = 0.15


class HoldTimer:
    """Reports a label once it has been held for ``hold_s`` seconds."""

    def __init__(
        self, hold_s: float = 0.5, threshold: float = 0.5, grace_s: float = GRACE_S
    ) -> None:
        """Args:
        hold_s: how long a label must be held, seconds (0 counts at once).
        threshold: the confidence a frame needs to count (strictly over it).
        grace_s: the longest gap of non-counting frames that does not break a hold
            (0 makes the hold strictly continuous).

        Raises:
            ValueError: for a negative time or a threshold outside [0, 1].
        """
        if hold_s < 0 or grace_s < 0 or not 0.0 <= threshold <= 1.0:
            raise ValueError("hold_s and grace_s must be >= 0 and threshold in [0, 1]")
        self.hold_s = hold_s
        self.threshold = threshold
        self.grace_s = grace_s
        self._label: str | None = None
        self._start = 0.0
        self._last_good = 0.0
        self._bad_since: float | None = None

    @property
    def candidate(self) -> str | None:
        """The label being held right now (not necessarily long enough yet)."""
        return self._label

    def progress(self, t: float) -> float:
        """How far the current hold is, in [0, 1] (for a dashboard gauge)."""
        del t
        if self._label is None:
            return 0.0
        if self.hold_s == 0:
            return 1.0
        return min(1.0, max(0.0, (self._last_good - self._start) / self.hold_s))

    def reset(self) -> None:
        """Forget the current hold."""
        self._label = None
        self._bad_since = None

    def update(self, t: float, label: str, confidence: float) -> str | None:
        """Feed one frame's verdict.

        A slow frame rate is not a dropout: only frames that do not count (another label,
        ``none`` or low confidence) for longer than ``grace_s`` break the hold.

        Args:
            t: the frame time in seconds (non-decreasing; going back resets the timer).
            label: the recogniser's label; ``none`` never counts.
            confidence: its confidence in [0, 1].

        Returns:
            the label while it has been held for at least ``hold_s`` (every frame from then
            on, until the hold breaks), else None.
        """
        if self._label is not None and t < self._last_good:
            logger.debug("time went back from %s to %s: hold reset", self._last_good, t)
            self.reset()
        counts = label != NONE_LABEL and confidence > self.threshold
        if counts:
            broken = self._bad_since is not None and t - self._bad_since > self.grace_s
            if label != self._label or broken:
                self._label, self._start = label, t
            self._last_good = t
            self._bad_since = None
        elif self._label is not None:
            if self._bad_since is None:
                self._bad_since = t
            if self.grace_s == 0 or t - self._bad_since > self.grace_s:
                self.reset()
        if self._label is not None and self._last_good - self._start >= self.hold_s:
            return self._label
        return None
