"""What every camera source is: frames (read on a thread of their own, or pushed) or
skeletons (no estimator needed), and what each kind's config gives the registry. The
sources themselves (OpenCV, the browser, the robot's head, replays, the simulated child),
one folder each beside this module, build on these; server/vision/cameras/registry.py
picks one by its config (a ``--camera`` spec is its shorthand).

Privacy: a frame source holds only the latest frame, in memory; nothing is written.
"""

from __future__ import annotations

import logging
import threading
import time
from dataclasses import dataclass
from typing import TYPE_CHECKING, ClassVar, NamedTuple, Protocol, runtime_checkable

import numpy as np
from numpy.typing import NDArray

from server.snapshot import Snapshot
from server.vision.skeleton import Skeleton

if TYPE_CHECKING:
    from server.devices.pepper.head_camera import HeadCameraFormat
    from server.devices.pepper.net import NaoqiTarget

logger = logging.getLogger(__name__)


class Frame(NamedTuple):
    """One camera image: when it was read (``time.monotonic``), its number, BGR pixels."""

    t: float
    seq: int
    image: NDArray[np.uint8]


class FrameSource:
    """Images from a camera; subclasses fill in :meth:`_offer` from their own thread."""

    def __init__(self) -> None:
        self._cond = threading.Condition()
        self._latest: Frame | None = None
        self._taken = -1
        self._seq = 0
        self._connected = False
        self._stop = threading.Event()

    @property
    def connected(self) -> bool:
        """Frames are arriving."""
        return self._connected

    def start(self) -> None:
        """Start reading (no-op for push sources)."""

    def stop(self) -> None:
        """Stop reading and wake any waiter."""
        self._stop.set()
        with self._cond:
            self._cond.notify_all()

    def _offer(self, image: NDArray[np.uint8]) -> None:
        with self._cond:
            self._seq += 1
            self._latest = Frame(time.monotonic(), self._seq, image)
            self._connected = True
            self._cond.notify_all()

    def _set_connected(self, connected: bool) -> None:
        if connected != self._connected:
            logger.info("camera %s", "connected" if connected else "disconnected")
        self._connected = connected

    def wait_frame(self, timeout: float) -> Frame | None:
        """The next frame not returned before, waiting up to ``timeout`` s (None if none)."""
        with self._cond:
            self._cond.wait_for(
                lambda: (
                    self._stop.is_set()
                    or (self._latest is not None and self._latest.seq > self._taken)
                ),
                timeout,
            )
            frame = self._latest
            if frame is None or frame.seq <= self._taken:
                return None
            self._taken = frame.seq
            return frame

    def latest(self) -> Frame | None:
        """The most recent frame, never waiting (None before the first)."""
        return self._latest


class ThreadedFrameSource(FrameSource):
    """A frame source that reads on a thread of its own: subclasses write :meth:`_run`,
    which loops until ``self._stop`` is set, reaching a lost camera again with a
    :class:`Backoff` up to ``reconnect_max_s`` and keeping the camera's rate with
    :meth:`_pace`."""

    thread_name = "camera"

    def __init__(self, reconnect_max_s: float = 10.0) -> None:
        """Args:
        reconnect_max_s: the longest wait between two attempts to reach a lost camera
            (for a reader that reaches one again).
        """
        super().__init__()
        self._reconnect_max_s = reconnect_max_s
        self._thread: threading.Thread | None = None

    def start(self) -> None:
        """Start the reading thread."""
        if self._thread is None:
            self._stop.clear()
            self._thread = threading.Thread(target=self._run, name=self.thread_name, daemon=True)
            self._thread.start()

    def stop(self) -> None:
        """Stop and join the reading thread."""
        super().stop()
        if self._thread is not None:
            self._thread.join(5.0)
            self._thread = None

    def _run(self) -> None:
        raise NotImplementedError

    def _pace(self, next_t: float, period: float) -> float:
        """Wait for the next frame's time, ``period`` after ``next_t`` (the last one's); gives
        the time it was due, or now when the reader fell behind (it starts afresh)."""
        next_t += period
        delay = next_t - time.monotonic()
        if delay > 0:
            self._stop.wait(delay)
            return next_t
        return time.monotonic()


