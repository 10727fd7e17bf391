"""The simulated robot: what it does is published on the ``robot`` topic for the pages.

The dashboard (and the tablet, in "no robot" mode) draw a Pepper-like figure from the
gesture keyframes and speak the text with the browser's speech synthesis. Speech and audio
block for as long as they would be heard (estimated from the text's length), so the game's
pace is the real one; ``time_scale=0`` makes them instant for tests.
"""

from __future__ import annotations

import logging
import threading
from pathlib import Path

from server.game.events import Publish
from server.rhymes import Gesture
from server.robot.base import RobotError, check_speed, speech_duration_s

logger = logging.getLogger(__name__)

UNKNOWN_AUDIO_S = 3.0


class SimulatedRobot:
    """A robot that exists only on screen. ``publish`` must be thread-safe (the hub's is)."""

    def __init__(self, publish: Publish, *, time_scale: float = 1.0) -> None:
        """Args:
        publish: where "robot" events go; called from the robot worker's thread.
        time_scale: multiplies every wait (1 real pace, 0 instant).
        """
        self._publish = publish
        self._time_scale = time_scale
        self._connected = False
        self._reachable = True
        self._interrupt = threading.Event()

    @property
    def is_connected(self) -> bool:
        """Connected and reachable."""
        return self._connected and self._reachable

    def set_reachable(self, reachable: bool) -> None:
        """Simulate the robot going away (or coming back), for demos and tests."""
        self._reachable = reachable

    def connect(self) -> None:
        """Connect (fails while set unreachable).

        Raises:
            RobotError: the simulated robot was made unreachable.
        """
        if not self._reachable:
            raise RobotError("the simulated robot is unreachable")
        self._connected = True
        self._publish("robot", {"action": "rest"})

    def disconnect(self) -> None:
        """Disconnect."""
        self._connected = False

    def _require(self) -> None:
        if not self.is_connected:
            raise RobotError("the robot is not connected")

    def _wait(self, seconds: float) -> None:
        self._interrupt.clear()
        if seconds * self._time_scale > 0:
            self._interrupt.wait(seconds * self._time_scale)

    def speak(self, text: str, language: str) -> None:
        """Publish the speech and wait as long as it takes to say."""
        self._require()
        duration = speech_duration_s(text)
        self._publish(
            "robot",
            {"action": "speak", "text": text, "language": language, "duration_s": duration},
        )
        self._wait(duration)

    def play_audio(self, path: Path, start_s: float | None, end_s: float | None) -> None:
        """Publish the sound to play and wait for its length (3 s when unknown)."""
        self._require()
        duration = end_s - (start_s or 0.0) if end_s is not None else UNKNOWN_AUDIO_S
        self._publish(
            "robot",
            {
                "action": "audio",
                "file": path.name,
                # The web app serves each rhyme's folder at /rhymes/<id>/.
                "url": f"/rhymes/{path.parent.name}/{path.name}",
                "start_s": start_s,
                "end_s": end_s,
                "duration_s": duration,
            },
        )
        self._wait(duration)

    def stop_audio(self) -> None:
        """Cut the current speech or sound."""
        self._interrupt.set()
        self._publish("robot", {"action": "stop_audio"})

    def perform_gesture(self, gesture: Gesture, speed: float) -> None:
        """Publish the gesture; the pages animate it (returns at once)."""
        self._require()
        self._publish(
            "robot",
            {"action": "gesture", "gesture": gesture.to_payload(), "speed": check_speed(speed)},
        )

    def rest(self) -> None:
        """Back to the neutral posture."""
        self._require()
        self._publish("robot", {"action": "rest"})

    def show_on_tablet(self, url: str) -> None:
        """Nothing to do on screen: the tablet page follows the game state itself."""
        logger.debug("simulated tablet shows %s", url)

    def emergency_stop(self) -> None:
        """Stop all at once (safe from any thread)."""
        self._interrupt.set()
        self._publish("robot", {"action": "stop"})
