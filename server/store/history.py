"""Stored sessions as the therapist reads them back: a page of sessions, newest first, with
their trial counts per outcome; one session with its trials; what a resume would start from.

Every function is blocking: call it from a plain ``def`` route or a thread.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from datetime import datetime
from typing import Any

from pydantic import BaseModel, Field
from sqlalchemy import func, select
from sqlalchemy.orm import Session, sessionmaker

from server.game.trials.records import OUTCOMES, TrialRecord
from server.store.access import Viewer, sees_session
from server.store.engine import get_row
from server.store.models import Child, SessionRow, TrialRow
from server.store.trials import row_to_record

logger = logging.getLogger(__name__)


class StoredSession(BaseModel):
    """One stored session: who played what, how far, how it ended, and its trial counts."""

    session_id: str
    child_id: int | None
    child_code: str | None = Field(description="the child's pseudonymous code, when filed")
    child_name: str = Field(description="the name the robot used")
    therapist_id: int | None
    rhyme_id: str
    language: str
    status: str = Field(description="ready, running, paused, ended or interrupted")
    created_at: datetime
    started_at: datetime | None
    ended_at: datetime | None
    paused_s: float = Field(
        description="seconds spent paused, over the pauses that are over (left out of the "
        "reports' duration)"
    )
    line_index: int = Field(description="the line it stood on last")
    line_count: int
    start_line: int = Field(description="the line it began at")
    resumed_from: str | None = Field(description="the interrupted session it went on from")
    resumed_by: str | None = Field(description="the session that went on from this one")
    trial_count: int
    outcomes: dict[str, int] = Field(description="trials per outcome (every outcome listed)")


class StoredSessionDetail(StoredSession):
    """A stored session with its settings and its trial records, in order."""

    settings: dict[str, Any]
    trials: list[TrialRecord]


@dataclass(frozen=True)
class Page:
    """A page of stored sessions and how many match in all."""

    sessions: list[StoredSession]
    total: int


def _summary(
    row: SessionRow, code: str | None, counts: dict[str, int], resumed_by: str | None
) -> dict[str, Any]:
    outcomes = {outcome: counts.get(outcome, 0) for outcome in OUTCOMES}
    return {
        "session_id": row.id,
        "child_id": row.child_id,
        "child_code": code,
        "child_name": row.child_name,
        "therapist_id": row.therapist_id,
        "rhyme_id": row.rhyme_id,
        "language": row.language,
        "status": row.status,
        "created_at": row.created_at,
        "started_at": row.started_at,
        "ended_at": row.ended_at,
        "paused_s": row.paused_s or 0.0,
        "line_index": row.line_index,
        "line_count": row.line_count,
        "start_line": row.start_line,
        "resumed_from": row.resumed_from,
        "resumed_by": resumed_by,
        "trial_count": sum(outcomes.values()),
        "outcomes": outcomes,
    }


def _outcome_counts(db: Session, ids: list[str]) -> dict[str, dict[str, int]]:
    counts: dict[str, dict[str, int]] = {sid: {} for sid in ids}
    if ids:
        rows = db.execute(
            select(TrialRow.session_id, TrialRow.outcome, func.count())
            .where(TrialRow.session_id.in_(ids))
            .group_by(TrialRow.session_id, TrialRow.outcome)
        )
        for session_id, outcome, count in rows:
            counts[session_id][outcome] = int(count)
    return counts


def _resumed_by(db: Session, ids: list[str]) -> dict[str, str]:
    if not ids:
        return {}
    rows = db.execute(
        select(SessionRow.resumed_from, SessionRow.id)
        .where(SessionRow.resumed_from.in_(ids))
        .order_by(SessionRow.created_at)
    )
    out: dict[str, str] = {}
    for source, session_id in rows:
        out.setdefault(str(source), session_id)
    return out


def list_stored(
    sessions: sessionmaker[Session],
    *,
    child_id: int | None = None,
    status: str | None = None,
    limit: int = 50,
    offset: int = 0,
    viewer: Viewer = None,
) -> Page:
    """Stored sessions, newest first.

    Args:
        sessions: the store's session factory.
        child_id: only this child's.
        status: only those with this status.
        limit: at most this many.
        offset: after skipping this many.
        viewer: only those this therapist sees (None: every one; server/store/access.py).

    Returns:
        The page, and how many sessions match in all.
    """
    where = [sees_session(viewer)]
    if child_id is not None:
        where.append(SessionRow.child_id == child_id)
    if status is not None:
        where.append(SessionRow.status == status)
    with sessions() as db:
        total = db.scalar(select(func.count()).select_from(SessionRow).where(*where))
        rows = db.execute(
            select(SessionRow, Child.code)
            .outerjoin(Child, SessionRow.child_id == Child.id)
            .where(*where)
            .order_by(SessionRow.created_at.desc(), SessionRow.id)
            .limit(limit)
            .offset(offset)
        ).all()
        ids = [row.id for row, _ in rows]
        counts, resumed = _outcome_counts(db, ids), _resumed_by(db, ids)
        page = [
            StoredSession.model_validate(_summary(row, code, counts[row.id], resumed.get(row.id)))
            for row, code in rows
        ]
    return Page(page, int(total or 0))


def get_stored(sessions: sessionmaker[Session], session_id: str) -> StoredSessionDetail:
    """One stored session with its settings and trials.

    Raises:
        KeyError: no such session.
    """
    with sessions() as db:
        row = get_row(db, SessionRow, session_id)
        code = row.child.code if row.child is not None else None
        counts = _outcome_counts(db, [row.id])[row.id]
        summary = _summary(row, code, counts, _resumed_by(db, [row.id]).get(row.id))
        trials = [row_to_record(trial) for trial in row.trials]
        return StoredSessionDetail.model_validate(
            summary | {"settings": dict(row.settings), "trials": trials}
        )


def any_resumable(sessions: sessionmaker[Session]) -> bool:
    """Whether an interrupted session waits to be resumed (lines left, not resumed yet):
    then the demo is not set up over it (a Start or Space would play the demo instead)."""
    with sessions() as db:
        found = db.scalar(
            select(SessionRow.id)
            .where(
                SessionRow.status == "interrupted", SessionRow.line_index < SessionRow.line_count
            )
            .limit(1)
        )
        return found is not None
