"""The therapist's note on a stored session: each edit a row of its own, never changed, so
the note keeps its history (who wrote what, when); the newest row is the note, and a row of
'' clears it (the versions before stay). Erased with the child (server/store/erasure.py).
Every function is blocking: call it from a plain ``def`` route or a thread.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from datetime import datetime

from sqlalchemy import select
from sqlalchemy.orm import Session

from server.store.engine import SessionFactory
from server.store.models import SessionNoteRow, SessionRow, utcnow

logger = logging.getLogger(__name__)


@dataclass(frozen=True)
class NoteVersion:
    """One version of a session's note.

    Attributes:
        text: the note as written then ('' when it was cleared).
        written_at: when.
        written_by: the therapist's name.
    """

    text: str
    written_at: datetime
    written_by: str


def note_versions(db: Session, session_id: str) -> list[NoteVersion]:
    """Every version of the session's note, oldest first (none: never written); the last
    is the note."""
    rows = db.scalars(
        select(SessionNoteRow)
        .where(SessionNoteRow.session_id == session_id)
        .order_by(SessionNoteRow.written_at, SessionNoteRow.id)
    )
    return [NoteVersion(r.text, r.written_at, r.written_by) for r in rows]


def read_note(sessions: SessionFactory, session_id: str) -> list[NoteVersion]:
    """Every version of a stored session's note, oldest first (see :func:`note_versions`).

    Raises:
        KeyError: no such stored session.
    """
    with sessions() as db:
        if db.get(SessionRow, session_id) is None:
            raise KeyError(session_id)
        return note_versions(db, session_id)


def write_note(
    sessions: SessionFactory, session_id: str, text: str, *, by: str
) -> list[NoteVersion]:
    """Make ``text`` the session's note, written now by ``by``: a new version, unless it is
    the note already (saving twice keeps one version). Returns every version, oldest first.

    Raises:
        KeyError: no such stored session.
    """
    with sessions.begin() as db:
        if db.get(SessionRow, session_id) is None:
            raise KeyError(session_id)
        versions = note_versions(db, session_id)
        current = versions[-1].text if versions else ""
        if text == current:
            return versions
        row = SessionNoteRow(session_id=session_id, text=text, written_at=utcnow(), written_by=by)
        db.add(row)
        db.flush()
        versions.append(NoteVersion(row.text, row.written_at, row.written_by))
    logger.info("session %s: note written (%d characters)", session_id, len(text))
    return versions
