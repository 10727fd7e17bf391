"""Response and request bodies of the REST API (what /docs shows)."""

from __future__ import annotations

import logging
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

from server.game.prompting.prompts import rungs_description
from server.library.files import RhymeError
from server.library.gestures import Gesture
from server.library.loading import RhymeLibrary
from server.snapshot import Snapshot

logger = logging.getLogger(__name__)

Outcome = Literal["independent_correct", "prompted_correct", "incorrect", "no_response", "skipped"]


class Health(BaseModel):
    """Whether the server, the robot and the camera are up."""

    status: Literal["ok", "degraded"]
    version: str
    robot: str = Field(description="robot backend: sim or naoqi")
    robot_connected: bool
    camera: str = Field(
        description="the camera's kind (sim-child, webcam, file, url, browser, naoqi, replay), "
        "never its address or credentials"
    )
    camera_connected: bool
    active_session: str | None = Field(
        description="the playing session's id: told to a therapist only (null to a stranger)"
    )
    rhymes: int
    refused_rhymes: int
    stop_latched: bool = Field(
        description="the robot's emergency stop holds (after a restart too) until released"
    )
    stop_id: int | None = Field(
        description="the stop that holds, which a release names; null when none holds"
    )
    stop_kept: bool = Field(
        description="false when the latched stop could not be written to disk: a restart "
        "would lose it, and it is not released until the data folder can be written"
    )
    heading_known: bool = Field(
        description="where the base faces is known; false: no base turn until a therapist "
        "has put the robot back facing its place and said so (POST /api/robot/set-down)"
    )
    heading_deg: float | None = Field(
        description="how far the base stands turned from where it was set down, degrees "
        "(positive: to its left); null when unknown"
    )


class SetDown(BaseModel):
    """The robot set down facing its place."""

    heading_deg: float = Field(description="where the base faces now: 0, its place")
    was_deg: float | None = Field(description="what the server counted before (null: unknown)")


class RhymeSummary(BaseModel):
    """One playable rhyme."""

    id: str
    title: str
    language: str
    line_count: int


class LineOut(BaseModel):
    """One line of a rhyme, as the pages show it."""

    index: int
    words: str
    pose_id: str
    picture_url: str
    has_audio: bool


class RhymeDetail(RhymeSummary):
    """A rhyme with its lines."""

    intro: str | None
    outro: str | None
    lines: list[LineOut]


class RhymeErrorOut(BaseModel):
    """Why a rhyme or pose file was refused: file, field and message."""

    file: str
    rhyme_id: str | None = Field(description="the refused rhyme's folder, when in one")
    loc: str
    message: str
    yaml_line: int | None

    @classmethod
    def from_error(cls, error: RhymeError, library: RhymeLibrary) -> RhymeErrorOut:
        """The API form of one loading error."""
        try:
            parts = error.path.resolve().relative_to(library.root.resolve()).parts
        except ValueError:
            parts = ()
        rhyme_id = parts[0] if len(parts) > 1 else None
        return cls(
            file=str(error.path),
            rhyme_id=rhyme_id,
            loc=error.loc,
            message=error.message,
            yaml_line=error.yaml_line,
        )


class PoseOut(BaseModel):
    """One pose of the library."""

    id: str
    labels: dict[str, str]
    kind: Literal["static", "movement"]
    mirror_ok: bool
    picture_url: str
    gesture: Gesture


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

    @model_validator(mode="after")
    def _someone_plays(self) -> SessionCreate:
        if self.child_name is None and self.child_id is None:
            raise ValueError("child_name is required unless child_id is given")
        return self


class Override(BaseModel):
    """The therapist's verdict replacing the recogniser's on the current trial."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)

    outcome: Outcome
    by: str = Field(
        default="therapist",
        min_length=1,
        max_length=60,
        description="ignored over REST and the dashboard socket: the record names the "
        "logged-in therapist",
    )


class Stopped(BaseModel):
    """What became of an emergency stop (or a release): whether the robot confirmed it."""

    stopped: bool = Field(description="the robot acknowledged the stop (same as acknowledged)")
    acknowledged: bool = Field(
        description="the robot confirmed the stop; when false, stop it by hand"
    )
    message: str
    latched: bool = Field(description="the stop holds: nothing moves until the release")
    stop_id: int | None = Field(
        default=None,
        description="the stop that holds, which a release names (POST /api/robot/release); "
        "null when none holds",
    )


class Release(BaseModel):
    """A therapist's release of one emergency stop, named: the confirmation that they mean
    the stop they saw, not a newer one pressed since."""

    model_config = ConfigDict(extra="forbid")

    stop_id: int = Field(
        description="the stop released: stop_id from /api/health, the session's state or the "
        "stop's answer; a newer stop than the one named is not released (409)"
    )


class SessionStopped(Snapshot):
    """A session's snapshot after an emergency stop, with the robot's answer."""

    robot_stop: Stopped
