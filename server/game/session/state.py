"""What a game session knows about itself, and the ``state`` snapshot built from it.

Plain data with no behaviour of its own beyond small, self-evident moves (go to a line, note
a device): only the session's owner and its script task change it (server/game/session/owner.py
states the rule), and :func:`build_snapshot` turns it into what the pages and the session's
followers see (server/snapshot.py).
"""

from __future__ import annotations

import logging
from collections.abc import Iterable
from dataclasses import dataclass, field
from datetime import datetime
from typing import Any, Literal

from server.game.prompting.praise import Praise
from server.game.session.ending import Ending
from server.game.session.settings import SessionSettings
from server.game.trials.records import Cause
from server.game.trials.score import Tally
from server.library.loading import RhymeLibrary
from server.library.rhymes import Line, Rhyme
from server.snapshot import Alert, LineView, LiveLikeness, Score, Snapshot, Timer

logger = logging.getLogger(__name__)

Status = Literal["ready", "running", "paused", "ended"]
Phase = Literal[
    "idle", "intro", "demonstrate", "respond", "prompt", "praise", "between", "paused", "ended"
]
Device = Literal["camera", "robot"]
# Reasons a session is paused: the device ones clear by themselves when the device is back;
# "emergency" only with the therapist's release (which leaves "therapist"); the others
# (therapist, absence, robot_error, error) with the therapist's resume.
DEVICE_REASONS: frozenset[str] = frozenset({"camera", "robot"})


@dataclass
class TrialDraft:
    """The trial under way on the current line, until it is recorded.

    Attributes:
        index: its number in the session (from 0).
        started_at: when its first demonstration began.
        best_confidence: the best score the target pose reached so far.
        failure: how the last response window failed, if it did.
        response_pose: the pose the child held in the last window, if any.
        cause: why the last window failed (see :data:`server.game.trials.records.Cause`), if known.
        similarity: how close the child came to the target in the last window, if measured.
        fix: the body part furthest off in the last window, as a phrase-table key.
        attention: the attention-getters tried so far on this line, in order.
        start_rung: the rung the trial started at (0 independent; above, after the delay).
        delay_s: the time delay before that first prompt.
    """

    index: int
    started_at: datetime
    best_confidence: float | None = None
    failure: Literal["incorrect", "no_response"] = "no_response"
    response_pose: str | None = None
    cause: Cause | None = None
    similarity: float | None = None
    fix: str | None = None
    attention: list[str] = field(default_factory=list)
    start_rung: int = 0
    delay_s: float = 0.0


@dataclass(frozen=True)
class Resume:
    """An interrupted session going on after its server stopped. It keeps its id: a resumed
    session is one session, its trials numbered on from those it had, its clock going on.

    Attributes:
        session_id: the interrupted session (and the id of the one going on).
        trial_count: trials it had recorded.
        played_s: seconds it had played.
        paused_s: seconds it had been paused.
        correct_lines: the lines it had done right (for the goodbye, server/game/session/ending.py).
    """

    session_id: str
    trial_count: int = 0
    played_s: float = 0.0
    paused_s: float = 0.0
    correct_lines: frozenset[int] = frozenset()


@dataclass
class SessionState:
    """The position in the script and everything the dashboard shows about a session."""

    robot_connected: bool
    camera_connected: bool = True
    status: Status = "ready"
    phase: Phase = "idle"
    reasons: set[str] = field(default_factory=set)
    line_index: int = 0
    rung: int = 0
    line_done: bool = False  # the current line is recorded; what remains is praise/between
    intro_done: bool = False
    trial: TrialDraft | None = None
    trial_count: int = 0
    breaks: int = 0  # breaks taken on an easy gesture after failures (server/game/session/plan.py)
    rested_at: int = 0  # the records before the last break: failures are counted after them
    purposes: list[str] | None = None  # each script line's purpose in the plan (None: no plan)
    pending_praise: Praise | None = None
    highlight: bool = False
    alert: dict[str, Any] | None = None
    # Where a session resumed after a crash began again, and its id when it is one.
    start_line: int = 0
    resumed_from: str | None = None
    # Lines done right before a resume, and how the session ended (server/game/session/ending.py).
    correct_before: frozenset[int] = frozenset()
    ending: Ending | None = None
    # How close the child is to the target while a window is open (server/game/prompting/likeness.py).
    likeness: dict[str, Any] | None = None
    # When each device was lost (the session's clock), while it is.
    lost_at: dict[str, float] = field(default_factory=dict)

    @property
    def trial_in_progress(self) -> int | None:
        """The number of the trial under way (what a verdict on it names), None between
        trials or when the session does not play."""
        if self.trial is None or self.line_done or self.status not in ("running", "paused"):
            return None
        return self.trial.index

    def goto(self, index: int) -> None:
        """Stand at the start of line ``index``: rung 0, no trial, nothing to praise."""
        self.line_index, self.rung, self.line_done = index, 0, False
        self.trial, self.pending_praise = None, None

    def paused_for(self, reason: str) -> None:
        """Mark the session paused for ``reason`` (the picture is no longer highlighted)."""
        self.reasons.add(reason)
        self.status, self.phase = "paused", "paused"
        self.highlight = False

    def connected(self, device: str) -> bool:
        """Whether ``device`` ("camera" or "robot") is connected."""
        return self.camera_connected if device == "camera" else self.robot_connected

    def set_connected(self, device: Device, connected: bool) -> None:
        """Note that ``device`` is connected or not."""
        if device == "camera":
            self.camera_connected = connected
        else:
            self.robot_connected = connected


