"""The live "how close" of the ``state`` payload while a response window is open.

Every observation may change the likeness a little (keypoint jitter); the dashboard needs
to follow the child, not the jitter, and the ``state`` topic goes to every page. So a new
value is published only when it differs meaningfully from the one shown (the score by
:data:`MIN_CHANGE` or more, or another fix) and at most every :data:`MIN_INTERVAL_S`.
"""

from __future__ import annotations

import logging
from typing import Any

from server.library.loading import RhymeLibrary
from server.vision.recognition.similarity import Likeness

logger = logging.getLogger(__name__)

MIN_INTERVAL_S = 0.5  # at most two updates a second: a bar that moves, not one that flickers
MIN_CHANGE = 0.05  # five points on the "How close" bar


def likeness_payload(
    found: Likeness | None, library: RhymeLibrary, language: str
) -> dict[str, Any] | None:
    """``{"score", "fix", "advice"}`` (the fix's sentence in ``language``), or None."""
    if found is None:
        return None
    return {
        "score": found.score,
        "fix": found.fix,
        "advice": library.fix_phrase(found.fix, language),
    }


class LikenessFeed:
    """Decides when the live likeness is worth publishing."""

    def __init__(self) -> None:
        self._shown: Likeness | None = None
        self._at: float | None = None

    def reset(self) -> None:
        """A new window: nothing shown yet."""
        self._shown, self._at = None, None

    def offer(self, now: float, found: Likeness | None) -> bool:
        """Whether ``found`` should replace what is shown (and note it as shown if so)."""
        shown = self._shown
        if self._at is not None and now - self._at < MIN_INTERVAL_S:
            return False
        if found is None or shown is None:
            changed = (found is None) != (shown is None)
        else:
            changed = abs(found.score - shown.score) >= MIN_CHANGE or found.fix != shown.fix
        if self._at is not None and not changed:
            return False
        if self._at is None and found is None:
            return False  # nothing to show yet, and nothing was shown
        self._shown, self._at = found, now
        return True
