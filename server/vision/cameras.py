"""Camera sources opened by their spec (server/camera_spec.py): frame sources (OpenCV, the
browser) and skeleton sources (replay; the robot's camera and the simulated child are opened
here too, from their own modules). A frame source reads on its own thread and offers
both "wait for the next fresh frame" (for the recogniser) and "the latest, never block" (for
a preview). Privacy: only the latest frame is held, in memory; nothing is written.
"""

from __future__ import annotations

import io
import logging
import threading
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import cv2
import numpy as np
from numpy.typing import NDArray
from PIL import JpegImagePlugin

from server.camera_spec import CameraConfig
from server.vision.openpose_json import iter_json_files, read_openpose
from server.vision.skeleton import Skeleton
from server.vision.sources import Frame, FrameSource, SkeletonSource, ThreadedFrameSource

if TYPE_CHECKING:
    from server.devices.pepper.camera_format import NaoqiCameraConfig
    from server.devices.pepper.net import NaoqiTarget

logger = logging.getLogger(__name__)


class CaptureCamera(ThreadedFrameSource):
    """An OpenCV ``VideoCapture`` (webcam, video file, stream) read on its own thread.

    A file plays at its own frame rate and loops; a webcam or stream that stops giving
    frames is reported disconnected and reopened with a growing delay.
    """

    def __init__(
        self,
        opener: Callable[[], cv2.VideoCapture],
        *,
        name: str,
        loop_file: bool = False,
        reconnect_max_s: float = 10.0,
    ) -> None:
        """Args:
        opener: opens the capture (called again to reconnect).
        name: for logs and errors (no secrets: a URL's password is not logged).
        loop_file: a file: pace at its fps and start over at the end.
        reconnect_max_s: the longest wait between two reopen attempts.
        """
        super().__init__()
        self._opener = opener
        self.name = name
        self._loop_file = loop_file
        self._reconnect_max_s = reconnect_max_s

    def _run(self) -> None:
        backoff = 0.5
        while not self._stop.is_set():
            cap = self._opener()
            if not cap.isOpened():
                cap.release()
                self._set_connected(False)
                logger.warning("camera %s: cannot open; retrying in %.1f s", self.name, backoff)
                self._stop.wait(backoff)
                backoff = min(backoff * 2, self._reconnect_max_s)
                continue
            backoff = 0.5
            try:
                self._read(cap)
            finally:
                cap.release()
            if not self._stop.is_set():
                self._set_connected(False)
                logger.warning("camera %s: frames stopped; reopening", self.name)
                self._stop.wait(backoff)

    def _read(self, cap: cv2.VideoCapture) -> None:
        fps = cap.get(cv2.CAP_PROP_FPS) if self._loop_file else 0.0
        period = 1.0 / fps if 1.0 <= fps <= 120.0 else (1.0 / 25.0 if self._loop_file else 0.0)
        next_t = time.monotonic()
        empty_reads = 0
        while not self._stop.is_set():
            ok, image = cap.read()
            if not ok or image is None:
                if self._loop_file and empty_reads == 0:
                    empty_reads += 1
                    cap.set(cv2.CAP_PROP_POS_FRAMES, 0)
                    continue
                return
            empty_reads = 0
            self._offer(np.asarray(image, dtype=np.uint8))
            if period:
                next_t += period
                delay = next_t - time.monotonic()
                if delay > 0:
                    self._stop.wait(delay)
                else:
                    next_t = time.monotonic()


MAX_JPEG_BYTES = 2 * 1024 * 1024
"""The largest browser-camera frame accepted, encoded (a 1080p JPEG is well under 1 MiB)."""
MAX_FRAME_SIDE = 1920
MAX_FRAME_PIXELS = 1920 * 1080
_JPEG_MAGIC = b"\xff\xd8\xff"


class FrameRefused(ValueError):
    """A browser-camera frame that is not taken, with the reason (a sentence for the page)."""


def jpeg_size(data: bytes) -> tuple[int, int]:
    """Width and height of a JPEG, read from its header only (nothing is decoded).

    Raises:
        FrameRefused: the bytes are not a JPEG, or its header cannot be read.
    """
    if not data.startswith(_JPEG_MAGIC):
        raise FrameRefused("the camera frame is not a JPEG image")
    try:
        # Pillow's JPEG reader parses the markers up to the frame header (SOF) and stops
        # there (Image.open would add its own pixel check, warning below our limit).
        with JpegImagePlugin.JpegImageFile(io.BytesIO(data)) as image:
            width, height = image.size
    except (OSError, SyntaxError, ValueError) as exc:
        raise FrameRefused(f"the camera frame's JPEG header cannot be read ({exc})") from exc
    return int(width), int(height)


