"""The robot's head camera as a frame source, through NAOqi's ALVideoDevice.

Subscribed once per connection (a subscriber name may be used only 6 times on the robot, so
stale subscriptions of ours are dropped first) and unsubscribed on stop. Images arrive as
one raw buffer, uncompressed: its size is the Wi-Fi's load. The default,
``DEFAULT_FORMAT`` (server/devices/pepper/head_camera.py), is QVGA (320x240) in YUV422 (2 bytes a pixel, the camera's own
format) at 15 fps: 153.6 kB a frame, 2.3 MB/s, about 18 Mbit/s, against 110 Mbit/s for
VGA in BGR (docs/pepper.md has the arithmetic). BGR frames are a view of the buffer (no
copy); YUV422 ones are converted once, on the camera's thread. A lost robot is reported
disconnected and reached again with a growing delay, on its own ``qi`` session (the robot's
calls never wait behind a frame).
"""

from __future__ import annotations

import logging
import time
from collections.abc import Sequence
from typing import Any

import cv2
import numpy as np
from numpy.typing import NDArray

from server.devices.errors import RobotError
from server.devices.pepper.head_camera import (
    DEFAULT_FORMAT,
    K_RGB,
    K_YUV422,
    HeadCameraFormat,
)
from server.devices.pepper.net import NaoqiTarget
from server.devices.pepper.session import close_session, open_session, wait_future
from server.vision.cameras.base import Backoff, ThreadedFrameSource

logger = logging.getLogger(__name__)

TOP_CAMERA = 0
FRAME_TIMEOUT_S = 3.0


def image_from_remote(result: Sequence[Any]) -> NDArray[np.uint8]:
    """A BGR image from ``ALVideoDevice.getImageRemote``'s answer.

    Args:
        result: ``[width, height, layers, colorSpace, sec, usec, pixels, ...]``.

    Returns:
        An HxWx3 BGR array; a view of the pixel buffer when it is already BGR, converted
        from YUV422 (Y0 U Y1 V) or RGB otherwise.

    Raises:
        ValueError: the buffer does not hold width x height x layers bytes.
    """
    width, height, layers, space = (int(v) for v in result[:4])
    pixels = np.frombuffer(result[6], dtype=np.uint8)
    if pixels.size != width * height * layers:
        raise ValueError(f"camera image of {pixels.size} bytes, not {width}x{height}x{layers}")
    image = pixels.reshape(height, width, layers)
    if space == K_YUV422 and layers == 2:
        return np.asarray(cv2.cvtColor(image, cv2.COLOR_YUV2BGR_YUYV), dtype=np.uint8)
    if layers == 1:
        return np.asarray(cv2.cvtColor(image, cv2.COLOR_GRAY2BGR), dtype=np.uint8)
    if space == K_RGB:
        return np.ascontiguousarray(image[:, :, ::-1])
    return image


