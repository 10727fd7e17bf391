"""Movement recognisers (body): a first version that scores nothing; see window.py."""

from __future__ import annotations

from server.vision.recognition.moves.window import FrameWindow, WindowRecogniser


class JumpRecogniser(WindowRecogniser):
    """jump (rhymes/poses.yaml has its definition)."""

    generator = "jump"

    def score(self, window: FrameWindow) -> tuple[float, dict[str, float]]:
        """Not yet written: nothing counts."""
        del window
        return 0.0, {}


class MarchRecogniser(WindowRecogniser):
    """march (rhymes/poses.yaml has its definition)."""

    generator = "march"

    def score(self, window: FrameWindow) -> tuple[float, dict[str, float]]:
        """Not yet written: nothing counts."""
        del window
        return 0.0, {}


class JumpingJacksRecogniser(WindowRecogniser):
    """jumping_jacks (rhymes/poses.yaml has its definition)."""

    generator = "jumping_jacks"

    def score(self, window: FrameWindow) -> tuple[float, dict[str, float]]:
        """Not yet written: nothing counts."""
        del window
        return 0.0, {}


class BowRecogniser(WindowRecogniser):
    """bow (rhymes/poses.yaml has its definition)."""

    generator = "bow"

    def score(self, window: FrameWindow) -> tuple[float, dict[str, float]]:
        """Not yet written: nothing counts."""
        del window
        return 0.0, {}


class TouchToesRecogniser(WindowRecogniser):
    """touch_toes (rhymes/poses.yaml has its definition)."""

    generator = "touch_toes"

    def score(self, window: FrameWindow) -> tuple[float, dict[str, float]]:
        """Not yet written: nothing counts."""
        del window
        return 0.0, {}
