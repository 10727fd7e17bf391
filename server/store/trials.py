"""Trial records in the database, behind :class:`server.game.trials.records.TrialStore`."""

from __future__ import annotations

import logging
from typing import Any

from sqlalchemy import select
from sqlalchemy.orm import Session, sessionmaker

from server.game.trials.records import TrialRecord
from server.store.models import TrialRow

logger = logging.getLogger(__name__)

# The record's fields are the row's columns, name for name.
_FIELDS = tuple(TrialRecord.model_fields)


def row_to_record(row: TrialRow) -> TrialRecord:
    """The record a stored row holds."""
    return TrialRecord.model_validate({name: getattr(row, name) for name in _FIELDS})


def _columns(record: TrialRecord) -> dict[str, Any]:
    return {name: getattr(record, name) for name in _FIELDS}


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
