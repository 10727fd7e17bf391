"""Prompts faded across sessions: where a gesture's trials start on the ladder, from its
history.

Takes a target's trials (one list per session that played it, oldest first); gives the
:class:`StartPoint` of its next trial (a session's settings carry one per gesture). The rule, as
discrete-trial teaching fades prompts (../shared/notes/clinical.md):

- a gesture never played starts independent (its baseline);
- otherwise it starts at the rung that gave most of its correct responses in the last
  session that played it (a tie goes to the less intrusive, lower rung; a session without a
  correct response keeps the rung it started at);
- one rung less after 3 correct responses in a row at that rung or below, one more after 2
  failures in a row; never below independent or above the ladder's top;
- a child who was absent or facing away did not fail: such a trial neither counts as a
  failure nor breaks a run of successes (they need a break, not a higher prompt); a
  skipped line counts for nothing either;
- above independent the first prompt waits a progressive time delay
  (:data:`DELAYS_S`: 0 s in the first session at that rung, 2 s in the next if the child
  succeeded at it, then 4 s), and a response inside the delay counts as independent.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass

from pydantic import BaseModel, ConfigDict, Field

from server.game.prompting.prompts import MAX_RUNGS
from server.game.trials.score import CORRECT_OUTCOMES, SCORED_OUTCOMES

MAX_DELAY_S = 10.0  # the longest time delay before a first prompt (the ladder's is 0, 2, 4 s)


class StartPoint(BaseModel):
    """Where a gesture's trials start on the prompt ladder this session (prompt fading).

    Above independent, the robot shows the line and waits ``delay_s`` for the child to
    answer on their own (a response then counts as independent), then gives the prompt of
    rung ``rung`` (at once when ``delay_s`` is 0: errorless teaching).
    """

    model_config = ConfigDict(extra="forbid")

    rung: int = Field(default=0, ge=0, le=MAX_RUNGS, description="0 independent, then the prompts")
    delay_s: float = Field(
        default=0.0, ge=0, le=MAX_DELAY_S, description="seconds before the first prompt"
    )


DELAYS_S = (0.0, 2.0, 4.0)  # the time delay before a first prompt, session after session
RUN_DOWN = 3  # correct responses in a row that fade the start one rung
RUN_UP = 2  # failures in a row that raise it one rung
CORRECT = frozenset(CORRECT_OUTCOMES)
FAILED = frozenset(SCORED_OUTCOMES) - CORRECT  # incorrect, no response
NOT_THE_CHILDS_FAILURE = frozenset({"absent", "inattentive"})


@dataclass(frozen=True)
class Attempt:
    """One trial of a gesture, as the fading reads it.

    Attributes:
        start_rung: the rung the trial started at.
        prompt_level: the rung of its verdict (0: independent).
        outcome: its outcome (``independent_correct``, ..., ``skipped``).
        cause: why it failed, when it did (``absent``, ``inattentive``, ...).
    """

    start_rung: int
    prompt_level: int
    outcome: str
    cause: str | None = None

    @property
    def counted(self) -> bool:
        """Whether it counts toward a run: a response, or a failure that was the child's."""
        if self.outcome in CORRECT:
            return True
        return self.outcome in FAILED and self.cause not in NOT_THE_CHILDS_FAILURE


def next_start(sessions: Sequence[Sequence[Attempt]], top: int) -> StartPoint:
    """Where the gesture's next trial starts, from its sessions (oldest first, each its
    trials in order), on a ladder of ``top`` prompt rungs."""
    played = [list(s) for s in sessions if any(a.counted for a in s)]
    if not played or top <= 0:
        return StartPoint()
    last = played[-1]
    rung = _most_productive(last)
    run = [a for s in played for a in s if a.counted]
    if len(run) >= RUN_DOWN and all(
        a.outcome in CORRECT and a.prompt_level <= rung for a in run[-RUN_DOWN:]
    ):
        rung -= 1
    elif len(run) >= RUN_UP and all(a.outcome in FAILED for a in run[-RUN_UP:]):
        rung += 1
    rung = max(0, min(rung, top))
    if rung == 0:
        return StartPoint()
    return StartPoint(rung=rung, delay_s=DELAYS_S[min(_sessions_won_at(played, rung), 2)])


def _most_productive(session: list[Attempt]) -> int:
    """The rung that gave most of the session's correct responses (ties: the lower); the
    rung its last trial started at when none was correct."""
    won = Counter(a.prompt_level for a in session if a.outcome in CORRECT)
    if not won:
        return session[-1].start_rung
    most = max(won.values())
    return min(rung for rung, count in won.items() if count == most)


def _sessions_won_at(played: list[list[Attempt]], rung: int) -> int:
    """The sessions in a row, latest back, whose trials started at ``rung`` and had a
    correct response: each one lengthens the time delay by a step."""
    count = 0
    for session in reversed(played):
        if not any(a.start_rung == rung for a in session):
            break
        if not any(a.outcome in CORRECT for a in session):
            break
        count += 1
    return count
