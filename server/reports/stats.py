"""A child's progress across sessions, and one session's summary, read from the store.

Rates are shares of the *scored* trials: skipped lines are left out of every rate and mean
(the child had no opportunity to respond), but they are counted and listed. Latency is only
known for a correct response, so the median latency is over those trials. A session's
duration leaves its paused time out. Causes (why a trial failed) are counted per session and
per pose; similarity (how close the held pose came) is averaged per pose and session.
"""

from __future__ import annotations

import statistics
from collections import Counter
from collections.abc import Iterable
from dataclasses import dataclass, field
from datetime import datetime
from typing import Any

from server.game.trials.records import CAUSES
from server.game.trials.score import SCORED_OUTCOMES, Tally
from server.store.criteria import CriterionChange, criterion_changes
from server.store.engine import DbSession
from server.store.models import SessionRow, TrialRow
from server.store.report_queries import (
    child_row,
    child_session_rows,
    session_row,
    trials_by_session,
)
from server.store.target_overrides import StoredOverride, child_overrides


def filed_child_id(row: SessionRow) -> int | None:
    """The child a session is filed under (see
    :func:`server.store.report_queries.child_sessions_clause`)."""
    if row.child_id is not None:
        return row.child_id
    value = row.settings.get("child_id")
    return value if isinstance(value, int) else None


@dataclass(frozen=True)
class TrialLine:
    """One trial as the summary shows it (a stored row, numbered from 1 for people)."""

    number: int
    line: int
    pose_id: str
    prompt_level: int
    outcome: str
    latency_s: float | None
    confidence: float | None
    overridden_by: str | None
    override_from: str | None
    response_pose: str | None
    started_at: datetime
    cause: str | None = None
    similarity: float | None = None
    fix: str | None = None
    attention: tuple[str, ...] = ()
    visit: int = 1
    start_rung: int = 0  # where the trial started on the ladder (prompts faded)
    delay_s: float = 0.0  # the time delay before that first prompt
    # Each change of the verdict (VerdictChange as JSON), oldest first.
    changes: tuple[dict[str, Any], ...] = ()


@dataclass(frozen=True)
class SessionStats:
    """One stored session's figures.

    Attributes:
        session_id: its id.
        child_id: the child it is filed under (None for a session played by name only).
        child_name: the name the robot used.
        rhyme_id: what was played.
        language: what the robot spoke.
        status: ended, interrupted, ...
        ending: once ended: complete, tried (few lines right) or stopped (before the last);
            None for sessions stored before it was kept.
        line: the line it stands on (numbered from 1): where it was stopped or interrupted.
        line_count: the rhyme's lines.
        interruptions: how often a stopped server interrupted it and it was resumed.
        interrupted_s: the time between those interruptions and their resumes.
        date: when it started (when it was created, if it never started).
        duration_s: from start to end less the paused time, when both are known.
        paused_s: the time it spent paused.
        tally: outcome counts.
        mean_prompt_level: over scored trials.
        median_latency_s: over correct responses with a latency.
        trials: each trial in order.
        causes: failed trials per cause (every cause listed).
        similarity: per pose, the mean similarity of its trials that have one.
        similarity_n: per pose, how many trials that mean is over (a chart says it).
    """

    session_id: str
    child_id: int | None
    child_name: str
    rhyme_id: str
    language: str
    status: str
    date: datetime
    duration_s: float | None
    tally: Tally
    mean_prompt_level: float | None
    median_latency_s: float | None
    trials: list[TrialLine] = field(default_factory=list)
    paused_s: float = 0.0
    causes: dict[str, int] = field(default_factory=dict)
    similarity: dict[str, float] = field(default_factory=dict)
    similarity_n: dict[str, int] = field(default_factory=dict)
    ending: str | None = None
    line: int = 1
    line_count: int = 0
    interruptions: int = 0
    interrupted_s: float = 0.0


@dataclass(frozen=True)
class PoseStats:
    """A child's results on one pose, over every session.

    Attributes:
        pose_id: the pose.
        tally: outcome counts; ``tally.share("independent_correct")`` and
            ``tally.share("prompted_correct")`` split ``tally.success``.
        causes: failed trials per cause (every cause listed).
    """

    pose_id: str
    tally: Tally
    causes: dict[str, int] = field(default_factory=dict)


@dataclass(frozen=True)
class ChildReport:
    """A child's progress report.

    Attributes:
        child_id: the child.
        code: the child's pseudonymous code.
        display_name: the name shown to the therapist.
        sessions: the child's sessions, oldest first.
        poses: per pose, in the order the poses were first played.
        total: every trial of every session.
        criterion_changes: the child's changes of mastery criterion, oldest first, so that
            the targets' statuses drawn from this report are judged as the programme judges
            them (server/reports/mastery.py).
        overrides: the therapist's overrides of the targets' statuses, oldest first.
    """

    child_id: int
    code: str
    display_name: str
    sessions: list[SessionStats]
    poses: list[PoseStats]
    total: Tally
    criterion_changes: tuple[CriterionChange, ...] = ()
    overrides: tuple[StoredOverride, ...] = ()


