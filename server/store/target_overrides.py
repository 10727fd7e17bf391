"""A therapist's overrides of a target's status: made with a reason, withdrawn, never
deleted (only with the child). Whether one is in force is the reports' rule
(server/reports/overrides.py); here are only the rows. Every function is blocking.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from datetime import datetime

from sqlalchemy import select
from sqlalchemy.orm import Session

from server.store.engine import SessionFactory
from server.store.models import TargetOverrideRow, utcnow

logger = logging.getLogger(__name__)


@dataclass(frozen=True)
class StoredOverride:
    """One override as stored.

    Attributes:
        id: its id (to withdraw it).
        gesture: the target's pose or movement id.
        status: the status the therapist set.
        reason: why, in the therapist's words.
        made_at: when.
        made_by: the therapist's name.
        withdrawn_at: when it was withdrawn (None: not withdrawn).
        withdrawn_by: who withdrew it.
    """

    id: int
    gesture: str
    status: str
    reason: str
    made_at: datetime
    made_by: str
    withdrawn_at: datetime | None = None
    withdrawn_by: str | None = None


class AlreadyWithdrawn(Exception):
    """The override was withdrawn before (HTTP 409)."""


def _stored(row: TargetOverrideRow) -> StoredOverride:
    return StoredOverride(
        row.id,
        row.gesture,
        row.status,
        row.reason,
        row.made_at,
        row.made_by,
        row.withdrawn_at,
        row.withdrawn_by,
    )


def child_overrides(db: Session, child_id: int) -> list[StoredOverride]:
    """Every override of the child's targets, oldest first, withdrawn ones included."""
    rows = db.scalars(
        select(TargetOverrideRow)
        .where(TargetOverrideRow.child_id == child_id)
        .order_by(TargetOverrideRow.made_at, TargetOverrideRow.id)
    )
    return [_stored(row) for row in rows]


def add_override(
    sessions: SessionFactory, child_id: int, gesture: str, status: str, reason: str, *, by: str
) -> StoredOverride:
    """Record an override made now by ``by`` (the caller checked the gesture and status)."""
    with sessions.begin() as db:
        row = TargetOverrideRow(
            child_id=child_id,
            gesture=gesture,
            status=status,
            reason=reason,
            made_at=utcnow(),
            made_by=by,
        )
        db.add(row)
        db.flush()
        made = _stored(row)
    logger.info("child %s: %s overridden to %s", child_id, gesture, status)
    return made


def withdraw_override(
    sessions: SessionFactory, child_id: int, override_id: int, *, by: str
) -> StoredOverride:
    """Withdraw one of the child's overrides now; it stays on record.

    Raises:
        KeyError: the child has no such override.
        AlreadyWithdrawn: it was withdrawn before.
    """
    with sessions.begin() as db:
        row = db.get(TargetOverrideRow, override_id)
        if row is None or row.child_id != child_id:
            raise KeyError(override_id)
        if row.withdrawn_at is not None:
            raise AlreadyWithdrawn(f"override {override_id} was withdrawn already")
        row.withdrawn_at, row.withdrawn_by = utcnow(), by
        db.flush()
        withdrawn = _stored(row)
    logger.info("child %s: override %s withdrawn", child_id, override_id)
    return withdrawn
