"""How long a session has played and how long it has been paused, for the dashboard's timer.

The owner's handlers and its script publish the state after every change of status (the
rule of server/game/session/owner.py), so :meth:`SessionTimer.note` is called there and the time
between two notes belongs to the status of the first. Reading never changes anything: any
page may ask for a snapshot at any time.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from typing import Any

logger = logging.getLogger(__name__)


@dataclass
class SessionTimer:
    """Seconds played (status ``running``) and paused, from the start to the end.

    Attributes:
        played_s: seconds running up to the last note.
        paused_s: seconds paused up to the last note.
    """

    played_s: float = 0.0
    paused_s: float = 0.0
    _status: str | None = None
    _since: float | None = None

    def note(self, status: str, now: float) -> None:
        """The session is in ``status`` from ``now`` (monotonic seconds) on."""
        self.played_s, self.paused_s = self._totals(now)
        self._status, self._since = status, now

    def played(self, now: float) -> float:
        """Seconds played as of ``now`` (pauses left out)."""
        return self._totals(now)[0]

    def payload(self, now: float) -> dict[str, Any]:
        """The ``timer`` of the state payload.

        Returns:
            ``played_s`` and ``paused_s`` as of ``now``, and ``counting``: which of the two
            grows now ("played", "paused" or None before the start and after the end).
        """
        played, paused = self._totals(now)
        counting = {"running": "played", "paused": "paused"}.get(self._status or "")
        return {"played_s": round(played, 1), "paused_s": round(paused, 1), "counting": counting}

    def _totals(self, now: float) -> tuple[float, float]:
        elapsed = 0.0 if self._since is None else max(0.0, now - self._since)
        if self._status == "running":
            return self.played_s + elapsed, self.paused_s
        if self._status == "paused":
            return self.played_s, self.paused_s + elapsed
        return self.played_s, self.paused_s
