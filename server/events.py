"""What flows out of the game and the devices: published events (observations come in as
:class:`server.vision.observation.PoseObservation`, the vision package's own type). At the
bottom of the layers (docs/design.md): the game, the robot and the web side all speak it.

The engine never knows who listens: it calls ``publish(topic, payload)`` with JSON-safe
payloads (the WebSocket hub fans them out). Topics: ``state`` (the session snapshot, sent on
every change), ``trial`` (one trial record), ``robot`` (what the simulated robot does),
``observation`` (skeleton and scores, throttled), ``praise`` and ``alert``.
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Mapping
from typing import Any

logger = logging.getLogger(__name__)

Publish = Callable[[str, dict[str, Any]], None]

TOPICS = ("state", "trial", "robot", "observation", "praise", "alert")


def alert_payload(
    kind: str, message: str, values: Mapping[str, object] | None = None
) -> dict[str, Any]:
    """The ``alert`` topic payload; ``kind`` is a short machine name, ``message`` a sentence
    in English, with ``{placeholders}`` filled in from ``values``.

    The payload's ``message`` is the English sentence filled in (for scripts and logs);
    ``words`` keeps the sentence as written and its values, which a page translates
    (its catalogue has the sentence, marked where it is written).
    """
    given = {name: str(value) for name, value in (values or {}).items()}
    text = message.format(**given) if given else message
    return {"kind": kind, "message": text, "words": {"text": message, "values": given}}


def null_publish(topic: str, payload: dict[str, Any]) -> None:
    """A publish that drops everything (for scripts and tests that do not listen)."""
    del topic, payload
