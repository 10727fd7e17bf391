"""The pose pipeline: camera -> estimator -> child -> recogniser on its own thread, to asyncio.

A busy estimator never delays the event loop: the loop only receives finished
:class:`~server.vision.observation.PoseObservation` objects through ``call_soon_threadsafe``.
Everyone in view is followed with an id; the :class:`~server.vision.child.lock.ChildLock` says
which of them is the session's child, and only the child's skeleton is recognised and given
as the observation's ``skeleton``/``scores`` (the others ride along in ``people`` for the
dashboard).

When the camera stops giving frames, or the estimator keeps failing on the frames it gives
(``FAILURES_LOST`` in a row, or for ``LOST_AFTER_S``), the pipeline reports the camera
disconnected (the game pauses); it reports it back when frames are processed again.
"""

from __future__ import annotations

import asyncio
import concurrent.futures
import logging
import threading
import time
from collections.abc import Callable
from typing import TYPE_CHECKING, Any, Protocol

import cv2
import numpy as np
from numpy.typing import NDArray

from server.snapshot import Snapshot
from server.vision.cameras.base import (
    CameraWiring,
    FollowsTheGame,
    FrameSource,
    SkeletonSource,
    SourceConfig,
)
from server.vision.cameras.browser.source import BrowserCamera
from server.vision.cameras.registry import open_camera
from server.vision.child.lock import ChildLock
from server.vision.estimation.tracking import SkeletonIds
from server.vision.observation import Person, PoseObservation
from server.vision.recognition.classifier import PoseClassifier, PoseScores
from server.vision.skeleton import Skeleton

if TYPE_CHECKING:
    from server.devices.pepper.head_camera import HeadCameraFormat
    from server.devices.pepper.net import NaoqiTarget

logger = logging.getLogger(__name__)

WAIT_S = 0.5
LOST_AFTER_S = 2.0  # no frame (or no frame processed) for this long: the camera is lost
FAILURES_LOST = 10  # this many failed frames in a row: the camera is lost
PREVIEW_QUALITY = 70


class Estimator(Protocol):
    """What the pipeline needs of a pose estimator (server.vision.estimation.estimator)."""

    def estimate(self, frame_bgr: NDArray[np.uint8]) -> list[Skeleton]:
        """Skeletons found in one BGR frame."""
        ...


class PoseRecogniser(Protocol):
    """What the pipeline needs of a recogniser (server.vision.recognition.recogniser)."""

    def update(self, t: float, sk: Skeleton | None) -> PoseScores:
        """The verdict for one frame."""
        ...


