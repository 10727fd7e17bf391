"""Which classifier the camera pipeline recognises with: the shipped one, or the playing
child's active model.

A state follower (like the simulated child's): when a session for a child with an active
model is running or paused, the pipeline switches to that model; when it ends, or another
session takes over, back to the shipped one. Active models are kept loaded here, so the
switch on the event loop never waits for the database; the REST routes that activate or
revert (on the thread pool) update them, hence the lock.
"""

from __future__ import annotations

import logging
import threading
from collections.abc import Callable
from dataclasses import dataclass

from server.snapshot import Snapshot
from server.vision.recognition.classifier import PoseClassifier

logger = logging.getLogger(__name__)

PLAYING = ("running", "paused")


@dataclass(frozen=True)
class InUse:
    """The classifier the pipeline uses now.

    Attributes:
        name: the model's name (the shipped model's, or the child's model's).
        child_id: whose model it is; None for the shipped one.
        model_id: its row id; None for the shipped one.
    """

    name: str
    child_id: int | None = None
    model_id: int | None = None


class ClassifierSwitch:
    """Keeps the pipeline's classifier in step with the playing session's child."""

    def __init__(
        self,
        shipped: PoseClassifier,
        shipped_name: str,
        apply: Callable[[PoseClassifier], None],
        child_of: Callable[[str], int | None],
    ) -> None:
        """Args:
        shipped: the model used when no child's model applies.
        shipped_name: its name.
        apply: hands a classifier to the pipeline (thread-safe).
        child_of: the child id of a session id (None: not known or no child).
        """
        self.shipped = shipped
        self.shipped_name = shipped_name
        self._apply = apply
        self._child_of = child_of
        self._lock = threading.Lock()
        self._models: dict[int, tuple[int, str, PoseClassifier]] = {}
        self._playing_child: int | None = None
        self.in_use = InUse(shipped_name)
        self._shipped_use = self.in_use

    def set_model(
        self, child_id: int, model_id: int | None, name: str = "", clf: PoseClassifier | None = None
    ) -> None:
        """The child's active model changed (``model_id`` None: reverted to the shipped one).

        Takes effect at once when that child's session is playing.
        """
        with self._lock:
            if model_id is None or clf is None:
                self._models.pop(child_id, None)
            else:
                self._models[child_id] = (model_id, name, clf)
            playing = self._playing_child
        if playing == child_id:
            self._switch(child_id)

    def model_for(self, child_id: int) -> tuple[str, PoseClassifier] | None:
        """The child's active model (name, classifier), or None: the shipped one applies."""
        with self._lock:
            found = self._models.get(child_id)
        return None if found is None else (found[1], found[2])

    def follow_state(self, state: Snapshot) -> None:
        """Follow the active session's ``state`` payload (called on the event loop)."""
        child_id = None
        session_id = state.session_id
        if state.status in PLAYING and isinstance(session_id, str):
            child_id = self._child_of(session_id)
        with self._lock:
            self._playing_child = child_id
        self._switch(child_id)

    def _switch(self, child_id: int | None) -> None:
        with self._lock:
            found = self._models.get(child_id) if child_id is not None else None
            if found is None:
                use, clf = self._shipped_use, self.shipped
            else:
                use, clf = InUse(found[1], child_id, found[0]), found[2]
            if use == self.in_use:
                return
            self.in_use = use
            self._apply(clf)
        logger.info("recognising with %s", use)
