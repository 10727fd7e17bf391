"""What a session's owner (server/game/session/owner.py) receives: one message type per kind of news.

Commands carry a future the owner settles with the outcome (a value, or InvalidAction with a
sentence for the therapist); the other messages are news that nobody waits on.
"""

from __future__ import annotations

import asyncio
import logging
from dataclasses import dataclass, field
from typing import Any, Literal

from server.game.session.state import Device
from server.vision.recognition.classifier import PoseScores
from server.vision.skeleton import Skeleton

logger = logging.getLogger(__name__)

Verb = Literal[
    "start",
    "pause",
    "resume",
    "repeat",
    "skip",
    "previous",
    "override",
    "undo_override",
    "stop",
    "emergency_stop",
    "unconfirmed_stop",
    "release",
]


@dataclass
class Command:
    """A therapist's command; ``reply`` gets its outcome.

    ``stamp`` is the emergency stop's generation when the command arrived (the robot
    worker's ``stop_generation``): one from before the latest stop or release is refused
    (server/game/session/commands.py), however long it waited on its way.
    """

    verb: Verb
    args: dict[str, Any] = field(default_factory=dict)
    stamp: int | None = None
    reply: asyncio.Future[Any] = field(
        default_factory=lambda: asyncio.get_running_loop().create_future()
    )


@dataclass(frozen=True)
class Observed:
    """One observation of the camera pipeline, timed on the session's clock on arrival."""

    now: float
    visible: bool
    scores: PoseScores | None
    skeleton: Skeleton | None = None  # the child's (where they face, how close they came)
    image_size: tuple[int, int] | None = None  # (width, height) the skeleton's pixels are in


@dataclass(frozen=True)
class DeviceChanged:
    """The camera or the robot was lost, or is back."""

    device: Device
    connected: bool


@dataclass(frozen=True)
class ScriptEnded:
    """A script task finished (played to its end, or failed); stale ones are ignored."""

    task: asyncio.Task[None]


@dataclass(frozen=True)
class Tick:
    """The clock moved with no observation (the attention watch counts absences on it)."""

    now: float


@dataclass(frozen=True)
class Alert:
    """An alert raised from a callback (a trial that could not be stored)."""

    kind: str
    message: str
    values: dict[str, object]


Message = Command | Observed | DeviceChanged | ScriptEnded | Tick | Alert
