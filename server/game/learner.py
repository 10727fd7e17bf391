"""A simulated child who learns, for ``comptine simulate --child learning``.

Takes the session's state as the pages see it (the line, the phase, the rung) and the time
into the open response window; gives what the camera would see: the line's pose, ``none``
or another pose. Its chance of an independent response to a gesture rises with practice (the
trials of it so far, in every session); a prompt adds to it, more the higher the rung; one
gesture is never learned (it stays hard, even prompted). Each window's answer is drawn once,
from the seed, so the same seed plays the same child.
"""

from __future__ import annotations

import math
import random
from dataclasses import dataclass, field
from typing import Any

START = 0.1  # the chance of an independent response before any practice
LEARNING_TRIALS = 5.0  # practice over which the remaining chance shrinks by e
PROMPT_HELP = 0.25  # added to the chance by each rung of prompt
NEVER = 0.05  # the never-learned gesture's chance, whatever the practice
NEVER_PROMPTED = 0.1  # and what each rung adds to it
ANSWER_AFTER_S = 1.0  # an answer comes this long into the window (inside a 2 s delay)
WRONG_SHARE = 0.3  # of the answers that are not the pose, this share is another pose


@dataclass
class LearningChild:
    """A child whose responses improve with practice, one gesture excepted.

    Attributes:
        never_learned: the gesture this child does not learn.
        seed: fixes every answer.
    """

    never_learned: str
    seed: int
    practice: dict[str, int] = field(default_factory=dict)
    _rng: random.Random = field(init=False, repr=False)
    # Each window's answer: (answered with the pose, else another pose rather than none).
    _answers: dict[tuple[str, int, int, int], tuple[bool, bool]] = field(
        default_factory=dict, repr=False
    )
    _trials_seen: set[tuple[str, int]] = field(default_factory=set, repr=False)
    _windows: int = 0
    _in_window: bool = False

    def __post_init__(self) -> None:
        self._rng = random.Random(self.seed)

    def chance(self, gesture: str, rung: int) -> float:
        """The chance that a response window of ``gesture`` at ``rung`` is answered."""
        if gesture == self.never_learned:
            return min(1.0, NEVER + NEVER_PROMPTED * rung)
        done = self.practice.get(gesture, 0)
        independent = 1.0 - (1.0 - START) * math.exp(-done / LEARNING_TRIALS)
        return min(0.98, independent + PROMPT_HELP * rung)

    def __call__(self, state: dict[str, Any], since: float | None) -> str:
        """What the child does now (see the module)."""
        line = state.get("line")
        if state.get("phase") != "respond" or since is None or line is None:
            self._in_window = False
            return "none"
        if not self._in_window:  # a new window opened
            self._in_window = True
            self._windows += 1
        gesture = str(line["pose_id"])
        session, trial = str(state.get("session_id")), int(state.get("trial_index") or 0)
        if (session, trial) not in self._trials_seen:
            self._trials_seen.add((session, trial))
            self.practice[gesture] = self.practice.get(gesture, 0) + 1
        rung = int(state.get("prompt_level") or 0)
        key = (session, trial, rung, self._windows)
        if key not in self._answers:
            answered = self._rng.random() < self.chance(gesture, rung)
            self._answers[key] = (answered, self._rng.random() < WRONG_SHARE)
        answered, wrong = self._answers[key]
        if since < ANSWER_AFTER_S:
            return "none"
        if answered:
            return gesture
        return "hands_on_hips" if wrong and gesture != "hands_on_hips" else "none"
