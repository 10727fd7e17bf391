"""Camera specs and sources: video files, replayed skeleton files, browser frames, failures."""

from __future__ import annotations

import time
from pathlib import Path

import cv2
import numpy as np
import pytest
from pydantic import BaseModel

from server.paths import SHARED_DATA_DIR
from server.vision.cameras.base import CameraWiring
from server.vision.cameras.browser.source import BrowserCamera
from server.vision.cameras.opencv.config import VideoFileConfig
from server.vision.cameras.opencv.source import CaptureCamera
from server.vision.cameras.registry import open_camera, parse_camera_spec
from server.vision.cameras.replay.source import ReplaySource
from server.vision.cameras.sim_child.source import SimChildSource
from server.vision.openpose_json import write_openpose
from server.vision.skeleton import Skeleton

VIDEO = SHARED_DATA_DIR / "videos" / "mmpose_demo.mp4"  # 5 frames, 5 fps, 960x540


def test_specs_parse_into_sources(tmp_path: Path) -> None:
    def fields(spec: str) -> dict[str, object]:
        config = parse_camera_spec(spec)
        assert isinstance(config, BaseModel)
        return config.model_dump()

    assert fields("sim-child") == {"kind": "sim-child", "seed": None}
    assert parse_camera_spec("sim-child").gives_skeletons
    assert fields("sim-child:3")["seed"] == 3
    assert fields("webcam:2")["index"] == 2
    assert fields("webcam")["index"] == 0
    assert fields(f"file:{tmp_path}")["path"] == tmp_path
    assert fields("url:rtsp://cam.local/stream")["url"] == "rtsp://cam.local/stream"
    assert parse_camera_spec("browser").kind == "browser"
    assert parse_camera_spec(f"replay:{tmp_path}").gives_skeletons
    # A spec is the shorthand of its config: it parses back to the same one.
    for spec in ("sim-child:3", "webcam:2", f"file:{tmp_path}", "browser", "naoqi"):
        assert parse_camera_spec(parse_camera_spec(spec).spec) == parse_camera_spec(spec)


