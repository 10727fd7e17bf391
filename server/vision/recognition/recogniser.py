"""Per-frame pose recognition: the static classifier and the movement recognisers together.

Each frame goes to the static classifier (poses such as hands_up) and to every movement
recogniser (server/vision/recognition/moves/). A movement whose window score reaches ``movement_threshold``
wins over the static label: the moulinet passes through positions that look like
arms_crossed on single frames. And a static label is given only while the arms are held
still (server/vision/recognition/stillness.py): a movement on its way is no held pose.
"""

from __future__ import annotations

import logging
import threading
from collections.abc import Sequence
from typing import Any

from server.snapshot import Snapshot
from server.vision.recognition.classifier import NONE_LABEL, PoseClassifier, PoseScores
from server.vision.recognition.movement import MovementRecogniser
from server.vision.recognition.moves import all_movements
from server.vision.recognition.stillness import Stillness
from server.vision.skeleton import Skeleton

logger = logging.getLogger(__name__)


class Recogniser:
    """Static classifier plus movement recognisers, one verdict per frame."""

    def __init__(
        self,
        classifier: PoseClassifier,
        movements: Sequence[MovementRecogniser] | None = None,
        movement_threshold: float = 0.5,
    ) -> None:
        """Args:
        classifier: the static pose classifier (e.g. ``load_classifier("mains-en-lair")``).
        movements: movement recognisers; by default one of every movement of the library.
        movement_threshold: the score from which a movement's label wins.
        """
        self.classifier = classifier
        # The pipeline thread reads the classifier per frame; a route may swap it meanwhile.
        self._lock = threading.Lock()
        self.movements: list[MovementRecogniser] = (
            list(movements) if movements is not None else all_movements()
        )
        self.movement_threshold = movement_threshold
        self._stillness = Stillness()
        self._responding = False
        self._window_key: tuple[Any, ...] = ()

    @property
    def pose_ids(self) -> tuple[str, ...]:
        """Every label this recogniser can give besides ``none``."""
        extra = tuple(
            m.pose_id for m in self.movements if m.pose_id not in self.classifier.pose_ids
        )
        return self.classifier.pose_ids + extra

    def set_classifier(self, classifier: PoseClassifier) -> None:
        """Recognise static poses with ``classifier`` from the next frame on (thread-safe)."""
        with self._lock:
            self.classifier = classifier

    def reset(self) -> None:
        """Forget the movement windows (e.g. when a new line of the rhyme starts).

        Thread-safe: the game calls it on the event loop while frames arrive on the
        pipeline's thread.
        """
        for m in self.movements:
            m.reset()
        self._stillness.reset()

    def follow_state(self, state: Snapshot) -> None:
        """Follow the game's ``state`` payload: a response window opening clears the
        movement windows, so a movement made before it (the previous line's moulinet, or
        the last try of a repeated line) never counts in it.

        A window opens when the phase becomes ``respond`` (from another phase, or in
        another session or line); further payloads within the same window change nothing.
        """
        key = (state.session_id, state.line_index, state.trial_count)
        responding = state.phase == "respond"
        opened = responding and (not self._responding or key != self._window_key)
        self._responding, self._window_key = responding, key
        if opened:
            logger.debug("response window opened (%s): movement windows cleared", key)
            self.reset()

    def update(self, t: float, sk: Skeleton | None) -> PoseScores:
        """The verdict for the frame at time ``t`` (None: nobody in view).

        Returns:
            the static verdict with each movement's score added to ``scores``, or the
            best movement when it reaches the threshold.
        """
        with self._lock:
            classifier = self.classifier  # one model for the whole frame
        moves = {m.pose_id: m.update(t, sk) for m in self.movements}
        still = self._stillness.update(t, sk)
        if sk is None:
            static = PoseScores(NONE_LABEL, 1.0, dict.fromkeys(classifier.pose_ids, 0.0))
        else:
            static = classifier.classify(sk)
        scores = {**static.scores, **moves}
        if moves:
            # The first of the best (MOVEMENT_CLASSES' order breaks a tie).
            best = max(moves, key=lambda k: moves[k])
            if moves[best] >= self.movement_threshold:
                return PoseScores(best, moves[best], scores)
        if static.label == NONE_LABEL or not still:
            # Moving arms hold no pose: the frame's likeness to each pose stays in scores.
            return PoseScores(NONE_LABEL, 1.0 - max(scores.values(), default=0.0), scores)
        return PoseScores(static.label, static.confidence, scores, static.mirrored)