class NaoqiCamera(ThreadedFrameSource):
    """Frames from Pepper's top camera, read on their own thread (which unsubscribes and
    closes its session when stopped)."""

    thread_name = "naoqi-camera"

    def __init__(
        self,
        target: NaoqiTarget,
        *,
        image_format: HeadCameraFormat = DEFAULT_FORMAT,
        name: str = "comptine",
        connect_timeout_s: float = 5.0,
        reconnect_max_s: float = 10.0,
    ) -> None:
        """Args:
        target: the robot (the same one the NAOqi robot backend drives).
        image_format: resolution, colour space and rate asked of the robot (the default
            fits a clinic's Wi-Fi; see the module docstring).
        name: the subscriber name on the robot.
        connect_timeout_s: give up one connection attempt after this long.
        reconnect_max_s: the longest wait between two attempts.
        """
        super().__init__(reconnect_max_s)
        self.target = target
        self.image_format = image_format
        self._fps = image_format.fps
        self._resolution = image_format.resolution_code
        self._space = image_format.color_space_code
        self._name = name
        self._connect_timeout_s = connect_timeout_s

    def _run(self) -> None:
        backoff = Backoff(self._reconnect_max_s)
        while not self._stop.is_set():
            session = None
            try:
                session = open_session(self.target, self._connect_timeout_s)
                backoff.reset()
                self._stream(session)
            except (RobotError, ValueError) as exc:
                if not self._stop.is_set():
                    logger.warning("robot camera: %s; retrying in %.1f s", exc, backoff.delay_s)
            finally:
                if session is not None:
                    close_session(session)
            self._set_connected(False)
            if backoff.sleep(self._stop):
                return

    def _ask(self, future: Any, what: str, timeout_s: float = FRAME_TIMEOUT_S) -> Any:
        return wait_future(future, timeout_s, what, abort=self._stop.is_set)

    def _stream(self, session: Any) -> None:
        video = self._ask(session.service("ALVideoDevice", _async=True), "ALVideoDevice")
        for stale in self._ask(video.getSubscribers(_async=True), "getSubscribers"):
            if str(stale).startswith(self._name):
                self._ask(video.unsubscribe(stale, _async=True), "unsubscribe")
        handle = self._ask(
            video.subscribeCamera(
                self._name,
                TOP_CAMERA,
                self._resolution,
                self._space,
                int(round(self._fps)),
                _async=True,
            ),
            "ALVideoDevice.subscribeCamera",
        )
        logger.info("robot camera subscribed as %s", handle)
        try:
            self._read(video, handle)
        finally:
            try:
                self._ask(video.unsubscribe(handle, _async=True), "unsubscribe", 1.0)
            except RobotError as exc:
                logger.debug("robot camera: %s", exc)

    def _read(self, video: Any, handle: str) -> None:
        period = 1.0 / self._fps if self._fps > 0 else 0.0
        next_t = time.monotonic()
        last_stamp: tuple[int, int] | None = None
        while not self._stop.is_set():
            result = self._ask(video.getImageRemote(handle, _async=True), "getImageRemote")
            if result:
                stamp = (int(result[4]), int(result[5]))
                if stamp != last_stamp:  # the same image again: the camera is slower
                    last_stamp = stamp
                    self._offer(image_from_remote(result))
            next_t = self._pace(next_t, period)


def open_robot_camera(
    url: str | None,
    *,
    robot_target: NaoqiTarget | None = None,
    image_format: HeadCameraFormat = DEFAULT_FORMAT,
) -> NaoqiCamera:
    """The head camera of the robot at ``url``, or of the robot the server drives.

    Args:
        url: a NAOqi URL; None for the robot of ``robot_target``.
        robot_target: how the server reaches the robot it drives (its NAOqi backend's
            target, login included), if it drives one.
        image_format: resolution, colour space and frame rate.

    Raises:
        ValueError: no robot to take the camera of, a bad URL, or ``qi`` not installed
            (each with a sentence saying what to do).
    """
    from server.devices.errors import BackendUnavailable
    from server.devices.pepper.net import check_naoqi_url
    from server.devices.pepper.session import import_qi

    try:
        import_qi()
    except BackendUnavailable as exc:
        raise ValueError(str(exc)) from exc
    target = robot_target
    # Another robot's camera, unless the URL is the driven robot's (whose login it keeps).
    if url and (target is None or check_naoqi_url(url) != target.url):
        target = NaoqiTarget(check_naoqi_url(url))
    if target is None:
        raise ValueError(
            "the robot's camera (naoqi) needs the NAOqi robot: start the server with "
            "--robot naoqi --robot-url tcp://IP:9559"
        )
    logger.info(
        "robot camera: %dx%d %s at %g fps, about %.0f Mbit/s over the network",
        *image_format.size,
        image_format.color_space,
        image_format.fps,
        image_format.mbit_per_s,
    )
    return NaoqiCamera(target, image_format=image_format)
