"""The ``pose_samples`` table: a child's confirmed skeletons (OpenPose JSON documents).

Takes the store's session factory; gives the ORM rows (readable after their session
closed). Turning a skeleton into its document, and back, is server/personal/samples.py's.
Every function is blocking: call it from a plain ``def`` route or a thread.
"""

from __future__ import annotations

from typing import Any

from sqlalchemy import select

from server.store.engine import SessionFactory, add_row, all_rows
from server.store.models import PoseSample


def insert_sample(
    sessions: SessionFactory,
    child_id: int,
    pose_id: str,
    document: dict[str, Any],
    *,
    confirmed_by: str | None,
    session_id: str | None,
) -> PoseSample:
    """Store one sample of an existing child (its id and capture time set)."""
    return add_row(
        sessions,
        PoseSample(
            child_id=child_id,
            pose_id=pose_id,
            skeleton=document,
            confirmed_by=confirmed_by,
            session_id=session_id,
        ),
    )


def child_samples(sessions: SessionFactory, child_id: int) -> list[PoseSample]:
    """The child's samples, oldest first."""
    return all_rows(
        sessions,
        select(PoseSample)
        .where(PoseSample.child_id == child_id)
        .order_by(PoseSample.captured_at, PoseSample.id),
    )


def delete_sample(sessions: SessionFactory, child_id: int, sample_id: int) -> bool:
    """Delete one of the child's samples; False when the child has no such sample."""
    with sessions.begin() as db:
        row = db.get(PoseSample, sample_id)
        if row is None or row.child_id != child_id:
            return False
        db.delete(row)
    return True
