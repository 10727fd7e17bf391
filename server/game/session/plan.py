"""A session plan: which of the rhyme's lines are played, how often and in what order, and
the session's pacing (time cap, breaks).

A plan is written by :mod:`server.reports.planning` from the child's programme (or by the
therapist, or a REST client), kept in the session's settings, and played by the session as
a script of lines: each step one of the rhyme's lines, sung and shown as written, so a line
may come twice or out of the rhyme's order. While it plays, :func:`pacing` says what comes
after each trial: the next step, a break on an easy gesture after too many failures in a
row, the last step once the time cap is reached, or the end after the second break.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

from server.game.trials.score import CORRECT_OUTCOMES, SCORED_OUTCOMES
from server.library.rhymes import Rhyme

Purpose = Literal["baseline", "acquisition", "probe", "last", "break"]
DEFAULT_CAP_S = 600.0  # ten minutes: a young child's attention for table work
MAX_STEPS = 60


class PlanStep(BaseModel):
    """One trial of the plan: a line of the rhyme, and why it is there."""

    model_config = ConfigDict(extra="forbid")

    line: int = Field(ge=0, description="the rhyme's line, from 0")
    purpose: Purpose = Field(
        description="baseline (a gesture not played before), acquisition (a target being "
        "taught), probe (a mastered target kept up), last (the gesture most likely to "
        "succeed, to end on), break (an easy gesture after failures)"
    )


class SessionPlan(BaseModel):
    """What one session plays, in order, and how it is paced."""

    model_config = ConfigDict(extra="forbid")

    steps: list[PlanStep] = Field(min_length=1, max_length=MAX_STEPS)
    cap_s: float = Field(
        default=DEFAULT_CAP_S,
        gt=0,
        le=3600,
        description="seconds of play after which the session goes to its last step",
    )
    break_after: int = Field(
        default=3, ge=1, le=10, description="failures in a row that call for a break"
    )
    breaks: int = Field(
        default=2, ge=1, le=5, description="the break that ends the session (the second)"
    )
    easy_line: int | None = Field(
        default=None,
        ge=0,
        description="the line a break plays (an easy, mastered gesture); none: a short rest "
        "the robot says, then on",
    )

    @model_validator(mode="after")
    def _no_scheduled_breaks(self) -> SessionPlan:
        if any(step.purpose == "break" for step in self.steps):
            raise ValueError("a plan does not schedule breaks: they come from failures")
        return self

    def check_against(self, rhyme: Rhyme) -> None:
        """Refuse a plan naming a line the rhyme does not have.

        Raises:
            ValueError: which step, and how many lines the rhyme has.
        """
        count = len(rhyme.lines)
        for i, step in enumerate(self.steps):
            if step.line >= count:
                raise ValueError(
                    f"plan step {i + 1} asks for line {step.line + 1}; {rhyme.id} has {count} lines"
                )
        if self.easy_line is not None and self.easy_line >= count:
            raise ValueError(f"easy_line {self.easy_line + 1}: {rhyme.id} has {count} lines")


def planned_rhyme(rhyme: Rhyme, plan: SessionPlan | None) -> Rhyme:
    """The rhyme as the session plays it: the plan's lines in its order (each as written),
    or the rhyme itself without a plan."""
    if plan is None:
        return rhyme
    plan.check_against(rhyme)
    return rhyme.model_copy(update={"lines": [rhyme.lines[s.line] for s in plan.steps]})


Next = Literal["go_on", "break", "last", "end"]


def pacing(
    plan: SessionPlan,
    outcomes: Sequence[str],
    *,
    played_s: float,
    breaks_taken: int,
    at_last: bool,
) -> Next:
    """What follows the trial just recorded.

    Args:
        plan: the session's plan.
        outcomes: the session's outcomes since its last break, in order (the last one just
            recorded).
        played_s: seconds the session has played (pauses left out).
        breaks_taken: breaks already taken this session.
        at_last: the trial just recorded was the plan's last step (or a break).

    Returns:
        ``end`` after the break that ends the session; ``break`` after ``break_after``
        failures in a row (a skipped line neither fails nor succeeds); ``last`` once the
        time cap is reached before the last step; else ``go_on``.
    """
    if breaks_taken >= plan.breaks:
        return "end"
    failed = 0
    for outcome in reversed(outcomes):
        if outcome in CORRECT_OUTCOMES:
            break
        if outcome in SCORED_OUTCOMES:
            failed += 1
    if failed >= plan.break_after:
        return "break"
    if played_s >= plan.cap_s and not at_last:
        return "last"
    return "go_on"
