"""What the reports and exports read: a child's sessions (filed by id, or by the settings
they were played with), their trials, samples and models, and rows as JSON-ready dicts.

Takes one open database session (:data:`server.store.engine.DbSession`), so that a report
reads all it needs in one; gives the ORM rows. The figures computed from them are
server/reports'. Every function is blocking: call it from a plain ``def`` route or a thread.
"""

from __future__ import annotations

from collections.abc import Iterable
from datetime import datetime
from typing import Any

from sqlalchemy import ColumnElement, and_, inspect, or_, select
from sqlalchemy.orm import Session

from server.game.trials.score import SCORED_OUTCOMES
from server.store.engine import get_row
from server.store.models import (
    Base,
    Child,
    ClassifierModel,
    MasteryCriterionRow,
    PoseSample,
    SessionNoteRow,
    SessionRow,
    TargetOverrideRow,
    TrialRow,
)


def child_sessions_clause(child_id: int) -> ColumnElement[bool]:
    """The sessions filed under a child: by ``child_id``, or, for a row written before it
    was filed (``child_id`` null), by the ``child_id`` of the settings it was played with."""
    return or_(
        SessionRow.child_id == child_id,
        and_(
            SessionRow.child_id.is_(None),
            SessionRow.settings["child_id"].as_integer() == child_id,
        ),
    )


def child_row(db: Session, child_id: int) -> Child:
    """The child's record.

    Raises:
        KeyError: no such child.
    """
    return get_row(db, Child, child_id)


def session_row(db: Session, session_id: str) -> SessionRow:
    """The stored session.

    Raises:
        KeyError: no such session.
    """
    return get_row(db, SessionRow, session_id)


def child_session_rows(db: Session, child_id: int, *, in_order: bool = False) -> list[SessionRow]:
    """The sessions filed under a child (oldest created first when ``in_order``)."""
    query = select(SessionRow).where(child_sessions_clause(child_id))
    if in_order:
        query = query.order_by(SessionRow.created_at, SessionRow.id)
    return list(db.scalars(query))


def trials_by_session(db: Session, session_ids: list[str]) -> dict[str, list[TrialRow]]:
    """Each session's trials in order (every session listed, an empty list when none)."""
    found: dict[str, list[TrialRow]] = {sid: [] for sid in session_ids}
    if session_ids:
        rows = db.scalars(
            select(TrialRow)
            .where(TrialRow.session_id.in_(session_ids))
            .order_by(TrialRow.session_id, TrialRow.index)
        )
        for row in rows:
            found[row.session_id].append(row)
    return found


def child_scored_gestures(db: Session, child_id: int) -> set[str]:
    """The gestures the child has been scored on in any session (a trial with a scored
    outcome: a skipped line or an ended window leaves a gesture unmet)."""
    query = (
        select(TrialRow.pose_id)
        .join(SessionRow, SessionRow.id == TrialRow.session_id)
        .where(child_sessions_clause(child_id), TrialRow.outcome.in_(SCORED_OUTCOMES))
        .distinct()
    )
    return set(db.scalars(query))


def child_codes(db: Session, child_ids: Iterable[int]) -> dict[int, str]:
    """The codes of these children (those that exist)."""
    wanted = list(child_ids)
    if not wanted:
        return {}
    return {c.id: c.code for c in db.scalars(select(Child).where(Child.id.in_(wanted)))}


def notes_by_session(db: Session, session_ids: list[str]) -> dict[str, list[SessionNoteRow]]:
    """Each session's note versions, oldest first (every session listed)."""
    found: dict[str, list[SessionNoteRow]] = {sid: [] for sid in session_ids}
    if session_ids:
        rows = db.scalars(
            select(SessionNoteRow)
            .where(SessionNoteRow.session_id.in_(session_ids))
            .order_by(SessionNoteRow.written_at, SessionNoteRow.id)
        )
        for row in rows:
            found[row.session_id].append(row)
    return found


def child_programme_rows(
    db: Session, child_id: int
) -> tuple[list[MasteryCriterionRow], list[TargetOverrideRow]]:
    """The child's criterion changes and status overrides, oldest first."""
    criteria = db.scalars(
        select(MasteryCriterionRow)
        .where(MasteryCriterionRow.child_id == child_id)
        .order_by(MasteryCriterionRow.changed_at, MasteryCriterionRow.id)
    )
    overrides = db.scalars(
        select(TargetOverrideRow)
        .where(TargetOverrideRow.child_id == child_id)
        .order_by(TargetOverrideRow.made_at, TargetOverrideRow.id)
    )
    return list(criteria), list(overrides)


def child_pose_samples(db: Session, child_id: int) -> list[PoseSample]:
    """The child's pose samples, by id."""
    return list(
        db.scalars(
            select(PoseSample).where(PoseSample.child_id == child_id).order_by(PoseSample.id)
        )
    )


def child_classifier_models(db: Session, child_id: int) -> list[ClassifierModel]:
    """The child's classifier models, by id."""
    return list(
        db.scalars(
            select(ClassifierModel)
            .where(ClassifierModel.child_id == child_id)
            .order_by(ClassifierModel.id)
        )
    )


def _plain(value: Any) -> Any:
    return value.isoformat() if isinstance(value, datetime) else value


def row_dict(row: Base, *, leave_out: tuple[str, ...] = ()) -> dict[str, Any]:
    """A row's columns as JSON-ready values (datetimes in ISO 8601)."""
    columns = inspect(type(row)).columns
    return {c.key: _plain(getattr(row, c.key)) for c in columns if c.key not in leave_out}
