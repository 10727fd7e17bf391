"""Praise after a success: varied, with the child's name, stronger when independent."""

from __future__ import annotations

import logging
import random
from dataclasses import dataclass

from server.i18n.catalogue import N_, translate
from server.library.loading import REWARD_PICTURE_URL

logger = logging.getLogger(__name__)

# The robot's praise, in English; each sentence is translated into the child's language (the
# catalogue, locale/) when it is said.
PRAISE: dict[bool, tuple[str, ...]] = {
    True: (
        N_("Brilliant, {name}! You did it all by yourself!"),
        N_("Super, {name}! What a star!"),
        N_("Excellent, {name}! That's perfect!"),
        N_("Amazing, {name}! Well done!"),
    ),
    False: (
        N_("Well done, {name}!"),
        N_("Very good, {name}!"),
        N_("That's it, {name}!"),
        N_("Great, {name}!"),
    ),
}


@dataclass(frozen=True)
class Praise:
    """One praise: what the robot says and what the tablet shows (the ``praise`` topic)."""

    text: str
    picture_url: str
    strong: bool

    def to_payload(self) -> dict[str, str | bool]:
        """The ``praise`` topic payload."""
        return {"text": self.text, "picture_url": self.picture_url, "strong": self.strong}


class PraiseGiver:
    """Picks praise at random, never the same sentence twice in a row."""

    def __init__(self, rng: random.Random | None = None) -> None:
        self._rng = rng or random.Random()
        self._last: str | None = None

    def praise(self, name: str, language: str, *, strong: bool) -> Praise:
        """Praise for a success; ``strong`` for an independent one."""
        choices = [t for t in PRAISE[strong] if t != self._last]
        template = self._rng.choice(choices)
        self._last = template
        return Praise(translate(language, template, name=name), REWARD_PICTURE_URL, strong)