class BrowserCamera(FrameSource):
    """Frames pushed by the web layer (JPEG from a page's camera over the WebSocket).

    :meth:`push_jpeg` runs on the event loop and only checks the frame (its size, that it
    is a JPEG, its dimensions from the header) and keeps it; the pixels are decoded by
    whoever waits for the frame (the pose pipeline's thread), so a big or slow frame never
    holds up the loop. One frame waits at most: a newer one replaces it (the older one is
    dropped, never queued).
    """

    def __init__(
        self,
        stale_s: float = 3.0,
        *,
        max_bytes: int = MAX_JPEG_BYTES,
        max_side: int = MAX_FRAME_SIDE,
        max_pixels: int = MAX_FRAME_PIXELS,
    ) -> None:
        """Args:
        stale_s: no decoded frame for this long counts as a lost camera.
        max_bytes: larger encoded frames are refused.
        max_side: frames wider or taller than this are refused (before decoding).
        max_pixels: frames with more pixels are refused (1920x1080 by default).
        """
        super().__init__()
        self._stale_s = stale_s
        self.max_bytes = max_bytes
        self._max_side = max_side
        self._max_pixels = max_pixels
        self._pending: bytes | None = None
        self.dropped = 0  # replaced by a newer frame before the reader took them
        self.refused = 0
        self._bad_decodes = 0

    @property
    def connected(self) -> bool:
        """A frame was decoded within ``stale_s``."""
        frame = self._latest
        return frame is not None and time.monotonic() - frame.t < self._stale_s

    def push_jpeg(self, data: bytes) -> None:
        """Check one JPEG frame and keep it for the reader to decode (never decodes here).

        Raises:
            FrameRefused: too many bytes, not a JPEG, or too many pixels (the message says
                which, for the page).
        """
        try:
            self._check(data)
        except FrameRefused as exc:
            self.refused += 1
            if self.refused in (1, 10) or self.refused % 100 == 0:
                logger.warning("browser camera: frame refused (%d so far): %s", self.refused, exc)
            raise
        with self._cond:
            if self._pending is not None:
                self.dropped += 1
            self._pending = data
            self._cond.notify_all()

    def _check(self, data: bytes) -> None:
        if len(data) > self.max_bytes:
            raise FrameRefused(
                f"the camera frame is {len(data) // 1024} KiB, over the "
                f"{self.max_bytes // 1024} KiB limit: send smaller JPEGs"
            )
        width, height = jpeg_size(data)
        if (
            min(width, height) < 1
            or max(width, height) > self._max_side
            or width * height > self._max_pixels
        ):
            raise FrameRefused(
                f"the camera frame is {width}x{height} pixels; at most "
                f"{self._max_side} on a side and {self._max_pixels} pixels (e.g. 1920x1080)"
            )

    def wait_frame(self, timeout: float) -> Frame | None:
        """Decode and return the next frame pushed, waiting up to ``timeout`` s (None if none
        came, or it could not be decoded)."""
        with self._cond:
            self._cond.wait_for(lambda: self._stop.is_set() or self._pending is not None, timeout)
            data, self._pending = self._pending, None
        if data is None:
            return None
        image = _decode_jpeg(data)
        if image is None:
            self._bad_decodes += 1
            if self._bad_decodes in (1, 10) or self._bad_decodes % 100 == 0:
                logger.warning(
                    "browser camera: a JPEG frame could not be decoded (%d so far)",
                    self._bad_decodes,
                )
            return None
        self._offer(image)
        with self._cond:
            frame = self._latest
            if frame is None or frame.seq <= self._taken:
                return None
            self._taken = frame.seq
            return frame


def _decode_jpeg(data: bytes) -> NDArray[np.uint8] | None:
    """The BGR pixels of a JPEG already checked by :meth:`BrowserCamera.push_jpeg`."""
    try:
        image = cv2.imdecode(np.frombuffer(data, dtype=np.uint8), cv2.IMREAD_COLOR)
    except cv2.error:
        return None
    return None if image is None else np.asarray(image, dtype=np.uint8)


