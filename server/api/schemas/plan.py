"""Bodies of /api/children/{id}/plan: the next session's proposed plan."""

from __future__ import annotations

from pydantic import BaseModel, Field

from server.game.prompting.fading import StartPoint
from server.game.session.plan import SessionPlan


class PlannedLine(BaseModel):
    """One step of the plan as the set-up form shows it."""

    line: int = Field(description="the rhyme's line, from 0")
    purpose: str
    pose_id: str
    words: str


class PlanProposal(BaseModel):
    """The plan a child's next session of a rhyme proposes; post ``plan`` as it is, or
    edited, with POST /api/sessions."""

    child_id: int
    rhyme_id: str
    plan: SessionPlan
    steps: list[PlannedLine] = Field(description="the plan's steps with their words and gesture")
    start_points: dict[str, StartPoint] = Field(
        description="where each gesture's trials start on the prompt ladder, from the child's "
        "history (those not named start independent); post them as start_points"
    )
