"""The ``state`` topic, typed: what a session (or the idle server) shows about itself.

One definition of its fields for everyone who reads it: the pages get it serialised once
(:meth:`Snapshot.payload`), the REST routes return it, and the session's followers (the
head's gaze, the camera pipeline, the recogniser, the classifier switch, the chart
prerender, the store's journal) read its attributes. Which fields the child's tablet and a
dashboard that may not see the child receive is said here too.
"""

from __future__ import annotations

from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field


class _Part(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")


class LineView(_Part):
    """A line as the pages show it."""

    words: str
    pose_id: str
    label: str = Field(description="the pose's name in the session's language")
    kind: Literal["static", "movement"]
    picture_url: str


class Timer(_Part):
    """Seconds played and paused so far, kept apart."""

    played_s: float = 0.0
    paused_s: float = 0.0
    counting: Literal["played", "paused"] | None = Field(
        default=None,
        description="which of the two grows now (null before the start and after the end)",
    )


class AlertWords(_Part):
    """An alert's sentence as written, for a page to translate (its catalogue has it)."""

    text: str = Field(description="the English sentence with its {placeholders}")
    values: dict[str, str] = Field(default_factory=dict, description="what fills them in")


class Alert(_Part):
    """The dashboard's current alert."""

    kind: str = Field(description="a short machine name, e.g. heading_unknown")
    message: str = Field(description="the sentence, in English, filled in")
    words: AlertWords | None = None


class LiveLikeness(_Part):
    """How close the child is to the line's pose while its response window is open."""

    score: float = Field(ge=0.0, le=1.0, description="1 is the target pose itself")
    fix: str | None = Field(
        default=None, description="the body part furthest off, as a fix key (None: none)"
    )
    advice: str | None = Field(
        default=None, description="the fix's sentence in the session's language"
    )


class Score(_Part):
    """The session's score so far, from its trial records (server/game/trials/score.py: the
    reports count the same way)."""

    counts: dict[str, int] = Field(description="trials per outcome, skipped included")
    scored: int = Field(description="trials that gave the child an opportunity (not skipped)")
    correct: int = Field(description="scored trials correct, independently or prompted")


class Snapshot(_Part):
    """A session's state, the same as the "state" WebSocket topic (or the idle server's:
    then only the fields an idle server has are set, and only those are sent)."""

    session_id: str | None
    status: Literal["idle", "ready", "running", "paused", "ended"]
    phase: str = Field(
        description="idle, intro, demonstrate, respond, prompt, praise, between, paused, ended"
    )
    rhyme_id: str | None = None
    rhyme_title: str | None = None
    language: str | None = None
    child_name: str | None = None
    child_id: int | None = Field(
        default=None, description="the child's record, when the session is filed under one"
    )
    line_index: int | None = None
    line_count: int | None = None
    line: LineView | None = None
    next_line: LineView | None = Field(
        default=None, description="the line after this one (None on the last line)"
    )
    purpose: str | None = Field(
        default=None,
        description="why the current line is played in the session's plan: baseline, "
        "acquisition, probe, last or break (None: no plan, the rhyme as written)",
    )
    prompt_level: int | None = None
    prompt_rungs: int | None = None
    deadline: float | None = Field(
        default=None, description="epoch seconds when the open response window closes"
    )
    response_window_s: float | None = None
    allow_base_turn: bool | None = None
    highlight: bool = False
    robot_connected: bool | None = None
    camera_connected: bool | None = None
    paused_reasons: list[str] = Field(
        default_factory=list,
        description="why a paused session is paused: therapist, camera, robot, robot_error, "
        "absence, emergency (only the release takes it away), error",
    )
    stop_latched: bool = Field(
        default=False, description="the robot's emergency stop holds until it is released"
    )
    stop_id: int | None = Field(
        default=None, description="the stop that holds (a release names it); null when none"
    )
    alert: Alert | None = None
    trial_count: int | None = None
    score: Score | None = Field(
        default=None, description="the score so far, counted as the reports count it"
    )
    trial_index: int | None = Field(
        default=None,
        description="the trial in progress (its number from 0, what an override names); "
        "null between trials",
    )
    attention: list[str] = Field(
        default_factory=list, description="the attention-getters tried on the current line"
    )
    start_line: int | None = None
    resumed_from: str | None = None
    ending: Literal["complete", "tried", "stopped"] | None = Field(
        default=None,
        description="how it ended, once it has: complete (every line, most done right), tried "
        "(every line, few right: the goodbye thanks the child instead of praising) or stopped "
        "(before the last line)",
    )
    timer: Timer | None = Field(
        default=None,
        description="played_s and paused_s so far (seconds, kept apart), and counting: which "
        "of the two grows now (played, paused, or null before the start and after the end)",
    )
    likeness: LiveLikeness | None = Field(
        default=None,
        description="while a response window is open and the child can be judged: how close "
        "they are (updated at most twice a second, when it changes)",
    )
    private: bool | None = Field(
        default=None,
        description="true: a session of a child this account does not see; only where it "
        "stands and the robot's safety state are given (so Pause and Stop work)",
    )

    @classmethod
    def idle(
        cls,
        *,
        robot_connected: bool,
        camera_connected: bool,
        stop_latched: bool,
        stop_id: int | None,
    ) -> Snapshot:
        """The state of a server with no session."""
        return cls(
            session_id=None,
            status="idle",
            phase="idle",
            line=None,
            highlight=False,
            robot_connected=robot_connected,
            camera_connected=camera_connected,
            paused_reasons=[],
            stop_latched=stop_latched,
            stop_id=stop_id,
            alert=None,
        )

    def payload(self) -> dict[str, Any]:
        """The JSON-safe ``state`` payload: the fields set (an idle server sends fewer)."""
        return self.model_dump(mode="json", exclude_unset=True)


def _fields(*names: str) -> frozenset[str]:
    unknown = set(names) - set(Snapshot.model_fields)
    if unknown:  # a renamed field must be renamed here too
        raise AssertionError(f"not fields of Snapshot: {sorted(unknown)}")
    return frozenset(names)


TABLET_FIELDS = _fields("session_id", "status", "phase", "line", "highlight", "language", "ending")
"""What the child's tablet sees of a session's state: the picture and words, the phase, the
highlight, how it ended (for the end screen's words); not the child's name, settings,
connections or alerts."""

PRIVATE_FIELDS = _fields(
    "session_id",
    "status",
    "phase",
    "line_index",
    "line_count",
    "robot_connected",
    "camera_connected",
    "paused_reasons",
    "stop_latched",
    "stop_id",
    "timer",
)
"""What a dashboard gets while the session playing is not one its account sees (the child of
another therapist): that a session plays, where it stands, and the robot's safety state, so
that its Pause and Stop work; never the child, the line, scores or skeletons."""
