"""Per-session settings (per child) and the error for a command that makes no sense now."""

from __future__ import annotations

import logging
from typing import Annotated

from pydantic import BaseModel, ConfigDict, Field, StringConstraints

from server.game.prompting.fading import StartPoint
from server.game.prompting.prompts import MAX_RUNGS, rungs_description
from server.game.session.plan import SessionPlan

logger = logging.getLogger(__name__)


class InvalidAction(Exception):
    """A command that makes no sense in the session's current state (HTTP 409).

    Args:
        text: a sentence for the therapist, in English (marked for the catalogue with
            ``N_``), its ``{placeholders}`` filled in from ``values``.

    Attributes:
        message: the sentence filled in.
        words: the sentence as written and its values, for a page to translate.
    """

    def __init__(self, text: str, /, **values: object) -> None:
        given = {name: str(value) for name, value in values.items()}
        self.message = text.format(**given) if given else text
        self.words = (text, given)
        super().__init__(self.message)


PoseKey = Annotated[str, StringConstraints(min_length=1, max_length=40)]


class SessionSettings(BaseModel):
    """How one session plays; every timing can be set per child."""

    model_config = ConfigDict(extra="forbid")

    child_name: str = Field(min_length=1, max_length=60, title="Child's name")
    rhyme_id: str = Field(min_length=1, title="Rhyme")
    language: str | None = Field(
        default=None,
        pattern=r"^[a-z]{2}$",
        title="Language",
        description="What the robot speaks besides the rhyme's words; the rhyme's by default.",
    )
    response_window_s: float = Field(
        default=8.0, gt=0, le=120, title="Response window (s)", description="per opportunity"
    )
    hold_s: float = Field(
        default=0.5, ge=0, le=10, title="Hold (s)", description="how long the pose must be held"
    )
    confidence_threshold: float = Field(
        default=0.5, ge=0, le=1, title="Confidence threshold", description="recogniser score"
    )
    prompt_rungs: int = Field(
        default=3,
        ge=0,
        le=MAX_RUNGS,
        title="Prompt rungs",
        description=rungs_description(),
    )
    absence_pause_s: float = Field(
        default=20.0, gt=0, le=600, title="Absence pause (s)", description="then pause and alert"
    )
    allow_base_turn: bool = Field(
        default=False,
        title="Allow small base turns toward the child",
        description="when the child's attention drops, the robot may turn on the spot toward "
        "them (at most 20° a turn, 45° in all; never drives)",
    )
    between_lines_s: float = Field(
        default=2.0, ge=0, le=60, title="Between lines (s)", description="pause between lines"
    )
    praise_s: float = Field(
        default=3.5,
        ge=0,
        le=30,
        title="Praise (s)",
        # The tablet fades the praise in and out (0.3 s each): 3.5 s keeps it fully visible
        # for 2.5 s and more after the shortest "Bravo", prompted or not.
        description="how long the praise stays on the tablet at least, from its start",
    )
    start_points: dict[PoseKey, StartPoint] = Field(
        default_factory=dict,
        max_length=64,
        title="Start points",
        description="per gesture id: the rung its trials start at and the time delay before "
        "that first prompt (a gesture not named starts independent); for a child on record, "
        "proposed from their history when not given",
    )
    plan: SessionPlan | None = Field(
        default=None,
        description="which lines are played, how often, in what order, and the pacing (time "
        "cap, breaks); none: the rhyme as written, once",
    )
    seed: int | None = Field(default=None, description="fixes the praise variety (for tests)")
    # Who plays and who runs it: the game ignores them; the store files the session under them.
    child_id: int | None = Field(default=None, description="the child's record, when known")
    therapist_id: int | None = Field(default=None, description="who runs the session")

    def start_point(self, pose_id: str) -> StartPoint:
        """Where trials of ``pose_id`` start: its start point, the rung no higher than the
        ladder this session has."""
        start = self.start_points.get(pose_id)
        if start is None or start.rung == 0:
            return StartPoint()
        return start.model_copy(update={"rung": min(start.rung, self.prompt_rungs)})
