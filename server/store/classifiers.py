"""The ``classifier_models`` table: each child's stored classifiers, at most one active.

Takes the store's session factory and the classifier's parameters as JSON; gives the ORM
rows (readable after their session closed). Building and checking a classifier is
server/personal/models.py's. Every function is blocking: call it from a plain ``def`` route
or a thread.
"""

from __future__ import annotations

from typing import Any

from sqlalchemy import select, update

from server.store.engine import SessionFactory, add_row, all_rows
from server.store.models import ClassifierModel


def insert_model(
    sessions: SessionFactory,
    child_id: int,
    name: str,
    params: dict[str, Any],
    evaluation: dict[str, Any],
) -> ClassifierModel:
    """Store a model for a child, not active."""
    return add_row(
        sessions,
        ClassifierModel(
            child_id=child_id, name=name, params=params, evaluation=evaluation, active=False
        ),
    )


def child_models(sessions: SessionFactory, child_id: int) -> list[ClassifierModel]:
    """The child's models, oldest first."""
    return all_rows(
        sessions,
        select(ClassifierModel)
        .where(ClassifierModel.child_id == child_id)
        .order_by(ClassifierModel.created_at, ClassifierModel.id),
    )


def child_model(sessions: SessionFactory, child_id: int, model_id: int) -> ClassifierModel | None:
    """One of the child's models, None when the child has no such model."""
    with sessions() as db:
        row = db.get(ClassifierModel, model_id)
        return None if row is None or row.child_id != child_id else row


def activate(sessions: SessionFactory, child_id: int, model_id: int) -> ClassifierModel | None:
    """Make this the child's only active model, in one transaction; None when the child
    has no such model."""
    with sessions.begin() as db:
        row = db.get(ClassifierModel, model_id)
        if row is None or row.child_id != child_id:
            return None
        db.execute(
            update(ClassifierModel)
            .where(ClassifierModel.child_id == child_id, ClassifierModel.id != model_id)
            .values(active=False)
        )
        row.active = True
        db.flush()
        return row


def deactivate_all(sessions: SessionFactory, child_id: int) -> None:
    """No active model for the child."""
    with sessions.begin() as db:
        db.execute(
            update(ClassifierModel).where(ClassifierModel.child_id == child_id).values(active=False)
        )


def active_models(sessions: SessionFactory) -> list[ClassifierModel]:
    """Every child's active model."""
    return all_rows(
        sessions,
        select(ClassifierModel).where(
            ClassifierModel.active.is_(True), ClassifierModel.child_id.is_not(None)
        ),
    )
