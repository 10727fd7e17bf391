"""The robot's head camera as a frame source, through NAOqi's ALVideoDevice.

Subscribed once per connection (a subscriber name may be used only 6 times on the robot, so
stale subscriptions of ours are dropped first) and unsubscribed on stop. Images arrive as
one raw buffer, asked for in BGR so the numpy frame is a view of that buffer: no copy
between the network and the pose estimator. A lost robot is reported disconnected and
reached again with a growing delay, on its own ``qi`` session (the robot's calls never wait
behind a frame).
"""

from __future__ import annotations

import logging
import time
from collections.abc import Sequence
from typing import Any

import cv2
import numpy as np
from numpy.typing import NDArray

from server.robot.base import RobotError
from server.robot.naoqi_net import NaoqiTarget
from server.robot.naoqi_session import close_session, open_session, wait_future
from server.vision.cameras import ThreadedFrameSource

logger = logging.getLogger(__name__)

TOP_CAMERA = 0
K_VGA = 2  # 640x480
K_RGB = 11
K_BGR = 13
FRAME_TIMEOUT_S = 3.0


def image_from_remote(result: Sequence[Any]) -> NDArray[np.uint8]:
    """A BGR image from ``ALVideoDevice.getImageRemote``'s answer.

    Args:
        result: ``[width, height, layers, colorSpace, sec, usec, pixels, ...]``.

    Returns:
        An HxWx3 BGR array; a view of the pixel buffer when it is already BGR.

    Raises:
        ValueError: the buffer does not hold width x height x layers bytes.
    """
    width, height, layers, space = (int(v) for v in result[:4])
    pixels = np.frombuffer(result[6], dtype=np.uint8)
    if pixels.size != width * height * layers:
        raise ValueError(f"camera image of {pixels.size} bytes, not {width}x{height}x{layers}")
    image = pixels.reshape(height, width, layers)
    if layers == 1:
        return np.asarray(cv2.cvtColor(image, cv2.COLOR_GRAY2BGR), dtype=np.uint8)
    if space == K_RGB:
        return np.ascontiguousarray(image[:, :, ::-1])
    return image


class NaoqiCamera(ThreadedFrameSource):
    """Frames from Pepper's top camera, 640x480, read on their own thread (which
    unsubscribes and closes its session when stopped)."""

    thread_name = "naoqi-camera"

    def __init__(
        self,
        target: NaoqiTarget,
        *,
        fps: float = 15.0,
        name: str = "comptine",
        color_space: int = K_BGR,
        connect_timeout_s: float = 5.0,
        reconnect_max_s: float = 10.0,
    ) -> None:
        """Args:
        target: the robot (the same one the NAOqi robot backend drives).
        fps: frames per second asked of the robot (VGA over Wi-Fi: keep it modest).
        name: the subscriber name on the robot.
        color_space: K_BGR (no conversion) or K_RGB.
        connect_timeout_s: give up one connection attempt after this long.
        reconnect_max_s: the longest wait between two attempts.
        """
        super().__init__()
        self.target = target
        self._fps = fps
        self._name = name
        self._space = color_space
        self._connect_timeout_s = connect_timeout_s
        self._reconnect_max_s = reconnect_max_s

    def _run(self) -> None:
        backoff = 0.5
        while not self._stop.is_set():
            session = None
            try:
                session = open_session(self.target, self._connect_timeout_s)
                backoff = 0.5
                self._stream(session)
            except (RobotError, ValueError) as exc:
                if not self._stop.is_set():
                    logger.warning("robot camera: %s; retrying in %.1f s", exc, backoff)
            finally:
                if session is not None:
                    close_session(session)
            self._set_connected(False)
            if self._stop.wait(backoff):
                return
            backoff = min(backoff * 2, self._reconnect_max_s)

    def _ask(self, future: Any, what: str, timeout_s: float = FRAME_TIMEOUT_S) -> Any:
        return wait_future(future, timeout_s, what, abort=self._stop.is_set)

    def _stream(self, session: Any) -> None:
        video = self._ask(session.service("ALVideoDevice", _async=True), "ALVideoDevice")
        for stale in self._ask(video.getSubscribers(_async=True), "getSubscribers"):
            if str(stale).startswith(self._name):
                self._ask(video.unsubscribe(stale, _async=True), "unsubscribe")
        handle = self._ask(
            video.subscribeCamera(
                self._name, TOP_CAMERA, K_VGA, self._space, int(round(self._fps)), _async=True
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
            next_t += period
            delay = next_t - time.monotonic()
            if delay > 0:
                self._stop.wait(delay)
            else:
                next_t = time.monotonic()


def open_robot_camera(
    url: str | None, *, robot_target: NaoqiTarget | None = None, fps: float = 15.0
) -> NaoqiCamera:
    """The head camera of the robot at ``url``, or of the robot the server drives.

    Args:
        url: a NAOqi URL; None for the robot of ``robot_target``.
        robot_target: how the server reaches the robot it drives (its NAOqi backend's
            target, login included), if it drives one.
        fps: frames per second.

    Raises:
        ValueError: no robot to take the camera of, a bad URL, or ``qi`` not installed
            (each with a sentence saying what to do).
    """
    from server.robot.factory import BackendUnavailable
    from server.robot.naoqi_net import check_naoqi_url
    from server.robot.naoqi_session import import_qi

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
    return NaoqiCamera(target, fps=fps)
