"""A child's programme: each gesture scored is a target, and where it stands against the
mastery criterion (server/reports/mastery.py), computed from the stored trials."""

from __future__ import annotations

from datetime import datetime
from typing import Literal

from fastapi import APIRouter, Query
from pydantic import BaseModel, Field

from server.api.params import Id
from server.api.refusal import Refusal
from server.deps import DbDep
from server.i18n.catalogue import N_
from server.reports.mastery import DEFAULT, PRESETS, Criterion, targets
from server.reports.stats import child_report

router = APIRouter(tags=["reports"])


class CriterionOut(BaseModel):
    """When a target is mastered."""

    version: str
    share: float = Field(description="least share of a session's trials independent correct")
    min_trials: int = Field(description="least scored trials of the gesture in a session")
    sessions: int = Field(description="consecutive sessions that must meet both")


class TargetOut(BaseModel):
    """Where one gesture stands for the child."""

    gesture: str
    status: Literal["baseline", "acquisition", "mastered", "maintenance"]
    since: datetime = Field(description="when the session that gave it this status started")
    criterion_version: str
    streak: int = Field(description="sessions in a row that met the criterion")
    why_not_yet: str | None = Field(description="what is missing before mastery (None: mastered)")


class Programme(BaseModel):
    """A child's targets."""

    child_id: int
    criterion: CriterionOut
    targets: list[TargetOut]


@router.get("/api/children/{child_id}/programme", response_model=Programme)
def programme(
    child_id: Id,
    db: DbDep,
    criterion: str = Query(DEFAULT.version, description=f"one of {', '.join(PRESETS)}"),
) -> Programme:
    """The child's targets: each gesture scored, its status and since when, and what is
    missing before mastery."""
    chosen: Criterion | None = PRESETS.get(criterion)
    if chosen is None:
        raise Refusal(
            422,
            N_("no criterion {name}: choose one of {names}"),
            name=criterion,
            names=", ".join(PRESETS),
        )
    with db() as session:
        try:
            report = child_report(session, child_id)
        except KeyError:
            raise Refusal(404, N_("no child {child_id}"), child_id=child_id) from None
    return Programme(
        child_id=child_id,
        criterion=CriterionOut.model_validate(chosen, from_attributes=True),
        targets=[
            TargetOut.model_validate(t, from_attributes=True) for t in targets(report, chosen)
        ],
    )
