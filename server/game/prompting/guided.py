"""When the robot keeps its arms and base still: an adult is helping the child, or the child
may be hidden beside someone.

Three moments:

- the prompt ladder's therapist rung (the dashboard asks the therapist to guide the child's
  arms);
- another person within reach of the child on the camera (a hand on the child's arm, a
  parent holding them);
- the child not seen, whoever else is in view or not: the child may be behind an adult
  (hidden by the one who stood beside them), or beside one out of the picture, and what is
  not seen cannot be kept clear of. Before the camera's first sight of the child, the child
  is not seen.

Then the robot uses words only: no demonstration gesture, no wave, no chime, no base turn
(the turn home at the end included), so that nothing swings beside a head bent over the
child. Each sighting lasts :data:`NEAR_HOLD_S` after the last frame that showed it, so that a
flicker of the tracker does not let a gesture through.

:class:`Clearance` is the camera's side, one for the robot (the session manager feeds it every
observation, whatever the session is doing, so a session's end knows it as well as its lines);
:class:`Guided` is a session's, adding the therapist's rung.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from server.vision.child.lock import someone_near
from server.vision.observation import Person

# How long a person seen near the child (or the child unseen) keeps the robot still after the
# last frame that showed it.
NEAR_HOLD_S = 2.0


class Clearance:
    """Whether the camera shows the child clear of everybody else (on the loop)."""

    def __init__(self) -> None:
        self._near_until = -math.inf  # someone within reach of the child
        self._unseen_until = math.inf  # the child not seen (never seen yet: until first seen)

    def observed(
        self, now: float, child_seen: bool, people: Sequence[Person], child_id: int | None
    ) -> None:
        """One camera observation at ``now``: whether the child is seen, and who is in view."""
        if not child_seen:
            self._unseen_until = now + NEAR_HOLD_S
            return
        if self._unseen_until == math.inf:
            self._unseen_until = now  # the first sight: nothing was hidden before it
        if someone_near(people, child_id):
            self._near_until = now + NEAR_HOLD_S

    def clear(self, now: float) -> bool:
        """The child is seen, and nobody is near them."""
        return now >= self._near_until and now >= self._unseen_until


class Guided:
    """Whether the robot must use words only now (the session's owner writes the rung, the
    camera the clearance; the script reads it)."""

    def __init__(self, clearance: Clearance | None = None) -> None:
        """Args:
        clearance: what the camera says (default: a clearance of its own, never fed).
        """
        self.therapist_rung = False  # the rung under way asks the therapist to help
        self.clearance = clearance if clearance is not None else Clearance()

    def words_only(self, now: float) -> bool:
        """The robot says, and moves nothing: the therapist's rung, or the child not clear."""
        return self.therapist_rung or not self.clearance.clear(now)
