"""The simulated robot: what it does is published on the ``robot`` topic for the pages.

The dashboard (and the tablet, in "no robot" mode) draw a Pepper-like figure from the
gesture keyframes and head targets (``look``: yaw, pitch and a duration that keeps the speed
cap) and speak the text with the browser's speech synthesis. Speech and audio
block for as long as they would be heard (estimated from the text's length), so the game's
pace is the real one; ``time_scale=0`` makes them instant for tests. An interrupt or a stop
ends a wait at once; a latched stop refuses every moving or sounding call.
"""

from __future__ import annotations

import contextlib
import logging
import threading
import time
from collections.abc import Iterator
from pathlib import Path
from urllib.parse import quote

from server.devices.errors import RobotError
from server.events import Publish
from server.library.gestures import Gesture
from server.library.timing import speech_duration_s
from server.robot.backends.base import (
    UNREACHABLE,
    StopReport,
    check_speed,
    rhyme_audio_name,
)
from server.robot.head import NEUTRAL_HEAD, HeadGlide, check_pose
from server.safety.envelope import check_turn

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
        self._awake = False  # posture known (set by a moving connect or the next motion)
        self._interrupt = threading.Event()  # ends a wait: set by interrupt() and the stop
        self._halted = threading.Event()  # the stop's defensive latch
        # Held from a call's check to its send, and by the stop to latch: a stop never lands
        # between the two (on Pepper the send is undone at once instead; server/robot/backends/naoqi/robot.py).
        self._gate = threading.Lock()
        # Where the drawn head is going, so a new target's duration keeps the speed cap from
        # where the head really is (mid-way through the last motion, maybe).
        self._head = HeadGlide.still(NEUTRAL_HEAD)
        self._heading = 0.0  # radians turned since connecting (for the drawing)

    @property
    def is_connected(self) -> bool:
        """Connected and reachable."""
        return self._connected and self._reachable

    def set_reachable(self, reachable: bool) -> None:
        """Simulate the robot going away (the connection drops) or coming back."""
        self._reachable = reachable
        if not reachable:
            self._connected = False

    def connect(self, *, move: bool = True) -> None:
        """Connect (fails while set unreachable); back to rest only when ``move``.

        Raises:
            RobotError: the simulated robot was made unreachable.
        """
        if not self._reachable:
            raise RobotError("the simulated robot is unreachable")
        self._connected = True
        self._awake = False
        with self._gate:
            if move and not self._halted.is_set():
                self._wake()

    def disconnect(self) -> None:
        """Disconnect."""
        self._connected = False

    def _wake(self) -> None:
        self._publish("robot", {"action": "rest"})
        self._head = HeadGlide.still(NEUTRAL_HEAD, time.monotonic())
        self._awake = True

    def _freeze_head(self) -> None:
        """The head stops where it is (the figure freezes on an interrupt or the stop)."""
        now = time.monotonic()
        self._head = HeadGlide.still(self._head.at(now), now)

    def _require(self) -> None:
        """Raise unless a moving or sounding call may go ahead now."""
        if not self.is_connected:
            raise RobotError("the robot is not connected")
        if self._halted.is_set():
            raise RobotError("the emergency stop is on")
        if self._interrupt.is_set():
            raise RobotError("interrupted")

    @contextlib.contextmanager
    def _acting(self) -> Iterator[None]:
        """Check that a moving or sounding call may go ahead, and send it, under the gate."""
        with self._gate:
            self._require()
            yield

    def _wait(self, seconds: float) -> None:
        if seconds * self._time_scale > 0:
            self._interrupt.wait(seconds * self._time_scale)

    def speak(self, text: str, language: str) -> None:
        """Publish the speech and wait as long as it takes to say."""
        duration = speech_duration_s(text)
        with self._acting():
            self._publish(
                "robot",
                {"action": "speak", "text": text, "language": language, "duration_s": duration},
            )
        self._wait(duration)

    def play_audio(self, path: Path, start_s: float | None, end_s: float | None) -> None:
        """Publish the sound to play and wait for its length (3 s when unknown)."""
        duration = end_s - (start_s or 0.0) if end_s is not None else UNKNOWN_AUDIO_S
        # The web app serves each rhyme's folder at /rhymes/<id>/.
        url = f"/rhymes/{quote(rhyme_audio_name(path))}"
        self._play(path.name, url, start_s, end_s, duration)

    def _play(
        self, file: str, url: str, start_s: float | None, end_s: float | None, duration_s: float
    ) -> None:
        """Publish an ``audio`` event (the pages play ``url`` from ``start_s`` to ``end_s``)
        and wait for its length."""
        payload = {
            "action": "audio",
            "file": file,
            "url": url,
            "start_s": start_s,
            "end_s": end_s,
            "duration_s": duration_s,
        }
        with self._acting():
            self._publish("robot", payload)
        self._wait(duration_s)

    def stop_audio(self) -> None:
        """Cut the current speech or sound."""
        self._interrupt.set()
        self._publish("robot", {"action": "stop_audio"})

    def perform_gesture(self, gesture: Gesture, speed: float) -> None:
        """Publish the gesture; the pages animate it (returns at once)."""
        payload = {
            "action": "gesture",
            "gesture": gesture.to_payload(),
            "speed": check_speed(speed),
        }
        with self._acting():
            if not self._awake:
                self._wake()
            self._publish("robot", payload)

    def rest(self) -> None:
        """Back to the neutral posture."""
        with self._acting():
            self._wake()

    def look_at(self, yaw: float, pitch: float, speed: float) -> None:
        """Publish a head motion from where the head is; the pages animate it (returns at once).

        The event carries the target (inside the limits) and a duration long enough for the
        eased motion's peak speed to stay at ``speed`` (capped).
        """
        target = check_pose(yaw, pitch)
        with self._acting():
            if not self._awake:
                self._wake()
            now = time.monotonic()
            glide = HeadGlide.towards(self._head.at(now), target, now, speed)
            self._head = glide
            self._publish(
                "robot",
                {
                    "action": "look",
                    "yaw": round(target.yaw, 4),
                    "pitch": round(target.pitch, 4),
                    "duration_s": glide.duration_s,
                },
            )

    def turn_base(self, angle_rad: float, speed_rad_s: float) -> None:
        """Publish the turn (the figure shows its heading) and wait as long as it lasts."""
        check_turn(angle_rad, speed_rad_s)
        duration = abs(angle_rad) / speed_rad_s
        with self._acting():
            self._publish(
                "robot",
                {
                    "action": "turn_base",
                    "angle_rad": round(angle_rad, 4),
                    "speed_rad_s": round(speed_rad_s, 4),
                    "heading_rad": round(self._heading + angle_rad, 4),
                    "duration_s": round(duration, 3),
                },
            )
        started = time.monotonic()
        try:
            self._wait(duration)
        finally:
            # What the base did: all of it, or the part made before a cut.
            took = duration * self._time_scale
            done = 1.0 if took <= 0 else min(1.0, (time.monotonic() - started) / took)
            if self._interrupt.is_set() and took > 0:
                self._heading += angle_rad * done
            else:
                self._heading += angle_rad

    def base_heading(self) -> float | None:
        """The heading the simulated base has turned to since connecting."""
        return self._heading

    def play_sound(self, url_path: str, duration_s: float) -> None:
        """Publish the sound (the pages play it) and wait for its length."""
        self._play(url_path.rsplit("/", 1)[-1], url_path, None, None, duration_s)

    def show_on_tablet(self, url: str) -> None:
        """Nothing to do on screen: the tablet page follows the game state itself."""
        logger.debug("simulated tablet shows %s", url)

    def interrupt(self) -> None:
        """Cut the speech or sound and freeze the figure (any thread)."""
        with self._gate:
            self._interrupt.set()
        self._freeze_head()
        self._publish("robot", {"action": "stop", "cause": "interrupt"})

    def clear_interrupt(self) -> None:
        """Accept calls again after an interrupt (not after a latched stop)."""
        if not self._halted.is_set():
            self._interrupt.clear()

    def emergency_stop(self) -> StopReport:
        """Stop all at once and latch (any thread); unacknowledged while unreachable."""
        with self._gate:  # a call checked before this is sent before it, not after
            self._halted.set()
            self._interrupt.set()
        self._freeze_head()
        if not self._reachable:
            return StopReport(False, UNREACHABLE)
        self._publish("robot", {"action": "stop"})
        return StopReport(True, "the robot has stopped")

    def release_stop(self) -> None:
        """Clear the stop's latch; nothing moves until the next call."""
        self._halted.clear()
        self._interrupt.clear()
