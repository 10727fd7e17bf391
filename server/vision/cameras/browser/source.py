"""The page's camera as a frame source: JPEG frames pushed by the web layer, checked on the
loop, decoded by whoever waits for them."""

from __future__ import annotations

import io
import logging
import time

import cv2
import numpy as np
from numpy.typing import NDArray
from PIL import JpegImagePlugin

from server.vision.cameras.base import Frame, FrameSource
from server.vision.cameras.browser.limits import MAX_FRAME_PIXELS, MAX_FRAME_SIDE, MAX_JPEG_BYTES

logger = logging.getLogger(__name__)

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
