"""Request and response bodies of /api/children/{id}/programme (what /docs shows)."""

from __future__ import annotations

from datetime import datetime
from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field

StatusName = Literal["baseline", "acquisition", "mastered", "maintenance"]


class CriterionOut(BaseModel):
    """When a target is mastered."""

    version: str
    share: float = Field(description="least share of a session's trials independent correct")
    min_trials: int = Field(description="least scored trials of the gesture in a session")
    sessions: int = Field(description="consecutive sessions that must meet both")


class CriterionPeriodOut(CriterionOut):
    """A criterion and from when it held."""

    since: datetime | None = Field(description="when it was chosen (null: the default)")
    by: str | None = Field(description="who chose it (null: the default)")


class WhyOut(BaseModel):
    """What is missing before mastery, as figures (a page says them in its language)."""

    streak: int = Field(description="sessions in a row that met the criterion in force now")
    sessions: int = Field(description="how many it needs")
    last_trials: int = Field(description="scored trials of the gesture in its last session")
    min_trials: int = Field(description="how many a session needs")
    last_percent: int = Field(description="of those, the share independent correct (%)")
    share_percent: int = Field(description="the share needed (%)")
    too_few: bool = Field(description="the last session had too few trials")
    too_prompted: bool = Field(description="enough trials, too few of them independent")


class OverrideOut(BaseModel):
    """A therapist's override of a target's status, and where it stands."""

    id: int
    gesture: str
    status: StatusName = Field(description="the status the therapist set")
    reason: str
    made_at: datetime
    made_by: str
    withdrawn_at: datetime | None
    withdrawn_by: str | None
    state: Literal["in_force", "withdrawn", "replaced", "lapsed"] = Field(
        description="in_force; withdrawn; replaced by a newer override of the target; lapsed "
        "(the computed status changed after it)"
    )


class TargetOut(BaseModel):
    """Where one gesture stands for the child."""

    gesture: str
    status: StatusName = Field(description="computed from the trials (overrides aside)")
    since: datetime = Field(description="when the session that gave it this status started")
    criterion_version: str = Field(description="the criterion in force then, which gave it")
    streak: int = Field(description="sessions in a row that met the criterion")
    why_not_yet: str | None = Field(description="what is missing before mastery (None: mastered)")
    why: WhyOut | None = Field(description="the same, as figures")
    override: OverrideOut | None = Field(description="the therapist's override in force")
    shown_status: StatusName = Field(
        description="the override's status while it holds, else status"
    )


class Programme(BaseModel):
    """A child's targets, the criterion in force, the criteria that held, the overrides."""

    child_id: int
    criterion: CriterionOut = Field(description="the criterion in force now")
    criteria: list[CriterionPeriodOut] = Field(description="the criteria that held, oldest first")
    presets: list[CriterionOut] = Field(description="the criteria a child may be set to")
    targets: list[TargetOut]
    overrides: list[OverrideOut] = Field(description="every override, oldest first")


Reason = Annotated[str, Field(min_length=1, max_length=1000, description="why, kept with it")]


class OverrideCreate(BaseModel):
    """An override of a target's computed status."""

    model_config = ConfigDict(extra="forbid", str_strip_whitespace=True)

    gesture: str = Field(max_length=40, description="one of the child's targets")
    status: StatusName
    reason: Reason
