"""Bodies of /api/sessions: a new session, a therapist's override, a session stopped."""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

from server.api.schemas.robot import Stopped
from server.game.prompting.fading import StartPoint
from server.game.prompting.prompts import rungs_description
from server.game.session.plan import SessionPlan
from server.game.session.settings import PoseKey
from server.snapshot import Snapshot

Outcome = Literal["independent_correct", "prompted_correct", "incorrect", "no_response", "skipped"]


class SessionCreate(BaseModel):
    """A new session; timings left out take the child's settings (with ``child_id``), else
    the server's defaults."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)

    child_id: int | None = Field(
        default=None,
        ge=1,
        le=2**63 - 1,
        description="the child's record: the session is filed under it",
    )
    child_name: str | None = Field(
        default=None,
        min_length=1,
        max_length=60,
        description="the name the robot uses (default: the child's display name)",
    )
    rhyme_id: str = Field(min_length=1)
    language: str | None = Field(default=None, description="default: the rhyme's language")
    # strict: a number, never a boolean taken for 0 or 1
    response_window_s: float | None = Field(default=None, gt=0, le=120, strict=True)
    hold_s: float | None = Field(default=None, ge=0, le=10, strict=True)
    confidence_threshold: float | None = Field(default=None, ge=0, le=1, strict=True)
    prompt_rungs: int | None = Field(
        default=None,
        ge=0,
        le=3,
        description=rungs_description(),
    )
    allow_base_turn: bool | None = Field(
        default=None,
        description="the robot may turn on the spot toward a child whose attention dropped "
        "(at most 20° a turn, 45° in all); off by default",
    )

    start_points: dict[PoseKey, StartPoint] | None = Field(
        default=None,
        max_length=64,
        description="per gesture id: the rung its trials start at and the time delay before "
        "that first prompt; left out, a child on record gets those their history proposes "
        "(prompts faded across sessions), anyone else starts every gesture independent",
    )

    plan: SessionPlan | None = Field(
        default=None,
        description="which lines are played, how often and in what order, and the pacing; "
        "left out, the rhyme as written (GET /api/children/{id}/plan proposes one)",
    )

    @model_validator(mode="after")
    def _someone_plays(self) -> SessionCreate:
        if self.child_name is None and self.child_id is None:
            raise ValueError("child_name is required unless child_id is given")
        return self


class Override(BaseModel):
    """The therapist's verdict on one trial: the one in progress ends with it; a recorded
    one has its verdict changed (kept with who, when and why)."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)

    outcome: Outcome
    trial: int | None = Field(
        default=None,
        ge=0,
        le=100_000,
        description="the trial's number from 0 (the state's trial_index while one is in "
        "progress, a trial record's index after): the verdict lands on it however the game "
        "moved on meanwhile; null: the trial in progress, else the last recorded",
    )
    reason: str | None = Field(
        default=None, min_length=1, max_length=200, description="why, kept with the change"
    )
    by: str = Field(
        default="therapist",
        min_length=1,
        max_length=60,
        description="ignored over REST and the dashboard socket: the record names the "
        "logged-in therapist",
    )


class Correction(BaseModel):
    """A past trial's verdict corrected, with the reason (kept with the change)."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)

    outcome: Outcome
    reason: str = Field(min_length=1, max_length=200, description="why, in your words")


class UndoOverride(BaseModel):
    """Undo the last change of a trial's verdict."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)

    trial: int = Field(ge=0, le=100_000, description="the trial's number from 0")
    by: str = Field(
        default="therapist", min_length=1, max_length=60, description="ignored: as override's"
    )


class SessionStopped(Snapshot):
    """A session's snapshot after an emergency stop, with the robot's answer."""

    robot_stop: Stopped
