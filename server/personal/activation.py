"""Activate a child's model or revert to the shipped one, in the database and live.

The database says which model is active (it survives a restart); the
:class:`~server.personal.switch.ClassifierSwitch` holds the loaded models, so a child's
session that is playing switches at once.
"""

from __future__ import annotations

import logging

from server.personal import models
from server.personal.models import ModelInfo
from server.personal.switch import ClassifierSwitch
from server.store import Store

logger = logging.getLogger(__name__)


def load_active_models(switch: ClassifierSwitch, store: Store) -> int:
    """Load every child's active model into the switch (at start-up); returns how many.

    A stored model that no longer loads is skipped with a warning: that child plays with
    the shipped model rather than the server refusing to start.
    """
    n = 0
    for info, params in models.active_models(store.sessions):
        assert info.child_id is not None
        try:
            clf = models.parse_classifier(params)
        except ValueError as exc:
            logger.warning(
                "child %s: active classifier %s skipped: %s", info.child_id, info.id, exc
            )
            continue
        switch.set_model(info.child_id, info.id, info.name, clf)
        n += 1
    return n


def activate_model(
    store: Store, switch: ClassifierSwitch | None, child_id: int, model_id: int
) -> ModelInfo | None:
    """Make the model the child's active one; None when the child has no such model.

    Raises:
        ValueError: the stored parameters do not load (the model stays inactive).
    """
    found = models.get_model(store.sessions, child_id, model_id)
    if found is None:
        return None
    clf = models.parse_classifier(found[1])  # before activating: a broken one stays off
    activated = models.activate(store.sessions, child_id, model_id)
    if activated is None:  # deleted meanwhile
        return None
    info = activated[0]
    if switch is not None:
        switch.set_model(child_id, info.id, info.name, clf)
    return info


def revert_to_shipped(store: Store, switch: ClassifierSwitch | None, child_id: int) -> None:
    """No active model for the child: their sessions recognise with the shipped model."""
    models.revert(store.sessions, child_id)
    if switch is not None:
        switch.set_model(child_id, None)
