"""Gestures the robot tests perform, from the real pose library."""

from __future__ import annotations

from server.library.gestures import Gesture
from server.library.loading import load_library
from server.paths import RHYMES_DIR


def hands_up() -> Gesture:
    """The shipped ``hands_up`` gesture (rhymes/poses.yaml)."""
    return load_library(RHYMES_DIR).poses["hands_up"].gesture