class PosePipeline:
    """Runs a source (+ estimator for frame sources) and a recogniser on one thread."""

    def __init__(
        self,
        source: FrameSource | SkeletonSource,
        estimator: Estimator | None,
        recogniser: PoseRecogniser,
        on_observation: Callable[[PoseObservation], None],
        loop: asyncio.AbstractEventLoop,
        *,
        on_connection: Callable[[bool], None] | None = None,
        on_alert: Callable[[str, str, dict[str, object]], None] | None = None,
        allow_preview: bool = False,
    ) -> None:
        """Args:
        source: the camera (frames) or a skeleton source (replay, sim-child).
        estimator: needed for a frame source; unused for a skeleton source.
        recogniser: turns skeletons into pose scores.
        on_observation: called on ``loop`` with each observation.
        loop: the asyncio loop to hand observations to.
        on_connection: called on ``loop`` with True/False when the camera comes or goes.
        on_alert: called on ``loop`` with (kind, message) when the child is chosen, picked,
            lost or re-acquired (:class:`~server.vision.child.lock.ChildNotice`).
        allow_preview: keep images reachable for the dashboard preview (privacy: off).

        Raises:
            ValueError: a frame source without an estimator.
        """
        if isinstance(source, FrameSource) and estimator is None:
            raise ValueError("a camera that gives images needs a pose estimator")
        self.source = source
        self._estimator = estimator
        self._recogniser = recogniser
        self._on_observation = on_observation
        self._on_connection = on_connection
        self._on_alert = on_alert
        self._loop = loop
        self.children = ChildLock()
        self._ids = SkeletonIds()
        self._image_size: tuple[int, int] | None = None  # of the last camera frame
        self._allow_preview = allow_preview
        self._thread: threading.Thread | None = None
        self._stop = threading.Event()
        self.connected = False
        self.frames = 0
        self._last_seen = 0.0
        # The child's skeleton on the latest frame (monotonic time, skeleton), for samples.
        self._latest: tuple[float, Skeleton | None] = (0.0, None)

    def start(self) -> None:
        """Start the source and the pipeline thread."""
        if self._thread is not None:
            return
        self._stop.clear()
        self.source.start()
        self._last_seen = time.monotonic()
        self._thread = threading.Thread(target=self._run, name="pose-pipeline", daemon=True)
        self._thread.start()

    def stop(self) -> None:
        """Stop the thread and the source."""
        self._stop.set()
        self.source.stop()
        if self._thread is not None:
            self._thread.join(5.0)
            self._thread = None

    def follow_state(self, state: Snapshot) -> None:
        """The game's state: a starting session chooses its child; a source that follows the
        game (the simulated child) hears it too."""
        self.children.follow_state(state)
        if isinstance(self.source, FollowsTheGame):
            self.source.follow_state(state)

    def set_classifier(self, classifier: PoseClassifier) -> None:
        """Recognise with another static classifier from the next frame on (thread-safe).

        Raises:
            TypeError: the recogniser cannot change its classifier.
        """
        swap = getattr(self._recogniser, "set_classifier", None)
        if not callable(swap):
            raise TypeError("this pipeline's recogniser cannot change its classifier")
        swap(classifier)

    def pick_child(self, person_id: int) -> concurrent.futures.Future[bool]:
        """The therapist's pick: this person in view is the child from the next frame on.

        Returns:
            True once a frame applied it; False when they had left by then.

        Raises:
            KeyError: nobody with this id is in view.
        """
        return self.children.pick(person_id)

    def latest_person(self, max_age_s: float = 1.0) -> Skeleton | None:
        """The child on the latest frame, None when not in view or the frame is older."""
        seen_at, sk = self._latest
        if not self.connected or time.monotonic() - seen_at > max_age_s:
            return None
        return sk

    def push_jpeg(self, data: bytes) -> None:
        """Hand a page's camera frame (JPEG) to a ``browser`` camera.

        Raises:
            ValueError: the camera is not ``browser``, or the bytes are not an image.
        """
        if not isinstance(self.source, BrowserCamera):
            raise ValueError("this server's camera is not the browser's: frames are ignored")
        self.source.push_jpeg(data)

    def latest_preview_jpeg(self) -> bytes | None:
        """The latest camera image as JPEG, only when previews are allowed (else None)."""
        if not self._allow_preview or not isinstance(self.source, FrameSource):
            return None
        frame = self.source.latest()
        if frame is None:
            return None
        ok, buf = cv2.imencode(".jpg", frame.image, [cv2.IMWRITE_JPEG_QUALITY, PREVIEW_QUALITY])
        return bytes(buf.tobytes()) if ok else None

    def _hand_over(self, fn: Callable[..., None], *args: Any) -> None:
        if not self._loop.is_closed():
            try:
                self._loop.call_soon_threadsafe(fn, *args)
            except RuntimeError:
                logger.debug("event loop closed: observation dropped")

    def _set_connected(self, connected: bool) -> None:
        if connected == self.connected:
            return
        self.connected = connected
        logger.info("pose pipeline: camera %s", "back" if connected else "lost")
        if self._on_connection is not None:
            self._hand_over(self._on_connection, connected)

    def _next(self) -> tuple[float, list[Person]] | None:
        if isinstance(self.source, FrameSource):
            frame = self.source.wait_frame(WAIT_S)
            if frame is None:
                return None
            assert self._estimator is not None
            self._image_size = (int(frame.image.shape[1]), int(frame.image.shape[0]))
            track = getattr(self._estimator, "track", None)
            if callable(track):
                people: list[Person] = track(frame.image, frame.t)
                return frame.t, people
            return frame.t, self._ids.assign(self._estimator.estimate(frame.image))
        got = self.source.wait_skeletons(WAIT_S)
        return None if got is None else (got[0], self._ids.assign(got[1]))

    def _failed(self, failures: int) -> None:
        """A step raised: after enough in a row the camera counts as lost (the game pauses)."""
        if failures in (1, FAILURES_LOST) or failures % 100 == 0:
            logger.exception("pose pipeline step failed (%d times in a row)", failures)
        if failures >= FAILURES_LOST or time.monotonic() - self._last_seen > LOST_AFTER_S:
            self._set_connected(False)
        reset = getattr(self._estimator, "reset", None)
        if callable(reset):  # start afresh rather than from a state the failure left
            reset()

    def _run(self) -> None:
        failures = 0
        child_id: int | None = None
        while not self._stop.is_set():
            try:
                item = self._next()
            except Exception:
                failures += 1
                self._failed(failures)
                self._stop.wait(0.1)
                continue
            failures = 0
            now = time.monotonic()
            if item is None:
                lost = now - self._last_seen > LOST_AFTER_S or not self.source.connected
                if lost:
                    self._set_connected(False)
                continue
            self._last_seen = now
            self._set_connected(True)
            t, people = item
            width = self._image_size[0] if self._image_size is not None else None
            child, notices = self.children.choose(people, width)
            if self.children.child_id != child_id:
                child_id = self.children.child_id
                reset = getattr(self._recogniser, "reset", None)
                if callable(reset):  # movement windows belong to one person
                    reset()
            sk = child.skeleton if child is not None else None
            self._latest = (now, sk)
            scores = self._recogniser.update(t, sk)
            self.frames += 1
            obs = PoseObservation(
                t,
                sk is not None,
                sk,
                scores if sk is not None else None,
                tuple(people),
                self.children.child_id,
                self.children.state,
                self._image_size,
            )
            for notice in notices:
                logger.info("child: %s", notice.text)
                if self._on_alert is not None:
                    self._hand_over(self._on_alert, notice.kind, notice.message, notice.values)
            self._hand_over(self._on_observation, obs)


