"""The robot interface every backend implements (simulated, NAOqi).

Calls are synchronous and may block (speech lasts as long as it is heard); the game calls
them only through :class:`server.robot.worker.RobotWorker`, one at a time on its thread.
Three calls come from any thread at any time and never wait for the call in progress:
:meth:`Robot.interrupt` (pause, skip), :meth:`Robot.emergency_stop` and
:meth:`Robot.release_stop`. The emergency stop's latch lives in the worker; a backend keeps a
defensive copy (set by ``emergency_stop``, cleared only by ``release_stop``) so that a call
that slipped past the worker's check a moment before the stop still does nothing.
"""

from __future__ import annotations

import logging
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, ClassVar, Protocol, runtime_checkable

from server.events import Publish
from server.library.gestures import Gesture

if TYPE_CHECKING:
    from server.devices.pepper.net import NaoqiTarget

logger = logging.getLogger(__name__)


@dataclass(frozen=True)
class StopReport:
    """What an emergency stop achieved, for the therapist.

    Attributes:
        acknowledged: the robot answered the stop (False: it may still be moving).
        message: one sentence to show, e.g. "robot unreachable: stop it by hand".
    """

    acknowledged: bool
    message: str


UNREACHABLE = "robot unreachable: stop it by hand"


@runtime_checkable
class Robot(Protocol):
    """What the game needs from a robot."""

    @property
    def is_connected(self) -> bool:
        """The robot answers."""
        ...

    def connect(self, *, move: bool = True) -> None:
        """Reach the robot and, when ``move``, wake it (stiff, standing, neutral posture).

        With ``move=False`` (the emergency stop is latched) nothing moves: the robot is only
        reached; the posture is restored by the next motion call (:meth:`perform_gesture`,
        :meth:`rest`), never by itself.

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
        """Cut any speech or sound now (harmless: allowed while the stop is latched)."""

    def perform_gesture(self, gesture: Gesture, speed: float) -> None:
        """Start a gesture and return at once (the motion goes on for its duration / speed).

        Args:
            gesture: keyframes from the neutral posture.
            speed: in (0, 1]; 0.5 takes twice as long (the prompt ladder slows down).
        """

    def rest(self) -> None:
        """Go back to the neutral posture (arms down), waking the robot first if needed."""

    def look_at(self, yaw: float, pitch: float, speed: float) -> None:
        """Start turning the head to (``yaw``, ``pitch``) and return at once.

        A new target replaces the one being reached (no queue of head motions). Angles are
        brought inside the head's joint limits and ``speed`` under the speed cap
        (server/robot/head.py); an interrupt or the stop halts the head like any motion.

        Args:
            yaw: radians, positive turns the head to the robot's left.
            pitch: radians, positive looks down.
            speed: the peak joint speed, rad/s (at most ``MAX_JOINT_SPEED``).

        Raises:
            ValueError: a non-finite angle or a speed that is not positive.
        """

    def show_on_tablet(self, url: str) -> None:
        """Show a web page on the robot's tablet."""

    def turn_base(self, angle_rad: float, speed_rad_s: float) -> None:
        """Rotate the base on the spot by ``angle_rad`` (positive: to the robot's left).

        Never a translation. Returns when the turn is over; an interrupt or the emergency
        stop cuts it (the base stops where it is).

        Raises:
            ValueError: see :func:`check_turn`.
            RobotError: the robot refused, was stopped or lost.
        """

    def base_heading(self) -> float | None:
        """Where the base faces now, as the robot measures it (radians, its odometry's yaw,
        positive to the left; any origin): read before and after each turn, so a turn counts
        what the base did, not what was asked. None when the robot cannot say. Moves
        nothing (allowed while the stop is latched)."""

    def play_sound(self, url_path: str, duration_s: float) -> None:
        """Play one of the server's own sounds (``/static/...``); returns when it is over."""

    def interrupt(self) -> None:
        """Cut speech and sound and halt the gesture now (pause, skip); any thread, no wait.

        The call in progress returns (or raises) promptly, and a call that starts afterwards
        does nothing and raises, until :meth:`clear_interrupt`.
        """

    def clear_interrupt(self) -> None:
        """Accept calls again after :meth:`interrupt` (the worker calls it before each call)."""

    def emergency_stop(self) -> StopReport:
        """Halt every motion and sound at once, from any thread; say whether the robot answered.

        Latches the backend's own flag: every moving or sounding call raises
        :class:`RobotError` until :meth:`release_stop`. Pressing again sends the stop again.
        """
        ...

    def release_stop(self) -> None:
        """Clear the stop flag (the therapist's explicit action). Moves nothing."""


@dataclass(frozen=True)
class RobotWiring:
    """What the server hands a backend as it is built.

    Attributes:
        publish: where a backend drawn by the pages (the simulated robot) publishes its
            "robot" events.
        server_port: the server's port, to guess the address the robot's tablet uses.
        tablet_token: the pairing token the robot's tablet opens the page with.
    """

    publish: Publish
    server_port: int = 8000
    tablet_token: str = ""


class BackendConfig(Protocol):
    """What a backend's config class gives the registry (server/robot/backends/registry.py).

    Attributes:
        type: the backend's name, the settings' ``robot.type`` (a pydantic ``Literal``).
        pages_speak: the pages say the robot's words (a robot with no voice of its own).
        guarded: the robot is real: while it may move, a stop guard in a process of its own
            (server/robot/guard.py) watches the server's loop over its own connection.
    """

    pages_speak: ClassVar[bool]
    guarded: ClassVar[bool]

    @property
    def type(self) -> str:  # a read-only member: each class narrows it to its Literal
        """The backend's name."""
        ...

    def build(self, wiring: RobotWiring) -> Robot:
        """The backend, not connected (connecting is the worker's job, on its thread).

        Raises:
            BackendUnavailable: the backend cannot run here (the message says why).
            ValueError: the config names a robot that cannot be (a bad address).
        """
        ...


# Optional capabilities: checked once, where the server is wired (server/services.py).


@runtime_checkable
class SensesTouch(Protocol):
    """A robot with touch sensors (Pepper's head): a touch pauses the session."""

    def add_touch_listener(self, listener: Callable[[str], object]) -> None:
        """Call ``listener(sensor name)`` on each touch, from the robot's own thread."""


@runtime_checkable
class ReachedOverNaoqi(Protocol):
    """A robot reached over NAOqi: its head camera is reached the same way, login included."""

    @property
    def target(self) -> NaoqiTarget:
        """The robot's address and login."""
        ...


def check_speed(speed: float) -> float:
    """Validate a gesture speed factor.

    Raises:
        ValueError: speed is not in (0, 1] (faster than authored would break the speed cap).
    """
    if not 0.0 < speed <= 1.0:
        raise ValueError(f"gesture speed must be in (0, 1], not {speed}")
    return speed


def rhyme_audio_name(path: Path) -> str:
    """``<rhyme id>/<path inside the rhyme's folder>`` of a rhyme's sound file (posix).

    The rhyme's folder is the nearest one up holding a ``rhyme.yaml``, so a line's audio in
    a subfolder (``audio/line1.ogg``) keeps it; a file outside any rhyme folder is named by
    its own folder and name.
    """
    for folder in path.parents:
        if (folder / "rhyme.yaml").is_file():
            return f"{folder.name}/{path.relative_to(folder).as_posix()}"
    return f"{path.parent.name}/{path.name}"