def count_causes(causes: Iterable[str | None]) -> dict[str, int]:
    """Trials per cause, every cause listed (trials without one left out)."""
    found = Counter(c for c in causes if c is not None)
    return {name: found.get(name, 0) for name in CAUSES}


def _similarities(trials: Iterable[TrialRow]) -> dict[str, list[float]]:
    """Per pose, the similarities of its scored trials that have one."""
    by_pose: dict[str, list[float]] = {}
    for t in trials:
        if t.similarity is not None and t.outcome != "skipped":
            by_pose.setdefault(t.pose_id, []).append(t.similarity)
    return by_pose


def _paused_s(row: SessionRow) -> float:
    """The session's paused time, counting a pause still open when it ended (a crash)."""
    paused = row.paused_s or 0.0
    if row.paused_at is not None and row.ended_at is not None:
        paused += max(0.0, (row.ended_at - row.paused_at).total_seconds())
    return paused


# The fields a trial's line reads from its row under the same name.
_ROW_FIELDS = (
    "pose_id",
    "prompt_level",
    "outcome",
    "latency_s",
    "confidence",
    "overridden_by",
    "override_from",
    "response_pose",
    "started_at",
    "cause",
    "similarity",
    "fix",
    "start_rung",
    "delay_s",
)


def _trial_line(row: TrialRow, visit: int) -> TrialLine:
    same = {name: getattr(row, name) for name in _ROW_FIELDS}
    return TrialLine(
        number=row.index + 1,
        line=row.line_index + 1,
        changes=tuple(row.changes or ()),
        attention=tuple(row.attention or ()),
        visit=visit,
        **same,
    )


def _trial_lines(trials: list[TrialRow]) -> list[TrialLine]:
    """The trials, each knowing which visit of its line it was (Skip then Previous plays a
    line twice)."""
    visits: Counter[int] = Counter()
    lines = []
    for t in trials:
        visits[t.line_index] += 1
        lines.append(_trial_line(t, visits[t.line_index]))
    return lines


def _session_stats(row: SessionRow, trials: list[TrialRow]) -> SessionStats:
    scored = [t for t in trials if t.outcome in SCORED_OUTCOMES]
    latencies = [t.latency_s for t in scored if t.latency_s is not None]
    duration = None
    paused = _paused_s(row)
    similarities = _similarities(trials)
    if row.started_at is not None and row.ended_at is not None:
        duration = max(0.0, (row.ended_at - row.started_at).total_seconds() - paused)
    return SessionStats(
        session_id=row.id,
        child_id=filed_child_id(row),
        child_name=row.child_name,
        rhyme_id=row.rhyme_id,
        language=row.language,
        status=row.status,
        date=row.started_at or row.created_at,
        duration_s=duration,
        tally=Tally.of([t.outcome for t in trials]),
        mean_prompt_level=statistics.fmean(t.prompt_level for t in scored) if scored else None,
        median_latency_s=statistics.median(latencies) if latencies else None,
        trials=_trial_lines(trials),
        paused_s=paused,
        causes=count_causes(t.cause for t in trials),
        similarity={pose: statistics.fmean(v) for pose, v in similarities.items()},
        similarity_n={pose: len(v) for pose, v in similarities.items()},
        ending=row.ending,
        line=row.line_index + 1,
        line_count=row.line_count,
        interruptions=row.interruptions,
        interrupted_s=row.interrupted_s,
    )


def session_summary(db: DbSession, session_id: str) -> SessionStats:
    """One stored session's figures and trials.

    Raises:
        KeyError: no such session.
    """
    row = session_row(db, session_id)
    return _session_stats(row, trials_by_session(db, [row.id])[row.id])


def child_report(db: DbSession, child_id: int) -> ChildReport:
    """A child's figures over every session filed under them, oldest session first.

    Raises:
        KeyError: no such child.
    """
    child = child_row(db, child_id)
    rows = child_session_rows(db, child_id)
    trials = trials_by_session(db, [r.id for r in rows])
    sessions = sorted(
        (_session_stats(r, trials[r.id]) for r in rows), key=lambda s: (s.date, s.session_id)
    )
    by_pose: dict[str, list[TrialLine]] = {}
    for stats in sessions:
        for trial in stats.trials:
            by_pose.setdefault(trial.pose_id, []).append(trial)
    return ChildReport(
        child_id=child.id,
        code=child.code,
        display_name=child.display_name,
        sessions=sessions,
        poses=[
            PoseStats(
                pose,
                Tally.of([t.outcome for t in lines]),
                count_causes(t.cause for t in lines),
            )
            for pose, lines in by_pose.items()
        ],
        total=Tally.of([t.outcome for s in sessions for t in s.trials]),
        criterion_changes=tuple(criterion_changes(db, child_id)),
        overrides=tuple(child_overrides(db, child_id)),
    )