def open_pipeline(
    camera: SourceConfig,
    *,
    recogniser: PoseRecogniser,
    on_observation: Callable[[PoseObservation], None],
    loop: asyncio.AbstractEventLoop,
    load_estimator: Callable[[], Estimator] | None = None,
    on_connection: Callable[[bool], None] | None = None,
    on_alert: Callable[[str, str, dict[str, object]], None] | None = None,
    allow_images: bool = False,
    fps: float = 15.0,
    seed: int = 0,
    robot_target: NaoqiTarget | None = None,
    robot_camera: HeadCameraFormat | None = None,
) -> PosePipeline:
    """Build the pipeline of a camera (not started: call ``start()``).

    Args:
        camera: the camera's config (the settings' ``camera``; a spec string is parsed by
            :func:`server.vision.cameras.registry.parse_camera_spec`).
        recogniser: e.g. ``Recogniser(load_classifier("mains-en-lair"))``.
        on_observation: called on ``loop`` per observation (``SessionManager.observe``).
        loop: the server's event loop.
        load_estimator: builds the pose estimator; called only for image cameras.
        on_connection: camera lost/back (``SessionManager.set_camera_connected``).
        on_alert: (kind, message) when the child is chosen, picked, lost or re-acquired.
        allow_images: allow the dashboard preview (privacy: off by default).
        fps: rate of the sim-child and replay sources.
        seed: the simulated child's seed.
        robot_target: the NAOqi robot the server drives, if one (``naoqi`` takes its camera).
        robot_camera: resolution, colour space and rate of ``naoqi`` (its default if None).

    Raises:
        ValueError: an image camera without ``load_estimator``, or ``naoqi`` without a NAOqi
            robot (or without ``qi``).
    """
    wiring = CameraWiring(fps, seed, robot_target, robot_camera)
    source = open_camera(camera, wiring)
    estimator = None
    if isinstance(source, FrameSource):
        if load_estimator is None:
            raise ValueError(f"camera {camera.spec!r} gives images: a pose estimator is needed")
        estimator = load_estimator()
    return PosePipeline(
        source,
        estimator,
        recogniser,
        on_observation,
        loop,
        on_connection=on_connection,
        on_alert=on_alert,
        allow_preview=allow_images,
    )