@pytest.mark.parametrize(
    ("spec", "message"),
    [
        ("webcam:front", "needs a device number"),
        ("file:", "needs a path"),
        ("file:/no/such/video.mp4", "there is no file or folder at /no/such/video.mp4"),
        ("url:camera.local", "needs a stream address"),
        ("kinect", r"unknown camera 'kinect': use sim-child\[:SEED\], webcam:N"),
        ("sim-child:shy", "sim-child takes a seed number"),
        ("browser:extra", "unknown camera"),
    ],
)
def test_bad_specs_say_what_is_wrong(spec: str, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        parse_camera_spec(spec)


def test_the_robot_camera_without_a_robot_is_explained() -> None:
    # No NAOqi robot handed over (the simulated robot plays).
    with pytest.raises(ValueError, match="needs the NAOqi robot"):
        open_camera(parse_camera_spec("naoqi"))


def test_a_seed_in_the_spec_makes_another_simulated_child() -> None:
    default, seeded = (
        open_camera(parse_camera_spec("sim-child")),
        open_camera(parse_camera_spec("sim-child:3")),
    )
    assert isinstance(default, SimChildSource) and isinstance(seeded, SimChildSource)
    assert (default.child.config.seed, seeded.child.config.seed) == (0, 3)


def test_open_camera_gives_the_right_kind_of_source() -> None:
    assert isinstance(open_camera(parse_camera_spec("sim-child")), SimChildSource)
    assert isinstance(open_camera(parse_camera_spec("browser")), BrowserCamera)
    assert isinstance(open_camera(parse_camera_spec("webcam:0")), CaptureCamera)


@pytest.mark.shared_data
def test_a_video_file_plays_at_its_rate_and_loops() -> None:
    if not VIDEO.is_file():
        pytest.skip(f"no recording at {VIDEO}")
    camera = VideoFileConfig(path=VIDEO).open(CameraWiring())
    camera.start()
    try:
        first = camera.wait_frame(5.0)
        assert first is not None and first.image.shape == (540, 960, 3)
        assert camera.connected
        again = camera.wait_frame(5.0)
        assert again is not None and again.seq > first.seq, "a fresh frame each time"
        deadline = time.monotonic() + 5.0
        while (camera.latest() is None or camera.latest().seq <= 6) and time.monotonic() < deadline:  # type: ignore[union-attr]
            time.sleep(0.05)
        latest = camera.latest()
        assert latest is not None and latest.seq > 6, "5 frames, looped"
        # Paced at the file's 5 fps, not as fast as it decodes.
        assert latest.t - first.t > (latest.seq - first.seq - 1) * 0.15
    finally:
        camera.stop()


def test_a_camera_that_cannot_open_reports_disconnected() -> None:
    attempts: list[float] = []

    def opener() -> cv2.VideoCapture:
        attempts.append(time.monotonic())
        return cv2.VideoCapture()  # never opened

    camera = CaptureCamera(opener, name="broken", reconnect_max_s=0.2)
    camera.start()
    try:
        assert camera.wait_frame(1.2) is None
        assert not camera.connected
        assert len(attempts) >= 2, "it keeps trying to reconnect"
    finally:
        camera.stop()


def test_a_camera_whose_frames_stop_is_reopened() -> None:
    opened: list[int] = []

    class Capture:
        """A capture that gives two frames then fails."""

        def __init__(self) -> None:
            self.left = 2

        def isOpened(self) -> bool:  # noqa: N802 (OpenCV's name)
            return True

        def get(self, _prop: int) -> float:
            return 0.0

        def read(self) -> tuple[bool, np.ndarray | None]:
            self.left -= 1
            time.sleep(0.01)
            return (self.left >= 0, np.zeros((4, 4, 3), np.uint8) if self.left >= 0 else None)

        def set(self, _prop: int, _value: float) -> bool:
            return True

        def release(self) -> None:
            pass

    def opener() -> Capture:
        opened.append(1)
        return Capture()

    camera = CaptureCamera(opener, name="flaky")  # type: ignore[arg-type]
    camera.start()
    try:
        deadline = time.monotonic() + 3.0
        while len(opened) < 2 and time.monotonic() < deadline:
            time.sleep(0.02)
        assert len(opened) >= 2
    finally:
        camera.stop()


def _skeleton(x: float) -> Skeleton:
    kp = np.zeros((18, 3), np.float32)
    kp[:, 0], kp[:, 1], kp[:, 2] = x, 100.0, 0.9
    return Skeleton(kp)


def test_replay_plays_openpose_frames_in_order_at_its_fps(tmp_path: Path) -> None:
    for i in range(3):
        write_openpose(tmp_path / f"frame_{i:03d}.json", [_skeleton(10.0 * (i + 1))])
    source = ReplaySource(tmp_path, fps=20.0)
    got = [source.wait_skeletons(1.0) for _ in range(4)]
    assert all(g is not None for g in got)
    xs = [round(float(g[1][0].keypoints[0, 0])) for g in got if g is not None]
    assert xs == [10, 20, 30, 10], "in order, then looped"
    times = [g[0] for g in got if g is not None]
    assert times[-1] - times[0] >= 3 * 0.05 - 0.01


def test_replay_refuses_a_folder_without_frames(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="no OpenPose JSON file"):
        ReplaySource(tmp_path)
    (tmp_path / "bad.json").write_text("{}", encoding="utf-8")
    with pytest.raises(ValueError, match="bad.json"):
        ReplaySource(tmp_path)


def test_browser_frames_are_decoded_and_go_stale() -> None:
    camera = BrowserCamera(stale_s=0.2)
    assert not camera.connected and camera.latest() is None
    ok, jpeg = cv2.imencode(".jpg", np.full((48, 64, 3), 128, np.uint8))
    assert ok
    camera.push_jpeg(jpeg.tobytes())
    frame = camera.wait_frame(0.1)
    assert frame is not None and frame.image.shape == (48, 64, 3)
    assert camera.wait_frame(0.05) is None, "no fresh frame since"
    assert camera.connected
    with pytest.raises(ValueError, match="not a JPEG"):
        camera.push_jpeg(b"hello")
    time.sleep(0.25)
    assert not camera.connected
