"""One rig per camera kind: the source opened from its config the way the server opens it,
aimed at a fake of what is outside the project at its real boundary (a video file; an MJPEG
stream over HTTP on loopback; JPEGs pushed as the web layer pushes them; OpenPose JSON
files; the fake Pepper's ALVideoDevice over qi), and fed for as long as the test runs.

A new kind adds its rig here (docs/backends.md); the contract suite
(tests/vision/cameras/test_sources.py) runs every rig and fails, naming the kind, when a
registered kind has none.
"""

from __future__ import annotations

import glob
import threading
import time
from collections.abc import Callable, Iterator
from contextlib import AbstractContextManager, contextmanager
from dataclasses import dataclass, field
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path
from tempfile import TemporaryDirectory

import cv2
import numpy as np

from server.vision.cameras.base import CameraWiring, SourceConfig
from server.vision.cameras.browser.config import BrowserCameraConfig
from server.vision.cameras.opencv.config import StreamConfig, VideoFileConfig, WebcamConfig
from server.vision.cameras.replay.config import ReplayConfig
from server.vision.cameras.sim_child.config import SimChildCameraConfig
from server.vision.openpose_json import write_openpose
from server.vision.skeleton import Skeleton


@dataclass
class Rig:
    """A camera kind under test.

    Attributes:
        config: the kind's config, as the settings would hold it.
        wiring: what the server would hand the source.
        feed: called with the opened source once it has started (a push source's frames
            come from outside it: the rig pushes them), until the event is set.
        skip: why the kind cannot run here (no such device on this machine), or "".
    """

    config: SourceConfig
    wiring: CameraWiring = field(default_factory=CameraWiring)
    feed: Callable[[object, threading.Event], None] | None = None
    skip: str = ""


def _image(i: int) -> np.ndarray:
    """A 160x120 BGR test card, a different shade each frame."""
    image = np.full((120, 160, 3), (40 + 7 * i) % 256, np.uint8)
    cv2.putText(image, str(i), (20, 80), cv2.FONT_HERSHEY_SIMPLEX, 1.5, (255, 255, 255), 2)
    return image


def _jpeg(i: int) -> bytes:
    return bytes(cv2.imencode(".jpg", _image(i))[1].tobytes())


def write_video(path: Path, frames: int = 20, fps: float = 10.0) -> Path:
    """A short MJPG video of test cards."""
    writer = cv2.VideoWriter(str(path), cv2.VideoWriter.fourcc(*"MJPG"), fps, (160, 120))
    for i in range(frames):
        writer.write(_image(i))
    writer.release()
    return path


@contextmanager
def sim_child_rig() -> Iterator[Rig]:
    yield Rig(SimChildCameraConfig(seed=1), CameraWiring(fps=30.0))


@contextmanager
def webcam_rig() -> Iterator[Rig]:
    # A camera plugged into this machine, when there is one (CI machines have none).
    reason = "" if glob.glob("/dev/video*") else "no video device on this machine"
    yield Rig(WebcamConfig(index=0), skip=reason)


@contextmanager
def file_rig() -> Iterator[Rig]:
    with TemporaryDirectory() as tmp:
        yield Rig(VideoFileConfig(path=write_video(Path(tmp) / "cards.avi")))


class _Mjpeg(BaseHTTPRequestHandler):
    """An IP camera's MJPEG stream (multipart/x-mixed-replace), 20 frames a second."""

    def log_message(self, format: str, *args: object) -> None:  # noqa: A002
        del format, args

    def do_GET(self) -> None:  # noqa: N802
        self.send_response(200)
        self.send_header("Content-Type", "multipart/x-mixed-replace; boundary=frame")
        self.end_headers()
        i = 0
        try:
            while not getattr(self.server, "closing", False):
                data = _jpeg(i)
                head = f"--frame\r\nContent-Type: image/jpeg\r\nContent-Length: {len(data)}\r\n\r\n"
                self.wfile.write(head.encode() + data + b"\r\n")
                i += 1
                time.sleep(0.05)
        except (BrokenPipeError, ConnectionResetError):
            pass


@contextmanager
def url_rig() -> Iterator[Rig]:
    server = ThreadingHTTPServer(("127.0.0.1", 0), _Mjpeg)
    server.daemon_threads = True
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        url = f"http://127.0.0.1:{server.server_address[1]}/stream.mjpg"
        yield Rig(StreamConfig(url=url))
    finally:
        server.closing = True  # type: ignore[attr-defined]  # read by the handlers
        server.shutdown()
        server.server_close()


def _push_jpegs(source: object, done: threading.Event) -> None:
    i = 0
    while not done.wait(1 / 15):
        source.push_jpeg(_jpeg(i))  # type: ignore[attr-defined]  # as api/ws.py pushes them
        i += 1


@contextmanager
def browser_rig() -> Iterator[Rig]:
    yield Rig(BrowserCameraConfig(), feed=_push_jpegs)


@contextmanager
def replay_rig() -> Iterator[Rig]:
    with TemporaryDirectory() as tmp:
        for i in range(5):
            keypoints = np.zeros((18, 3), np.float32)
            keypoints[:, 0], keypoints[:, 1], keypoints[:, 2] = 100 + i, 200, 0.9
            write_openpose(Path(tmp) / f"frame_{i:03d}.json", [Skeleton(keypoints)])
        yield Rig(ReplayConfig(path=Path(tmp)), CameraWiring(fps=30.0))


@contextmanager
def naoqi_rig() -> Iterator[Rig]:
    """Pepper's head camera, against the fake Pepper's ALVideoDevice over qi."""
    from server.devices.pepper.net import NaoqiTarget
    from server.vision.cameras.naoqi.config import NaoqiCameraConfig
    from tests.robot.fakenaoqi import running_fake

    with (
        TemporaryDirectory() as tmp,
        running_fake(video=write_video(Path(tmp) / "head.avi")) as fake,
    ):
        # The robot the server drives, handed over as the services hand it.
        yield Rig(NaoqiCameraConfig(), CameraWiring(robot_target=NaoqiTarget(fake.url)))


RIGS: dict[str, Callable[[], AbstractContextManager[Rig]]] = {
    "sim-child": sim_child_rig,
    "webcam": webcam_rig,
    "file": file_rig,
    "url": url_rig,
    "browser": browser_rig,
    "naoqi": naoqi_rig,
    "replay": replay_rig,
}
"""Each camera kind's rig, by the kind's name."""
