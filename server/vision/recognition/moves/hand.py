"""Movement recognisers (hand): a first version that scores nothing; see window.py."""

from __future__ import annotations

from server.vision.recognition.moves.window import FrameWindow, WindowRecogniser


class WaveRecogniser(WindowRecogniser):
    """wave (rhymes/poses.yaml has its definition)."""

    generator = "wave"

    def score(self, window: FrameWindow) -> tuple[float, dict[str, float]]:
        """Not yet written: nothing counts."""
        del window
        return 0.0, {}


class BeckonRecogniser(WindowRecogniser):
    """beckon (rhymes/poses.yaml has its definition)."""

    generator = "beckon"

    def score(self, window: FrameWindow) -> tuple[float, dict[str, float]]:
        """Not yet written: nothing counts."""
        del window
        return 0.0, {}


class KnockRecogniser(WindowRecogniser):
    """knock (rhymes/poses.yaml has its definition)."""

    generator = "knock"

    def score(self, window: FrameWindow) -> tuple[float, dict[str, float]]:
        """Not yet written: nothing counts."""
        del window
        return 0.0, {}
