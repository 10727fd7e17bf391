"""Erase a child and everything held about them (GDPR art. 17), in one transaction.

The foreign keys cascade from the child, but the rows are deleted explicitly too, table by
table, so the erasure does not depend on the database enforcing them (SQLite only does when
asked, per connection), and then the tables are searched again: if any row still mentions the
child the transaction is rolled back and nothing is erased. Sessions played under a name only
(no child record) are not the child's: a name is not an identity.

Takes the store's session factory and the child's id; gives the rows deleted per table
(:class:`Erased`). Blocking: call it from a thread.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from datetime import timedelta

from sqlalchemy import delete, func, select, text, update
from sqlalchemy.exc import SQLAlchemyError
from sqlalchemy.orm import Session

from server.store.engine import SessionFactory
from server.store.instances import DEAD_AFTER_S, UNFINISHED
from server.store.models import (
    Child,
    ClassifierModel,
    MasteryCriterionRow,
    PoseSample,
    ServerInstance,
    SessionNoteRow,
    SessionRow,
    TargetOverrideRow,
    TrialRow,
    utcnow,
)
from server.store.report_queries import child_sessions_clause

logger = logging.getLogger(__name__)


class ErasureIncomplete(RuntimeError):
    """Rows about the child remained after the deletes (nothing was erased)."""


class ChildInPlay(RuntimeError):
    """A server sharing the database plays with the child now (nothing was erased)."""

    def __init__(self, session_ids: list[str]) -> None:
        super().__init__(f"session {', '.join(session_ids)} of this child is being played")
        self.session_ids = session_ids


def in_play(db: Session, child_id: int) -> list[str]:
    """The child's sessions running or paused on a live server, this one or another on
    the same database (a row, not this server's memory)."""
    alive = ServerInstance.heartbeat_at >= utcnow() - timedelta(seconds=DEAD_AFTER_S)
    return list(
        db.scalars(
            select(SessionRow.id).where(
                child_sessions_clause(child_id),
                SessionRow.status.in_(UNFINISHED),
                SessionRow.server_id.in_(select(ServerInstance.id).where(alive)),
            )
        )
    )


@dataclass(frozen=True)
class Erased:
    """What an erasure deleted: rows per table."""

    sessions: int
    trials: int
    pose_samples: int
    classifier_models: int
    mastery_criteria: int = 0
    target_overrides: int = 0
    session_notes: int = 0


def remaining(db: Session, child_id: int) -> dict[str, int]:
    """Rows per table that still mention the child (all zero once erased)."""
    session_ids = select(SessionRow.id).where(child_sessions_clause(child_id))

    def count(table: type[object], *where: object) -> int:
        return int(db.scalar(select(func.count()).select_from(table).where(*where)) or 0)  # type: ignore[arg-type]

    return {
        "children": count(Child, Child.id == child_id),
        "sessions": count(SessionRow, child_sessions_clause(child_id)),
        "trials": count(TrialRow, TrialRow.session_id.in_(session_ids)),
        "pose_samples": count(PoseSample, PoseSample.child_id == child_id),
        "classifier_models": count(ClassifierModel, ClassifierModel.child_id == child_id),
        "mastery_criteria": count(MasteryCriterionRow, MasteryCriterionRow.child_id == child_id),
        "target_overrides": count(TargetOverrideRow, TargetOverrideRow.child_id == child_id),
        "session_notes": count(SessionNoteRow, SessionNoteRow.session_id.in_(session_ids)),
    }


def erase_child(sessions: SessionFactory, child_id: int) -> Erased:
    """Delete a child, their sessions, trials, pose samples, classifier models, criterion
    changes, overrides of their targets and the therapists' notes on their sessions (every
    version).

    Args:
        sessions: the store's session factory.
        child_id: the child.

    Returns:
        How many rows went, per table (the child's own row besides).

    Raises:
        KeyError: no such child.
        ChildInPlay: a live server plays with the child; nothing was erased.
        ErasureIncomplete: a row still mentioned the child; nothing was erased.
    """
    with sessions.begin() as db:
        if db.get(Child, child_id) is None:
            raise KeyError(child_id)
        if playing := in_play(db, child_id):
            raise ChildInPlay(playing)
        session_ids = list(db.scalars(select(SessionRow.id).where(child_sessions_clause(child_id))))
        trials = db.execute(delete(TrialRow).where(TrialRow.session_id.in_(session_ids)))
        notes = db.execute(delete(SessionNoteRow).where(SessionNoteRow.session_id.in_(session_ids)))
        samples = db.execute(delete(PoseSample).where(PoseSample.child_id == child_id))
        models = db.execute(delete(ClassifierModel).where(ClassifierModel.child_id == child_id))
        criteria = db.execute(
            delete(MasteryCriterionRow).where(MasteryCriterionRow.child_id == child_id)
        )
        overrides = db.execute(
            delete(TargetOverrideRow).where(TargetOverrideRow.child_id == child_id)
        )
        # What other rows point at these sessions lets go of them (the foreign keys' SET NULL).
        db.execute(
            update(PoseSample).where(PoseSample.session_id.in_(session_ids)).values(session_id=None)
        )
        db.execute(
            update(SessionRow)
            .where(SessionRow.resumed_from.in_(session_ids))
            .values(resumed_from=None)
        )
        gone = db.execute(delete(SessionRow).where(SessionRow.id.in_(session_ids)))
        db.execute(delete(Child).where(Child.id == child_id))
        left = {table: n for table, n in remaining(db, child_id).items() if n}
        if left:
            # Leaving the block by an exception rolls the transaction back.
            raise ErasureIncomplete(f"child {child_id}: rows remain after erasure: {left}")
        erased = Erased(
            sessions=gone.rowcount,  # type: ignore[attr-defined]
            trials=trials.rowcount,  # type: ignore[attr-defined]
            pose_samples=samples.rowcount,  # type: ignore[attr-defined]
            classifier_models=models.rowcount,  # type: ignore[attr-defined]
            mastery_criteria=criteria.rowcount,  # type: ignore[attr-defined]
            target_overrides=overrides.rowcount,  # type: ignore[attr-defined]
            session_notes=notes.rowcount,  # type: ignore[attr-defined]
        )
    logger.info("child %s erased: %s", child_id, erased)
    _checkpoint(sessions)
    return erased


def _checkpoint(sessions: SessionFactory) -> None:
    """SQLite: fold the write-ahead log into the file and empty it, so that the erased rows'
    old pages (the child's name among them) do not stay in ``comptine.db-wal``."""
    with sessions() as db:
        if db.get_bind().dialect.name != "sqlite":
            return
        try:
            db.execute(text("PRAGMA wal_checkpoint(TRUNCATE)"))
        except SQLAlchemyError as exc:  # a reader holds it: the next checkpoint folds it
            logger.warning("after an erasure, the database log was not emptied: %s", exc)
