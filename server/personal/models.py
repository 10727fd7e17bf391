"""A child's stored classifiers: save, list, activate one, revert to the shipped model.

At most one model per child is active; none active means the child plays with the shipped
model. Parameters are kept as the classifier file's JSON (never pickles) and rebuilt with
the same loader as model files, so an upload that loads here loads everywhere.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from datetime import datetime
from typing import Any

import numpy as np
from sqlalchemy import select, update
from sqlalchemy.orm import Session, sessionmaker

from server.store.models import ClassifierModel
from server.vision.classifier import PoseClassifier
from server.vision.skeleton import NUM_JOINTS, Skeleton

logger = logging.getLogger(__name__)


@dataclass(frozen=True)
class ModelInfo:
    """One stored model, without its parameters.

    Attributes:
        id: its row id.
        child_id: whose it is.
        name: a label for the therapist.
        active: whether the child's sessions recognise with it.
        evaluation: its figures (see :meth:`server.personal.training.PersonalResult.evaluation`).
        pose_ids: the poses it recognises.
        created_at: when it was stored (UTC).
    """

    id: int
    child_id: int | None
    name: str
    active: bool
    evaluation: dict[str, Any]
    pose_ids: list[str]
    created_at: datetime


def _info(row: ClassifierModel) -> ModelInfo:
    return ModelInfo(
        row.id,
        row.child_id,
        row.name,
        row.active,
        row.evaluation,
        list(row.params.get("pose_ids") or []),
        row.created_at,
    )


def parse_classifier(doc: Any) -> PoseClassifier:
    """Rebuild a classifier from its JSON document and check that it can score.

    Raises:
        ValueError: not a classifier, or one whose parameters cannot score (the reason).
    """
    clf = PoseClassifier.from_dict(doc)
    # A covariance that is not positive definite only fails when scored: score a probe.
    probe = np.zeros((NUM_JOINTS, 3), dtype=np.float32)
    probe[:, 0] = np.linspace(200.0, 440.0, NUM_JOINTS)
    probe[:, 1] = np.linspace(100.0, 400.0, NUM_JOINTS)
    probe[:, 2] = 1.0
    try:
        clf.classify(Skeleton.from_array(probe))
    except (np.linalg.LinAlgError, ValueError, FloatingPointError) as exc:
        raise ValueError(f"the classifier's parameters cannot score a skeleton: {exc}") from exc
    return clf


def store_model(
    sessions: sessionmaker[Session],
    child_id: int,
    name: str,
    classifier: PoseClassifier,
    evaluation: dict[str, Any],
) -> ModelInfo:
    """Store a trained or uploaded model for a child (not active)."""
    with sessions.begin() as db:
        row = ClassifierModel(
            child_id=child_id,
            name=name,
            params=classifier.to_dict(),
            evaluation=evaluation,
            active=False,
        )
        db.add(row)
        db.flush()
        info = _info(row)
    logger.info("child %s: classifier %s (%s) stored", child_id, info.id, name)
    return info


def list_models(sessions: sessionmaker[Session], child_id: int) -> list[ModelInfo]:
    """The child's models, oldest first."""
    query = (
        select(ClassifierModel)
        .where(ClassifierModel.child_id == child_id)
        .order_by(ClassifierModel.created_at, ClassifierModel.id)
    )
    with sessions() as db:
        return [_info(row) for row in db.scalars(query)]


def get_model(
    sessions: sessionmaker[Session], child_id: int, model_id: int
) -> tuple[ModelInfo, dict[str, Any]] | None:
    """One of the child's models and its parameters, None when the child has no such model."""
    with sessions() as db:
        row = db.get(ClassifierModel, model_id)
        if row is None or row.child_id != child_id:
            return None
        return _info(row), row.params


def activate(
    sessions: sessionmaker[Session], child_id: int, model_id: int
) -> tuple[ModelInfo, dict[str, Any]] | None:
    """Make this the child's only active model; None when the child has no such model."""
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
        found = _info(row), row.params
    logger.info("child %s: classifier %s active", child_id, model_id)
    return found


def revert(sessions: sessionmaker[Session], child_id: int) -> None:
    """No active model for the child: their sessions use the shipped model again."""
    with sessions.begin() as db:
        db.execute(
            update(ClassifierModel).where(ClassifierModel.child_id == child_id).values(active=False)
        )
    logger.info("child %s: back to the shipped classifier", child_id)


def active_models(sessions: sessionmaker[Session]) -> list[tuple[ModelInfo, dict[str, Any]]]:
    """Every child's active model with its parameters (read once at start-up)."""
    query = select(ClassifierModel).where(
        ClassifierModel.active.is_(True), ClassifierModel.child_id.is_not(None)
    )
    with sessions() as db:
        return [(_info(row), row.params) for row in db.scalars(query)]
