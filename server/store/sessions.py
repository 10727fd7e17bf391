"""Session rows kept in step with the game: created with the session, following its status
and line, marked interrupted when a crash left them running or paused."""

from __future__ import annotations

import logging
import threading
from dataclasses import dataclass
from typing import Any

from sqlalchemy import func, select, update
from sqlalchemy.exc import SQLAlchemyError
from sqlalchemy.orm import Session, sessionmaker

from server.game.settings import SessionSettings
from server.rhymes import Rhyme
from server.store.models import SessionRow, TrialRow, utcnow

logger = logging.getLogger(__name__)

# What a session was doing when the server died: it can be resumed, not continued.
UNFINISHED = ("running", "paused")


@dataclass(frozen=True)
class ResumePoint:
    """Where a stored session would go on from.

    Attributes:
        session_id: the session.
        rhyme_id: the rhyme it played.
        status: its stored status (``interrupted`` after a crash).
        next_line: the first line without a recorded trial since the session stood there
            (``line_count`` when every line is done).
        line_count: lines in the rhyme.
        trial_count: trials recorded.
    """

    session_id: str
    rhyme_id: str
    status: str
    next_line: int
    line_count: int
    trial_count: int


class SqlSessionLog:
    """One row per game session (implements :class:`server.game.manager.SessionJournal`).

    Thread-safe; writes only when the status or the line changes, not on every ``state``.
    """

    def __init__(self, sessions: sessionmaker[Session]) -> None:
        """Args:
        sessions: the store's session factory.
        """
        self._sessions = sessions
        self._lock = threading.Lock()
        self._seen: dict[str, tuple[str, int]] = {}
        self._following = True

    def opened(
        self,
        session_id: str,
        settings: SessionSettings,
        rhyme: Rhyme,
        language: str,
        *,
        start_line: int = 0,
        resumed_from: str | None = None,
    ) -> None:
        """Write the row of a session just created (status ``ready``), filed under its
        child and therapist when the settings name them.

        Args:
            session_id: its id.
            settings: the settings it plays with (kept as JSON).
            rhyme: the rhyme it plays.
            language: what the robot speaks.
            start_line: the line it begins at.
            resumed_from: the interrupted session it goes on from, if any.
        """
        with self._sessions.begin() as db:
            db.add(
                SessionRow(
                    id=session_id,
                    child_id=settings.child_id,
                    therapist_id=settings.therapist_id,
                    child_name=settings.child_name,
                    rhyme_id=rhyme.id,
                    language=language,
                    settings=settings.model_dump(mode="json"),
                    status="ready",
                    line_index=start_line,
                    line_count=len(rhyme.lines),
                    start_line=start_line,
                    resumed_from=resumed_from,
                )
            )
        with self._lock:
            self._seen[session_id] = ("ready", start_line)

    def changed(self, session_id: str, state: dict[str, Any]) -> None:
        """Follow a session's ``state`` payload: its status and current line.

        A failed write is logged, never raised: the game goes on.
        """
        key = (str(state["status"]), int(state["line_index"]))
        with self._lock:
            if not self._following or self._seen.get(session_id) == key:
                return
            self._seen[session_id] = key
        status, line_index = key
        try:
            with self._sessions.begin() as db:
                row = db.get(SessionRow, session_id)
                if row is None:
                    logger.warning("no row for session %s: not followed", session_id)
                    return
                row.status, row.line_index = status, line_index
                if status == "running" and row.started_at is None:
                    row.started_at = utcnow()
                if status == "ended" and row.ended_at is None:
                    row.ended_at = utcnow()
        except SQLAlchemyError:
            logger.exception("session %s: status %s not stored", session_id, status)

    def interrupt_unfinished(self) -> list[str]:
        """Mark ``interrupted`` every session a crash left running or paused (at start-up).

        Returns:
            Their ids.
        """
        with self._sessions.begin() as db:
            ids = list(db.scalars(select(SessionRow.id).where(SessionRow.status.in_(UNFINISHED))))
            if ids:
                db.execute(
                    update(SessionRow)
                    .where(SessionRow.id.in_(ids))
                    .values(status="interrupted", ended_at=utcnow())
                )
        for session_id in ids:
            logger.warning("session %s was interrupted (the server stopped)", session_id)
        return ids

    def stop_following(self) -> list[str]:
        """At shutdown, before the sessions are stopped: mark the sessions this log follows
        that are running or paused ``interrupted`` (resumable, not ended), then write no more.

        Only this server's sessions: another server may share the database.

        Returns:
            Their ids.
        """
        with self._lock:
            self._following = False
            ids = [sid for sid, (status, _) in self._seen.items() if status in UNFINISHED]
        if ids:
            with self._sessions.begin() as db:
                db.execute(
                    update(SessionRow)
                    .where(SessionRow.id.in_(ids))
                    .values(status="interrupted", ended_at=utcnow())
                )
            logger.info("server stopping: sessions %s interrupted", ", ".join(ids))
        return ids

    def status(self, session_id: str) -> str:
        """A stored session's status.

        Raises:
            KeyError: no such session.
        """
        return self.resume_point(session_id).status

    def resume_point(self, session_id: str) -> ResumePoint:
        """Where a stored session would go on from: the line it stood on, or the next one
        when that line's trial was recorded.

        Raises:
            KeyError: no such session.
        """
        with self._sessions() as db:
            row = db.get(SessionRow, session_id)
            if row is None:
                raise KeyError(session_id)
            count = db.scalar(
                select(func.count()).select_from(TrialRow).where(TrialRow.session_id == row.id)
            )
            last = db.scalar(
                select(TrialRow.line_index)
                .where(TrialRow.session_id == row.id)
                .order_by(TrialRow.index.desc())
                .limit(1)
            )
            next_line = row.line_index + 1 if last == row.line_index else row.line_index
            return ResumePoint(
                session_id=row.id,
                rhyme_id=row.rhyme_id,
                status=row.status,
                next_line=min(next_line, row.line_count),
                line_count=row.line_count,
                trial_count=int(count or 0),
            )
