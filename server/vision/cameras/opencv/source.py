"""An OpenCV ``VideoCapture`` (webcam, video file, stream) read on a thread of its own."""

from __future__ import annotations

import logging
import time
from collections.abc import Callable

import cv2
import numpy as np

from server.vision.cameras.base import Backoff, ThreadedFrameSource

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
        super().__init__(reconnect_max_s)
        self._opener = opener
        self.name = name
        self._loop_file = loop_file

    def _run(self) -> None:
        backoff = Backoff(self._reconnect_max_s)
        while not self._stop.is_set():
            cap = self._opener()
            if not cap.isOpened():
                cap.release()
                self._set_connected(False)
                logger.warning(
                    "camera %s: cannot open; retrying in %.1f s", self.name, backoff.delay_s
                )
                backoff.sleep(self._stop)
                continue
            backoff.reset()
            try:
                self._read(cap)
            finally:
                cap.release()
            if not self._stop.is_set():
                self._set_connected(False)
                logger.warning("camera %s: frames stopped; reopening", self.name)
                self._stop.wait(backoff.delay_s)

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
                next_t = self._pace(next_t, period)


def capture(device: int | str, *, name: str, loop_file: bool = False) -> CaptureCamera:
    """A :class:`CaptureCamera` on a device number, a file or a stream address."""
    return CaptureCamera(lambda: cv2.VideoCapture(device), name=name, loop_file=loop_file)
