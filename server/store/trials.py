"""Trial records in the database, behind :class:`server.game.trials.records.TrialStore`."""

from __future__ import annotations

import logging
from datetime import datetime
from typing import Any

from sqlalchemy import select
from sqlalchemy.orm import Session, sessionmaker

from server.game.trials.records import Outcome, TrialRecord
from server.store.models import SessionRow, TrialRow

logger = logging.getLogger(__name__)

# The record's fields are the row's columns, name for name.
_FIELDS = tuple(TrialRecord.model_fields)


def row_to_record(row: TrialRow) -> TrialRecord:
    """The record a stored row holds."""
    return TrialRecord.model_validate({name: getattr(row, name) for name in _FIELDS})


def _columns(record: TrialRecord) -> dict[str, Any]:
    columns = {name: getattr(record, name) for name in _FIELDS}
    columns["changes"] = [change.model_dump(mode="json") for change in record.changes]
    return columns


class SqlTrialStore:
    """Each record committed as it is added, so a killed server loses at most the trial in
    progress. Thread-safe: every call opens its own database session.

    The session row must exist first (see :class:`server.store.session_log.SqlSessionLog`).
    """

    def __init__(self, sessions: sessionmaker[Session]) -> None:
        """Args:
        sessions: the store's session factory.
        """
        self._sessions = sessions

    def add(self, record: TrialRecord) -> None:
        """Write a new record and commit it.

        Raises:
            sqlalchemy.exc.IntegrityError: no such session, or its trial number is taken.
        """
        with self._sessions.begin() as db:
            db.add(TrialRow(**_columns(record)))
        logger.debug("trial %s/%s stored", record.session_id, record.index)

    def list(self, session_id: str) -> list[TrialRecord]:
        """A session's records in trial order (empty for an unknown session)."""
        with self._sessions() as db:
            rows = db.scalars(
                select(TrialRow).where(TrialRow.session_id == session_id).order_by(TrialRow.index)
            )
            return [row_to_record(row) for row in rows]

    def replace(self, record: TrialRecord) -> None:
        """Replace the record with the same session and index, and commit.

        Raises:
            KeyError: there is none.
        """
        with self._sessions.begin() as db:
            row = db.scalar(
                select(TrialRow).where(
                    TrialRow.session_id == record.session_id, TrialRow.index == record.index
                )
            )
            if row is None:
                raise KeyError(f"no trial {record.index} in session {record.session_id}")
            for name, value in _columns(record).items():
                setattr(row, name, value)


class NotCorrectable(Exception):
    """A stored trial's verdict cannot be changed here (the reason is the message)."""


# A session in these states may be playing on another server, which keeps its trials in
# memory and would write its own version back over a change made here.
_LIVE = ("ready", "running", "paused")


def correct_trial(
    sessions: sessionmaker[Session],
    session_id: str,
    index: int,
    outcome: Outcome,
    *,
    by: str,
    at: datetime,
    reason: str,
) -> TrialRecord:
    """Change a stored trial's verdict, the change kept with the trial (who, when, why).

    Raises:
        KeyError: no such session or trial.
        NotCorrectable: the session is live (on another server): correct it there.
    """
    with sessions.begin() as db:
        session = db.get(SessionRow, session_id)
        if session is None:
            raise KeyError(f"no stored session {session_id!r}")
        if session.status in _LIVE:
            raise NotCorrectable(
                f"session {session_id} is {session.status} on another server: correct it "
                "from the dashboard that runs it"
            )
        row = db.scalar(
            select(TrialRow).where(TrialRow.session_id == session_id, TrialRow.index == index)
        )
        if row is None:
            raise KeyError(f"no trial {index + 1} in session {session_id}")
        record = row_to_record(row)
        if record.outcome == outcome:
            return record
        changed = record.changed(outcome, by, at, reason)
        for name, value in _columns(changed).items():
            setattr(row, name, value)
    logger.info("trial %s/%s corrected by %s: %s", session_id, index, by, outcome)
    return changed
