"""What flows into and out of a game session: observations in, published events out.

The engine never knows who listens: it calls ``publish(topic, payload)`` with JSON-safe
payloads (the WebSocket hub fans them out). Topics: ``state`` (the session snapshot, sent on
every change), ``trial`` (one trial record), ``robot`` (what the simulated robot does),
``observation`` (skeleton and scores, throttled), ``praise`` and ``alert``.
"""

from __future__ import annotations

import logging
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from server.vision.classifier import PoseScores
from server.vision.skeleton import Skeleton

logger = logging.getLogger(__name__)

Publish = Callable[[str, dict[str, Any]], None]

TOPICS = ("state", "trial", "robot", "observation", "praise", "alert")


@dataclass(frozen=True, slots=True)
class PoseObservation:
    """What the camera pipeline saw at one moment.

    Attributes:
        t: capture time, ``time.monotonic()`` seconds (the engine times trials with its own
            clock, on arrival).
        person_visible: a person is in view.
        skeleton: the main person's skeleton, or None.
        scores: the recogniser's verdict, or None when nobody is in view.
    """

    t: float
    person_visible: bool
    skeleton: Skeleton | None
    scores: PoseScores | None

    def to_payload(self) -> dict[str, Any]:
        """The ``observation`` topic payload (JSON-safe)."""
        scores = self.scores
        return {
            "t": round(self.t, 3),
            "person_visible": self.person_visible,
            "skeleton": self.skeleton.to_dict() if self.skeleton is not None else None,
            "scores": {k: round(float(v), 3) for k, v in scores.scores.items()} if scores else {},
            "label": scores.label if scores else "none",
            "confidence": round(float(scores.confidence), 3) if scores else 0.0,
            "mirrored": bool(scores.mirrored) if scores else False,
        }


def alert_payload(kind: str, message: str) -> dict[str, Any]:
    """The ``alert`` topic payload; ``kind`` is a short machine name, ``message`` a sentence."""
    return {"kind": kind, "message": message}


def null_publish(topic: str, payload: dict[str, Any]) -> None:
    """A publish that drops everything (for scripts and tests that do not listen)."""
    del topic, payload