class ReplaySource(SkeletonSource):
    """OpenPose JSON frames (a folder, one file, or a list of files) played at ``fps``."""

    def __init__(
        self, paths: Path | Sequence[Path], *, fps: float = 15.0, loop: bool = True
    ) -> None:
        """Args:
        paths: a folder (its JSON files, sorted), a file, or a list of files.
        fps: frames per second.
        loop: start over after the last frame.

        Raises:
            ValueError: no JSON file found, or one cannot be read (the message names it).
        """
        items = [paths] if isinstance(paths, Path) else list(paths)
        self._frames: list[list[Skeleton]] = []
        for path in iter_json_files(items):
            try:
                self._frames.append(read_openpose(path))
            except ValueError as exc:
                raise ValueError(f"replay: {exc}") from exc
        if not self._frames:
            raise ValueError(f"replay: no OpenPose JSON file in {', '.join(map(str, items))}")
        self._period = 1.0 / fps
        self._loop = loop
        self._index = 0
        self._next_t: float | None = None
        self._stop = threading.Event()

    @property
    def connected(self) -> bool:
        """Frames remain (always, when looping)."""
        return self._loop or self._index < len(self._frames)

    def stop(self) -> None:
        """Wake a waiting reader."""
        self._stop.set()

    def wait_skeletons(self, timeout: float) -> tuple[float, list[Skeleton]] | None:
        """The next frame's skeletons, paced at ``fps``."""
        if self._index >= len(self._frames):
            if not self._loop:
                self._stop.wait(timeout)
                return None
            self._index = 0
        now = time.monotonic()
        if self._next_t is None:
            self._next_t = now
        delay = self._next_t - now
        if delay > timeout:
            self._stop.wait(timeout)
            return None
        if delay > 0 and self._stop.wait(delay):
            return None
        frame = self._frames[self._index]
        self._index += 1
        self._next_t += self._period
        return time.monotonic(), frame


def open_frame_capture(config: CameraConfig) -> CaptureCamera:
    """The OpenCV source of a webcam, file or url spec.

    Raises:
        ValueError: the spec is not an OpenCV one.
    """
    if config.kind == "webcam" and config.index is not None:
        index = config.index
        return CaptureCamera(lambda: cv2.VideoCapture(index), name=f"webcam:{index}")
    if config.kind == "file" and config.path is not None:
        path = str(config.path)
        return CaptureCamera(lambda: cv2.VideoCapture(path), name=path, loop_file=True)
    if config.kind == "url" and config.url is not None:
        url = config.url
        shown = url.split("@")[-1]  # keep a user:password out of the logs
        return CaptureCamera(lambda: cv2.VideoCapture(url), name=shown)
    raise ValueError(f"camera {config.spec!r} is not a webcam, file or url")


def open_camera(
    config: CameraConfig,
    *,
    fps: float = 15.0,
    seed: int = 0,
    robot_target: NaoqiTarget | None = None,
    robot_camera: NaoqiCameraConfig | None = None,
) -> FrameSource | SkeletonSource:
    """The source for a parsed spec (not started).

    Args:
        config: from :func:`parse_camera_spec`.
        fps: frame rate of replay and sim-child sources.
        seed: the simulated child's random seed, unless the spec gives one.
        robot_target: the NAOqi robot the server drives, if one: ``naoqi`` takes its camera.
        robot_camera: what ``naoqi`` asks of the head camera (its default when None:
            QVGA, YUV422, 15 fps).

    Raises:
        ValueError: a replay folder without readable frames; ``naoqi`` without a NAOqi
            robot to take the camera of, or without the ``qi`` package.
    """
    if config.kind == "naoqi":
        # The robot's head camera: of the robot the NAOqi backend drives, unless a URL says.
        from server.devices.pepper.camera_format import DEFAULT_FORMAT
        from server.vision.naoqi_camera import open_robot_camera

        return open_robot_camera(
            config.url, robot_target=robot_target, image_format=robot_camera or DEFAULT_FORMAT
        )
    if config.kind == "browser":
        return BrowserCamera()
    if config.kind == "replay" and config.path is not None:
        return ReplaySource(config.path, fps=fps)
    if config.kind == "sim-child":
        from server.vision.sim_child import SimChild, SimChildConfig, SimChildSource

        chosen = seed if config.seed is None else config.seed
        return SimChildSource(SimChild(SimChildConfig(seed=chosen)), fps=fps)
    return open_frame_capture(config)