class Backoff:
    """The wait between two attempts to reach a lost camera: ``first_s``, doubling up to
    ``max_s``, back to ``first_s`` once the camera answers."""

    def __init__(self, max_s: float, first_s: float = 0.5) -> None:
        self._first_s = first_s
        self._max_s = max_s
        self.delay_s = first_s

    def reset(self) -> None:
        """The camera answered: the next loss waits ``first_s`` again."""
        self.delay_s = self._first_s

    def sleep(self, stop: threading.Event) -> bool:
        """Wait the delay, then double it; True when a stop cut the wait short."""
        stopped = stop.wait(self.delay_s)
        self.delay_s = min(self.delay_s * 2, self._max_s)
        return stopped


class Pacer:
    """A skeleton source's steady rate: each frame ``1 / fps`` after the one before.

    A source that fell behind by more than ``catch_up_s`` (its reader was away) starts
    afresh from now instead of rushing out the frames it missed; ``None`` never does.
    """

    def __init__(self, fps: float, stop: threading.Event, catch_up_s: float | None = None) -> None:
        self._period = 1.0 / fps
        self._stop = stop
        self._catch_up_s = catch_up_s
        self._next_t: float | None = None

    def wait_turn(self, timeout: float) -> bool:
        """Wait for the next frame's time (at most ``timeout`` s); False when it has not
        come by then or a stop woke the wait."""
        now = time.monotonic()
        if self._next_t is None or (
            self._catch_up_s is not None and self._next_t < now - self._catch_up_s
        ):
            self._next_t = now
        delay = self._next_t - now
        if delay > timeout:
            self._stop.wait(timeout)
            return False
        if delay > 0 and self._stop.wait(delay):
            return False
        self._next_t += self._period
        return True


class SkeletonSource:
    """Skeletons straight from a source, no estimator (replay files, the simulated child)."""

    @property
    def connected(self) -> bool:
        """The source is giving skeletons."""
        return True

    def start(self) -> None:
        """Start (no-op by default)."""

    def stop(self) -> None:
        """Stop (no-op by default)."""

    def wait_skeletons(self, timeout: float) -> tuple[float, list[Skeleton]] | None:
        """The next (time, skeletons), waiting up to ``timeout`` s; None when none came."""
        raise NotImplementedError


@dataclass(frozen=True)
class CameraWiring:
    """What the server hands a camera source as it is opened.

    Attributes:
        fps: the rate of sources that pace themselves (replays, the simulated child).
        seed: the simulated child's random seed, unless its spec gives one.
        robot_target: the NAOqi robot the server drives, if one: ``naoqi`` takes its camera.
        robot_format: what ``naoqi`` asks of the head camera (its default when None).
    """

    fps: float = 15.0
    seed: int = 0
    robot_target: NaoqiTarget | None = None
    robot_format: HeadCameraFormat | None = None


@runtime_checkable
class FollowsTheGame(Protocol):
    """A source that plays along (the simulated child): the pipeline hands it each ``state``
    of the active session."""

    def follow_state(self, state: Snapshot) -> None:
        """The active session's state (on the event loop)."""


class SourceConfig(Protocol):
    """What each camera kind's config class gives the registry (a pydantic model whose
    ``kind`` field names it).

    Attributes:
        gives_skeletons: the source gives skeletons directly (no pose estimator needed).
        usage: the kind's spec as the help shows it, e.g. ``webcam:N``.
    """

    gives_skeletons: ClassVar[bool]
    usage: ClassVar[str]

    @classmethod
    def from_arg(cls, arg: str) -> SourceConfig | None:
        """The config of a spec's argument (what follows ``kind:``; may be empty); None
        when the kind takes no such argument.

        Raises:
            ValueError: the argument is wrong (the message says what it should be).
        """
        ...

    @property
    def kind(self) -> str:  # a read-only member: each class narrows it to its Literal
        """The kind's name, the spec's first word."""
        ...

    @property
    def spec(self) -> str:
        """This config as a ``--camera`` spec (the shorthand it parses back from)."""
        ...

    def open(self, wiring: CameraWiring) -> FrameSource | SkeletonSource:
        """The source, not started (its code imported only now).

        Raises:
            ValueError: the source cannot be opened here (the message says why).
        """
        ...
