"""The robot interface every backend implements (simulated now, NAOqi with issue 4).

Calls are synchronous and may block (speech lasts as long as it is heard); the game calls
them only through :class:`server.robot.worker.RobotWorker`, one at a time on its thread.
"""

from __future__ import annotations

import logging
from pathlib import Path
from typing import Protocol, runtime_checkable

from server.rhymes import Gesture

logger = logging.getLogger(__name__)


class RobotError(RuntimeError):
    """A robot call that failed; the message says what, for the therapist."""


@runtime_checkable
class Robot(Protocol):
    """What the game needs from a robot."""

    @property
    def is_connected(self) -> bool:
        """The robot answers."""
        ...

    def connect(self) -> None:
        """Reach the robot and wake it (stiff, standing, neutral posture).

        Raises:
            RobotError: it cannot be reached.
        """

    def disconnect(self) -> None:
        """Leave the robot at rest and close the connection."""

    def speak(self, text: str, language: str) -> None:
        """Say ``text`` (language "fr", "en", ...); returns when it has been said."""

    def play_audio(self, path: Path, start_s: float | None, end_s: float | None) -> None:
        """Play a sound file, or the span [start_s, end_s] of it; returns when done."""

    def stop_audio(self) -> None:
        """Cut any speech or sound now."""

    def perform_gesture(self, gesture: Gesture, speed: float) -> None:
        """Start a gesture and return at once (the motion goes on for its duration / speed).

        Args:
            gesture: keyframes from the neutral posture.
            speed: in (0, 1]; 0.5 takes twice as long (the prompt ladder slows down).
        """

    def rest(self) -> None:
        """Go back to the neutral posture (arms down), still awake."""

    def show_on_tablet(self, url: str) -> None:
        """Show a web page on the robot's tablet."""

    def emergency_stop(self) -> None:
        """Halt every motion and sound at once. Must be safe to call from any thread."""


def check_speed(speed: float) -> float:
    """Validate a gesture speed factor.

    Raises:
        ValueError: speed is not in (0, 1] (faster than authored would break the speed cap).
    """
    if not 0.0 < speed <= 1.0:
        raise ValueError(f"gesture speed must be in (0, 1], not {speed}")
    return speed


def speech_duration_s(text: str, chars_per_s: float = 12.0) -> float:
    """How long saying ``text`` takes, roughly: a slow, clear voice for children."""
    return 0.4 + len(text) / chars_per_s
