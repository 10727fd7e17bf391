"""Attention: is the child still with us? A trial clock that stops while they are away.

Attention drops when the child is out of view, or in view but facing away (from the face
points, server/vision/child/facing.py; "unknown" never counts as away). A drop longer than a short
grace pauses the trial clock and the robot tries to win the child back (again every
``recall_every_s``: the attention-getters of server/game/session/getters.py); a drop longer than
``absence_pause_s`` pauses the session and alerts the therapist.
"""

from __future__ import annotations

import logging
from typing import Literal

from server.vision.child.facing import Facing

logger = logging.getLogger(__name__)

AttentionEvent = Literal["away", "recall", "back", "long_absence"]
# Why attention dropped: out of view, or in view and facing away.
DropCause = Literal["absent", "facing_away"]


class TrialClock:
    """A stopwatch for the response window that can be paused and resumed."""

    def __init__(self) -> None:
        self._elapsed = 0.0
        self._since: float | None = None

    @property
    def running(self) -> bool:
        """The clock is counting."""
        return self._since is not None

    def start(self, now: float, *, running: bool = True) -> None:
        """Reset to zero; count from ``now`` unless ``running`` is False."""
        self._elapsed = 0.0
        self._since = now if running else None

    def pause(self, now: float) -> None:
        """Stop counting (no-op when stopped)."""
        if self._since is not None:
            self._elapsed += now - self._since
            self._since = None

    def resume(self, now: float) -> None:
        """Count again (no-op when counting)."""
        if self._since is None:
            self._since = now

    def elapsed(self, now: float) -> float:
        """Seconds counted so far."""
        return self._elapsed + (now - self._since if self._since is not None else 0.0)


class AttentionWatch:
    """Turns "visible or not" and "facing or not" into away / recall / back / long-absence."""

    def __init__(
        self, *, grace_s: float = 1.0, recall_every_s: float = 6.0, absence_pause_s: float = 20.0
    ) -> None:
        """Args:
        grace_s: out of view (or facing away) this long counts as away (detection flickers).
        recall_every_s: the robot tries to win the child back this often while away.
        absence_pause_s: a drop this long pauses the session.
        """
        self.grace_s = grace_s
        self.recall_every_s = recall_every_s
        self.absence_pause_s = absence_pause_s
        self.reset()

    def reset(self) -> None:
        """Forget the past (a new session, or after the therapist resumes)."""
        self.away = False
        self.cause: DropCause | None = None  # of the drop under way (the latest seen)
        self._absent_since: float | None = None
        self._next_recall = 0.0
        self._long_reported = False

    @property
    def out_of_view(self) -> bool:
        """Attention dropped because the child left the view (not only looking away).

        Only this stops the response window's clock: a child who is there but looking away
        still has the opportunity (the attention-getters try to win them back), and a window
        that ends so gets the cause ``inattentive``.
        """
        return self.away and self.cause == "absent"

    def absent_for(self, now: float) -> float:
        """Seconds since attention dropped (0 while the child attends)."""
        return 0.0 if self._absent_since is None else now - self._absent_since

    def update(
        self, now: float, visible: bool | None, facing: Facing | None = None
    ) -> list[AttentionEvent]:
        """Feed one observation (``visible``, and where the child faces) or a clock tick (None).

        Args:
            now: the session clock.
            visible: the child is in view; None for a bare clock tick.
            facing: where an in-view child faces; only "away" drops attention.

        Returns:
            The events this update causes, in order.
        """
        events: list[AttentionEvent] = []
        if visible and facing != "away":
            if self.away:
                events.append("back")
            self.reset()
            return events
        if visible is not None:
            self.cause = "absent" if not visible else "facing_away"
            if self._absent_since is None:
                self._absent_since = now
        if self._absent_since is None:
            return events
        absent = now - self._absent_since
        if not self.away and absent >= self.grace_s:
            self.away = True
            self._next_recall = now + self.recall_every_s
            events += ["away", "recall"]
        elif self.away and now >= self._next_recall:
            self._next_recall = now + self.recall_every_s
            events.append("recall")
        if self.away and not self._long_reported and absent >= self.absence_pause_s:
            self._long_reported = True
            events.append("long_absence")
        return events
