"""Session rows kept in step with the game: created with the session, following its status
and line, marked interrupted when a crash left them running or paused (see
:mod:`server.store.instances` for how a crash is told from another server's live session)."""

from __future__ import annotations

import logging
import threading
from dataclasses import dataclass
from datetime import datetime
from typing import Any

from sqlalchemy import func, select, update
from sqlalchemy.exc import IntegrityError, SQLAlchemyError
from sqlalchemy.orm import Session, sessionmaker

from server.game.manager import JournalUnavailable, OpenConflict
from server.game.session.settings import SessionSettings
from server.library.rhymes import Rhyme
from server.snapshot import Snapshot
from server.store.engine import get_row
from server.store.instances import DEAD_AFTER_S, UNFINISHED, ServerIdentity, sweep
from server.store.models import Child, SessionRow, TrialRow, utcnow

logger = logging.getLogger(__name__)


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
        played_s: seconds it played before it was interrupted.
        paused_s: seconds it was paused before it was interrupted.
    """

    session_id: str
    rhyme_id: str
    status: str
    next_line: int
    line_count: int
    trial_count: int
    played_s: float = 0.0
    paused_s: float = 0.0


def _played_paused(row: SessionRow) -> tuple[float, float]:
    """Seconds ``row`` played and was paused, up to its end (or its interruption)."""
    if row.started_at is None:
        return 0.0, 0.0
    end = row.ended_at or utcnow()
    paused = row.paused_s or 0.0
    if row.paused_at is not None:  # a pause still open when it stopped
        paused += max(0.0, (end - row.paused_at).total_seconds())
    total = max(0.0, (end - row.started_at).total_seconds())
    return max(0.0, total - paused), paused


def _follow_pause(row: SessionRow, status: str, now: datetime) -> None:
    """Keep the paused time: a pause opens when the session pauses, and its length joins
    ``paused_s`` when it goes on or ends (the report's duration leaves it out)."""
    if status == "paused":
        if row.paused_at is None and row.started_at is not None:
            row.paused_at = now
    elif row.paused_at is not None:
        row.paused_s += max(0.0, (now - row.paused_at).total_seconds())
        row.paused_at = None


def _interruption(row: SessionRow, now: datetime) -> dict[str, Any]:
    """What a resume at ``now`` adds to an interrupted row: its pause in progress lasted until
    the interruption (``ended_at``), and the time since is interrupted, not paused. Read in
    the resume's own transaction; the update applies only while the row is still interrupted
    (two servers resuming it: the second changes nothing)."""
    interrupted_at = row.ended_at or now
    paused = 0.0 if row.paused_at is None else (interrupted_at - row.paused_at).total_seconds()
    return {
        "paused_s": row.paused_s + max(0.0, paused),
        "paused_at": None,
        "interruptions": row.interruptions + 1,
        "interrupted_s": row.interrupted_s + max(0.0, (now - interrupted_at).total_seconds()),
    }


class SqlSessionLog:
    """One row per game session (implements :class:`server.game.manager.SessionJournal`).

    Thread-safe; writes only when the status or the line changes, not on every ``state``.
    """

    def __init__(
        self, sessions: sessionmaker[Session], server: ServerIdentity | None = None
    ) -> None:
        """Args:
        sessions: the store's session factory.
        server: the server process whose sessions this log writes (their rows name it);
            None for a reader, or rows of no server.
        """
        self._sessions = sessions
        self.server = server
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
        child and therapist when the settings name them; or, with ``resumed_from``, reopen
        the interrupted session's row (``ready`` again, run by this server).

        Args:
            session_id: its id.
            settings: the settings it plays with (kept as JSON).
            rhyme: the rhyme it plays.
            language: what the robot speaks.
            start_line: the line it begins at.
            resumed_from: the interrupted session going on (``session_id`` itself), if any.

        Raises:
            OpenConflict: its child is no longer stored, or the session it resumes is no
                longer interrupted (another server resumed it first) or was erased.
            JournalUnavailable: any other database error.
        """
        try:
            if resumed_from is None:
                self._insert(session_id, settings, rhyme, language, start_line)
            else:
                self._reopen(session_id, settings, language)
        except IntegrityError as exc:
            # A foreign key: what the row refers to was erased meanwhile.
            raise OpenConflict(self._why_refused(settings)) from exc
        except SQLAlchemyError as exc:
            logger.exception("session %s: row not written", session_id)
            raise JournalUnavailable(
                f"the database did not record the session ({type(exc).__name__}): try again"
            ) from exc
        with self._lock:
            self._seen[session_id] = ("ready", start_line)

    def _insert(
        self,
        session_id: str,
        settings: SessionSettings,
        rhyme: Rhyme,
        language: str,
        start_line: int,
    ) -> None:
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
                    server_id=None if self.server is None else self.server.id,
                )
            )

    def _reopen(self, session_id: str, settings: SessionSettings, language: str) -> None:
        """Make the interrupted row ``session_id`` this server's, ``ready`` again.

        One conditional update: of two servers resuming it, only the first finds it
        interrupted. The time it spent interrupted (from ``ended_at``, the moment it was
        interrupted) is counted apart from its pauses: a pause it was in ends there, so the
        report's duration is still the time played.

        Raises:
            OpenConflict: it is no longer interrupted, or no longer stored.
        """
        with self._sessions.begin() as db:
            row = db.get(SessionRow, session_id)
            gap = _interruption(row, utcnow()) if row is not None else {}
            reopened = db.execute(
                update(SessionRow)
                .where(SessionRow.id == session_id, SessionRow.status == "interrupted")
                .values(
                    status="ready",
                    therapist_id=settings.therapist_id,
                    settings=settings.model_dump(mode="json"),
                    language=language,
                    ended_at=None,
                    server_id=None if self.server is None else self.server.id,
                    **gap,
                )
            )
            if reopened.rowcount == 1:  # type: ignore[attr-defined]
                return
            status = db.scalar(select(SessionRow.status).where(SessionRow.id == session_id))
        if status is None:
            raise OpenConflict(f"session {session_id} was erased meanwhile")
        raise OpenConflict(f"session {session_id} was already resumed (it is {status} now)")

    def _why_refused(self, settings: SessionSettings) -> str:
        """What an insert's integrity error most likely means, in words."""
        try:
            with self._sessions() as db:
                if settings.child_id is not None and db.get(Child, settings.child_id) is None:
                    return f"child {settings.child_id} was erased meanwhile"
        except SQLAlchemyError:
            logger.exception("could not tell why a session row was refused")
        return "the session refers to data that was deleted meanwhile"

    def changed(self, session_id: str, state: Snapshot) -> None:
        """Follow a session's ``state``: its status and current line.

        A failed write is logged, never raised: the game goes on.
        """
        key = (str(state.status), int(state.line_index or 0))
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
                if status == "ended":
                    row.ending = state.ending
                _follow_pause(row, status, utcnow())
                if status == "running" and row.started_at is None:
                    row.started_at = utcnow()
                if status == "ended" and row.ended_at is None:
                    row.ended_at = utcnow()
        except SQLAlchemyError:
            logger.exception("session %s: status %s not stored", session_id, status)

    def interrupt_unfinished(self, *, dead_after_s: float = DEAD_AFTER_S) -> list[str]:
        """Mark ``interrupted`` the sessions a crash left running or paused (at start-up):
        those of servers that are dead, not those another live server runs.

        Args:
            dead_after_s: a server silent for longer than this is dead.

        Returns:
            Their ids.
        """
        return sweep(self._sessions, self.server, dead_after_s=dead_after_s)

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
            row = get_row(db, SessionRow, session_id)
            # Trials are numbered from 0 without gaps: the next one's number is the count.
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
            played_s, paused_s = _played_paused(row)
            return ResumePoint(
                session_id=row.id,
                rhyme_id=row.rhyme_id,
                status=row.status,
                next_line=min(next_line, row.line_count),
                line_count=row.line_count,
                trial_count=int(count or 0),
                played_s=played_s,
                paused_s=paused_s,
            )
