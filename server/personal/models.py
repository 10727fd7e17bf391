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

from server.store import classifiers as rows
from server.store.engine import SessionFactory
from server.store.models import ClassifierModel
from server.vision.recognition.classifier import PoseClassifier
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
    sessions: SessionFactory,
    child_id: int,
    name: str,
    classifier: PoseClassifier,
    evaluation: dict[str, Any],
) -> ModelInfo:
    """Store a trained or uploaded model for a child (not active)."""
    info = _info(rows.insert_model(sessions, child_id, name, classifier.to_dict(), evaluation))
    logger.info("child %s: classifier %s (%s) stored", child_id, info.id, name)
    return info


def list_models(sessions: SessionFactory, child_id: int) -> list[ModelInfo]:
    """The child's models, oldest first."""
    return [_info(row) for row in rows.child_models(sessions, child_id)]


def get_model(
    sessions: SessionFactory, child_id: int, model_id: int
) -> tuple[ModelInfo, dict[str, Any]] | None:
    """One of the child's models and its parameters, None when the child has no such model."""
    row = rows.child_model(sessions, child_id, model_id)
    return None if row is None else (_info(row), row.params)


def activate(
    sessions: SessionFactory, child_id: int, model_id: int
) -> tuple[ModelInfo, dict[str, Any]] | None:
    """Make this the child's only active model; None when the child has no such model."""
    row = rows.activate(sessions, child_id, model_id)
    if row is None:
        return None
    logger.info("child %s: classifier %s active", child_id, model_id)
    return _info(row), row.params


def revert(sessions: SessionFactory, child_id: int) -> None:
    """No active model for the child: their sessions use the shipped model again."""
    rows.deactivate_all(sessions, child_id)
    logger.info("child %s: back to the shipped classifier", child_id)


def active_models(sessions: SessionFactory) -> list[tuple[ModelInfo, dict[str, Any]]]:
    """Every child's active model with its parameters (read once at start-up)."""
    return [(_info(row), row.params) for row in rows.active_models(sessions)]
