"""Browser-camera frames: checked on the event loop, decoded on the pipeline's thread, and
refused (with a reason) when they are not JPEG or too big, without stalling the loop."""

from __future__ import annotations

import asyncio
import threading
import time

import cv2
import numpy as np
import pytest
from numpy.typing import NDArray

from server.vision.cameras.browser.source import BrowserCamera, FrameRefused, jpeg_size
from server.vision.pipeline import PosePipeline
from server.vision.recognition.classifier import load_classifier
from server.vision.recognition.recogniser import Recogniser
from server.vision.skeleton import Skeleton


def _jpeg(height: int, width: int) -> bytes:
    ok, buf = cv2.imencode(".jpg", np.full((height, width, 3), 90, np.uint8))
    assert ok
    return buf.tobytes()


def _claiming(data: bytes, height: int, width: int) -> bytes:
    """A JPEG whose frame header (SOF0) claims other dimensions: a decompression bomb.

    OpenCV would allocate and decode all of them (16000x16000: 768 MB, seconds of CPU).
    """
    out = bytearray(data)
    sof = out.index(b"\xff\xc0")
    out[sof + 5 : sof + 9] = height.to_bytes(2, "big") + width.to_bytes(2, "big")
    return bytes(out)


def _png() -> bytes:
    ok, buf = cv2.imencode(".png", np.zeros((16, 16, 3), np.uint8))
    assert ok
    return buf.tobytes()


def test_the_header_gives_the_size_without_decoding() -> None:
    assert jpeg_size(_jpeg(48, 64)) == (64, 48)
    assert jpeg_size(_claiming(_jpeg(48, 64), 16000, 16000)) == (16000, 16000)


@pytest.mark.parametrize(
    ("data", "reason"),
    [
        pytest.param(_claiming(_jpeg(48, 64), 16000, 16000), "16000x16000 pixels", id="huge"),
        pytest.param(_claiming(_jpeg(48, 64), 1081, 1921), "1921x1081 pixels", id="over-1080p"),
        pytest.param(_png(), "not a JPEG", id="png"),
        pytest.param(b"hello", "not a JPEG", id="not-an-image"),
        pytest.param(b"\xff\xd8\xff\xe0garbage", "header cannot be read", id="broken-header"),
    ],
)
def test_frames_that_are_not_small_jpegs_are_refused_with_a_reason(
    data: bytes, reason: str
) -> None:
    camera = BrowserCamera()
    with pytest.raises(FrameRefused, match=reason):
        camera.push_jpeg(data)
    assert camera.wait_frame(0.01) is None and camera.refused == 1


def test_too_many_bytes_are_refused_before_anything_is_read() -> None:
    camera = BrowserCamera(max_bytes=1000)
    with pytest.raises(FrameRefused, match="KiB limit"):
        camera.push_jpeg(_jpeg(480, 640) + b"\0" * 1000)


def test_a_1080p_frame_is_kept_and_decoded_by_the_reader() -> None:
    camera = BrowserCamera()
    camera.push_jpeg(_jpeg(1080, 1920))
    assert camera.latest() is None, "push_jpeg must not decode"
    frame = camera.wait_frame(1.0)
    assert frame is not None and frame.image.shape == (1080, 1920, 3)
    assert camera.latest() is frame and camera.connected


def test_a_newer_frame_replaces_the_one_waiting_instead_of_queuing() -> None:
    camera = BrowserCamera()
    camera.push_jpeg(_jpeg(48, 64))
    camera.push_jpeg(_jpeg(96, 128))
    frame = camera.wait_frame(1.0)
    assert frame is not None and frame.image.shape == (96, 128, 3)
    assert camera.dropped == 1 and camera.wait_frame(0.01) is None


def test_a_frame_whose_pixels_are_corrupt_is_skipped_by_the_reader() -> None:
    camera = BrowserCamera()
    good = _jpeg(48, 64)
    sos = good.index(b"\xff\xda")
    # The headers up to the start of scan survive, the compressed pixels do not.
    camera.push_jpeg(good[: sos + 2 + int.from_bytes(good[sos + 2 : sos + 4], "big")])
    assert camera.wait_frame(0.5) is None
    camera.push_jpeg(good)
    assert camera.wait_frame(0.5) is not None


class _Estimator:
    """Outside the project: a pose model. Records the frames it gets and on which thread."""

    def __init__(self) -> None:
        self.shapes: list[tuple[int, ...]] = []
        self.threads: set[int] = set()

    def estimate(self, frame_bgr: NDArray[np.uint8]) -> list[Skeleton]:
        self.shapes.append(frame_bgr.shape)
        self.threads.add(threading.get_ident())
        return []


def test_a_bomb_frame_does_not_stall_the_event_loop_and_good_frames_reach_the_pipeline() -> None:
    estimator = _Estimator()
    bomb = _claiming(_jpeg(48, 64), 16000, 16000)
    good = _jpeg(480, 640)

    async def main() -> tuple[float, list[str], int]:
        loop = asyncio.get_running_loop()
        camera = BrowserCamera()
        pipeline = PosePipeline(
            camera, estimator, Recogniser(load_classifier("mains-en-lair")), print, loop
        )
        gaps: list[float] = []
        stop = asyncio.Event()

        async def tick() -> None:
            last = time.monotonic()
            while not stop.is_set():
                await asyncio.sleep(0.01)
                now = time.monotonic()
                gaps.append(now - last)
                last = now

        ticker = asyncio.create_task(tick())
        reasons: list[str] = []
        pipeline.start()
        try:
            for _ in range(10):
                for data in (bomb, good):
                    try:
                        pipeline.push_jpeg(data)
                    except FrameRefused as exc:
                        reasons.append(str(exc))
                    await asyncio.sleep(0.05)
            for _ in range(40):
                if estimator.shapes:
                    break
                await asyncio.sleep(0.05)
        finally:
            stop.set()
            await ticker
            pipeline.stop()
        return max(gaps), reasons, threading.get_ident()

    worst_gap, reasons, loop_thread = asyncio.run(main())
    assert len(reasons) == 10 and all("16000x16000" in r for r in reasons)
    assert estimator.shapes and set(estimator.shapes) == {(480, 640, 3)}
    assert loop_thread not in estimator.threads
    # Decoding the bomb on the loop takes seconds; a refusal takes well under a millisecond.
    assert worst_gap < 1.0
