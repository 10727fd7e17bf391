"""The movement recognisers, one class per movement of the library, sharing one design
(:mod:`server.vision.recognition.moves.window`): a sliding window of skeletons scored
against the movement's definition.

:data:`MOVEMENT_CLASSES` lists them; :func:`all_movements` makes one of each, as the game's
recogniser uses them.
"""

from __future__ import annotations

from server.vision.recognition.movement import MovementRecogniser, RollingHandsRecogniser
from server.vision.recognition.moves.arms import (
    ClapRecogniser,
    ClimbRecogniser,
    FlapRecogniser,
    SwimRecogniser,
)
from server.vision.recognition.moves.body import (
    BowRecogniser,
    JumpingJacksRecogniser,
    JumpRecogniser,
    MarchRecogniser,
    TouchToesRecogniser,
)
from server.vision.recognition.moves.hand import BeckonRecogniser, KnockRecogniser, WaveRecogniser

MOVEMENT_CLASSES: tuple[type[MovementRecogniser], ...] = (
    JumpingJacksRecogniser,
    JumpRecogniser,
    TouchToesRecogniser,
    BowRecogniser,
    MarchRecogniser,
    ClimbRecogniser,
    RollingHandsRecogniser,
    SwimRecogniser,
    FlapRecogniser,
    ClapRecogniser,
    WaveRecogniser,
    KnockRecogniser,
    BeckonRecogniser,
)
"""Every movement recogniser, in the order a tie is broken (the game's recogniser takes the
first of the movements at the best score, server/vision/recognition/recogniser.py): the
movement that asks more of the body first, since its definition holds the other's look
(a jumping jack's arms flap, a toe touch passes through a bow), then both arms before one
(the moulinet's hands pass each other as a clap's meet)."""

MOVEMENT_GENERATORS: frozenset[str] = frozenset(c.generator for c in MOVEMENT_CLASSES)
"""The generator names a movement's pose entry may give (rhymes/poses.yaml)."""


def all_movements() -> list[MovementRecogniser]:
    """A fresh recogniser of every movement (each keeps its own window)."""
    return [cls() for cls in MOVEMENT_CLASSES]


def recogniser_for(generator: str) -> MovementRecogniser:
    """A fresh recogniser of the movement whose pose entry names ``generator``.

    Raises:
        LookupError: no recogniser answers to that name.
    """
    for cls in MOVEMENT_CLASSES:
        if cls.generator == generator:
            return cls()
    raise LookupError(f"no movement recogniser answers to {generator!r}")
