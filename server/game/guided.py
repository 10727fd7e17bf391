"""When the robot keeps its arms and base still: an adult is helping the child.

Two moments: the prompt ladder's therapist rung (the dashboard asks the therapist to guide
the child's arms), and any time another person is within reach of the child on the camera
(a hand on the child's arm, a parent holding them). Then the robot uses words only: no
demonstration gesture, no wave, no chime, no base turn, so that nothing swings beside a
head bent over the child. The person seen lasts :data:`NEAR_HOLD_S` after the last frame
that showed them, so that a flicker of the tracker does not let a gesture through.
"""

from __future__ import annotations

# How long another person seen near the child keeps the robot still after the last sighting.
NEAR_HOLD_S = 2.0


class Guided:
    """Whether an adult is helping now (the session's owner writes it, the script reads it)."""

    def __init__(self) -> None:
        self.therapist_rung = False  # the rung under way asks the therapist to help
        self._near_until = float("-inf")

    def someone_seen(self, now: float) -> None:
        """Another person was within reach of the child on this frame."""
        self._near_until = now + NEAR_HOLD_S

    def words_only(self, now: float) -> bool:
        """The robot says, and moves nothing: the therapist's rung, or someone by the child."""
        return self.therapist_rung or now < self._near_until