def check_start_line(rhyme: Rhyme, start_line: int) -> None:
    """Refuse a start line that is not a line of ``rhyme``.

    Raises:
        ValueError: it is not.
    """
    if not 0 <= start_line < len(rhyme.lines):
        raise ValueError(
            f"start line {start_line} is not a line of {rhyme.id!r} (0 to {len(rhyme.lines) - 1})"
        )


def current_line(rhyme: Rhyme, state: SessionState) -> Line | None:
    """The line the session stands on, or None past the last one."""
    if 0 <= state.line_index < len(rhyme.lines):
        return rhyme.lines[state.line_index]
    return None


def _purpose(state: SessionState) -> str | None:
    purposes, i = state.purposes, state.line_index
    return purposes[i] if purposes is not None and 0 <= i < len(purposes) else None


def build_snapshot(
    *,
    session_id: str,
    settings: SessionSettings,
    rhyme: Rhyme,
    language: str,
    library: RhymeLibrary,
    state: SessionState,
    deadline: float | None,
    stop_latched: bool = False,
    stop_id: int | None = None,
    timer: dict[str, Any] | None = None,
    outcomes: Iterable[str] = (),
) -> Snapshot:
    """The ``state`` topic's snapshot.

    Args:
        session_id: the session's id.
        settings: its settings.
        rhyme: the rhyme it plays.
        language: what the robot speaks.
        library: poses and pictures.
        state: where it stands.
        deadline: epoch seconds when the open response window closes, or None.
        stop_latched: the robot's emergency stop holds (until the therapist releases it).
        stop_id: the stop that holds, which a release names (None when none does).
        timer: seconds played and paused (:meth:`server.game.session.timer.SessionTimer.payload`).
        outcomes: the outcomes of its trials recorded so far (the score).

    Returns:
        Everything the pages show about the session.
    """
    line = current_line(rhyme, state)
    following = state.line_index + 1
    next_line = rhyme.lines[following] if 0 <= following < len(rhyme.lines) else None
    return Snapshot(
        session_id=session_id,
        status=state.status,
        rhyme_id=rhyme.id,
        rhyme_title=rhyme.title,
        language=language,
        child_name=settings.child_name,
        child_id=settings.child_id,
        line_index=state.line_index,
        line_count=len(rhyme.lines),
        line=_line_view(rhyme, line, library, language),
        purpose=_purpose(state),
        next_line=_line_view(rhyme, next_line, library, language),
        phase=state.phase,
        prompt_level=state.rung,
        prompt_rungs=settings.prompt_rungs,
        deadline=deadline,
        response_window_s=settings.response_window_s,
        allow_base_turn=settings.allow_base_turn,
        highlight=state.highlight,
        robot_connected=state.robot_connected,
        camera_connected=state.camera_connected,
        paused_reasons=sorted(state.reasons),
        stop_latched=stop_latched,
        stop_id=stop_id,
        alert=None if state.alert is None else Alert(**state.alert),
        trial_count=state.trial_count,
        score=_score(Tally.of(outcomes)),
        trial_index=state.trial_in_progress,
        # The attention-getters tried on the current line so far (server/game/session/getters.py).
        attention=list(state.trial.attention) if state.trial is not None else [],
        start_line=state.start_line,
        resumed_from=state.resumed_from,
        # Once ended: "complete", "tried" (few lines right) or "stopped" (before the last).
        ending=state.ending,
        timer=Timer(**(timer or {})),
        likeness=None if state.likeness is None else LiveLikeness(**state.likeness),
    )


def _score(tally: Tally) -> Score:
    return Score(counts=tally.counts, scored=tally.scored, correct=tally.correct)


def _line_view(
    rhyme: Rhyme, line: Line | None, library: RhymeLibrary, language: str
) -> LineView | None:
    """What the pages show of ``line`` (None for no line)."""
    if line is None:
        return None
    pose = library.poses[line.pose]
    return LineView(
        words=line.words,
        pose_id=line.pose,
        label=pose.label(language),
        kind=pose.kind,
        picture_url=library.picture_url(rhyme, line),
    )
