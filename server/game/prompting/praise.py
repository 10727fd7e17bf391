"""Praise after a success: varied, with the child's name, stronger when independent."""

from __future__ import annotations

import logging
import random
from dataclasses import dataclass

from server.library.loading import REWARD_PICTURE_URL

logger = logging.getLogger(__name__)

PRAISE: dict[str, dict[bool, tuple[str, ...]]] = {
    "fr": {
        True: (
            "Bravo {name} ! Tu as réussi tout de suite !",
            "Super, {name} ! Quelle belle réussite !",
            "Excellent, {name} ! C'est parfait !",
            "Génial, {name} ! Magnifique !",
        ),
        False: ("Bravo {name} !", "Très bien, {name} !", "C'est ça, {name} !", "Super, {name} !"),
    },
    "en": {
        True: (
            "Brilliant, {name}! You did it all by yourself!",
            "Super, {name}! What a star!",
            "Excellent, {name}! That's perfect!",
            "Amazing, {name}! Well done!",
        ),
        False: ("Well done, {name}!", "Very good, {name}!", "That's it, {name}!", "Great, {name}!"),
    },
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
        choices = [t for t in PRAISE.get(language, PRAISE["en"])[strong] if t != self._last]
        template = self._rng.choice(choices)
        self._last = template
        return Praise(template.format(name=name), REWARD_PICTURE_URL, strong)
