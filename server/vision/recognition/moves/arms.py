"""Movement recognisers (arms): a first version that scores nothing; see window.py."""

from __future__ import annotations

from server.vision.recognition.moves.window import FrameWindow, WindowRecogniser


class ClapRecogniser(WindowRecogniser):
    """clap (rhymes/poses.yaml has its definition)."""

    generator = "clap"

    def score(self, window: FrameWindow) -> tuple[float, dict[str, float]]:
        """Not yet written: nothing counts."""
        del window
        return 0.0, {}


class FlapRecogniser(WindowRecogniser):
    """flap (rhymes/poses.yaml has its definition)."""

    generator = "flap"

    def score(self, window: FrameWindow) -> tuple[float, dict[str, float]]:
        """Not yet written: nothing counts."""
        del window
        return 0.0, {}


class SwimRecogniser(WindowRecogniser):
    """swim (rhymes/poses.yaml has its definition)."""

    generator = "swim"

    def score(self, window: FrameWindow) -> tuple[float, dict[str, float]]:
        """Not yet written: nothing counts."""
        del window
        return 0.0, {}


class ClimbRecogniser(WindowRecogniser):
    """climb (rhymes/poses.yaml has its definition)."""

    generator = "climb"

    def score(self, window: FrameWindow) -> tuple[float, dict[str, float]]:
        """Not yet written: nothing counts."""
        del window
        return 0.0, {}
