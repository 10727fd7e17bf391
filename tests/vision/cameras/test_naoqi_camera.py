"""The robot's head camera: real video frames served by the fake Pepper's ALVideoDevice."""

from __future__ import annotations

import asyncio
import time
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("qi", reason="the qi package (pip install 'comptine[naoqi]') is not installed")
# Each test talks to a fake Pepper in a process of its own (`make test-quick` leaves them out).
pytestmark = pytest.mark.qi_process

from server.config import Settings  # noqa: E402
from server.devices.pepper.head_camera import (  # noqa: E402
    DEFAULT_FORMAT,
    K_BGR,
    K_RGB,
    K_YUV422,
    HeadCameraFormat,
)
from server.devices.pepper.net import NaoqiTarget  # noqa: E402
from server.paths import SHARED_DATA_DIR  # noqa: E402
from server.vision.cameras.base import CameraWiring  # noqa: E402
from server.vision.cameras.naoqi.config import NaoqiCameraConfig  # noqa: E402
from server.vision.cameras.naoqi.source import NaoqiCamera, image_from_remote  # noqa: E402
from server.vision.cameras.registry import open_camera, parse_camera_spec  # noqa: E402
from server.vision.estimation.estimators import load_estimator  # noqa: E402
from server.vision.observation import PoseObservation  # noqa: E402
from server.vision.pipeline import open_pipeline  # noqa: E402
from server.vision.recognition.classifier import load_classifier  # noqa: E402
from server.vision.recognition.recogniser import Recogniser  # noqa: E402
from tests.robot.fakenaoqi import FakeNaoqi, running_fake  # noqa: E402

VIDEOS = sorted((SHARED_DATA_DIR / "videos").glob("*.mp4"))


@pytest.fixture
def video() -> Path:
    if not VIDEOS:
        pytest.skip(f"no recordings in {SHARED_DATA_DIR / 'videos'}")
    return VIDEOS[0]


@pytest.fixture
def fake(video: Path) -> Iterator[FakeNaoqi]:
    with running_fake(video=video) as robot:
        yield robot


def test_a_bgr_image_is_a_view_of_the_buffer_and_rgb_is_swapped() -> None:
    pixels = bytearray(np.arange(4 * 2 * 3, dtype=np.uint8).tobytes())
    bgr = image_from_remote([4, 2, 3, K_BGR, 0, 0, pixels])
    assert bgr.shape == (2, 4, 3) and np.shares_memory(bgr, np.frombuffer(pixels, np.uint8))
    rgb = image_from_remote([4, 2, 3, K_RGB, 0, 0, pixels])
    assert rgb[0, 0].tolist() == [2, 1, 0]
    with pytest.raises(ValueError, match="not 4x4x3"):
        image_from_remote([4, 4, 3, K_BGR, 0, 0, pixels])


def test_a_yuv422_image_becomes_bgr() -> None:
    # Y0 U Y1 V for each pair of pixels: a grey pair, then a saturated red one.
    pairs = [[128, 128, 128, 128], [76, 85, 76, 255]]
    pixels = bytearray(np.array(pairs, np.uint8).tobytes())
    image = image_from_remote([4, 1, 2, K_YUV422, 0, 0, pixels])
    assert image.shape == (1, 4, 3)
    assert np.abs(image[0, 0].astype(int) - 128).max() <= 2
    blue, green, red = (int(v) for v in image[0, 2])
    assert red > 200 and green < 40 and blue < 40


def test_the_default_format_fits_a_clinic_wifi_and_can_be_changed(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    assert HeadCameraFormat(resolution="qvga", color_space="yuv422", fps=15.0) == DEFAULT_FORMAT
    assert Settings().naoqi_camera == DEFAULT_FORMAT
    assert DEFAULT_FORMAT.frame_bytes == 320 * 240 * 2
    assert 18 < DEFAULT_FORMAT.mbit_per_s < 19  # VGA BGR at 15 fps: 110 Mbit/s
    assert round(HeadCameraFormat(resolution="vga", color_space="bgr", fps=15.0).mbit_per_s) == 111
    monkeypatch.setenv("COMPTINE_NAOQI_CAMERA__RESOLUTION", "vga")
    monkeypatch.setenv("COMPTINE_NAOQI_CAMERA__FPS", "10")
    assert Settings().naoqi_camera == HeadCameraFormat(
        resolution="vga", color_space="yuv422", fps=10.0
    )


def test_the_camera_is_of_the_robot_it_is_handed() -> None:
    driven = NaoqiTarget("tcps://10.0.0.7:9503", "nao", "secret")
    camera = open_camera(parse_camera_spec("naoqi"), CameraWiring(robot_target=driven))
    assert isinstance(camera, NaoqiCamera) and camera.target is driven
    # The same robot named by URL keeps its login; another URL is another robot.
    same = open_camera(
        NaoqiCameraConfig(url="tcps://10.0.0.7:9503"), CameraWiring(robot_target=driven)
    )
    assert isinstance(same, NaoqiCamera) and same.target is driven
    other = open_camera(NaoqiCameraConfig(url="10.0.0.8"), CameraWiring(robot_target=driven))
    assert isinstance(other, NaoqiCamera) and other.target == NaoqiTarget("tcp://10.0.0.8:9559")
    with pytest.raises(ValueError, match="needs the NAOqi robot"):
        open_camera(parse_camera_spec("naoqi"))  # no robot handed over, nothing looked up


@pytest.mark.shared_data
def test_the_head_camera_gives_real_qvga_frames_and_unsubscribes(fake: FakeNaoqi) -> None:
    camera = NaoqiCamera(NaoqiTarget(fake.url))
    camera.start()
    try:
        first = camera.wait_frame(10.0)
        assert first is not None and camera.connected
        assert first.image.shape == (240, 320, 3) and first.image.dtype == np.uint8
        assert first.image.std() > 5  # a real picture, not a blank
        started, frames = time.monotonic(), 0
        while time.monotonic() - started < 2.0:
            if camera.wait_frame(1.0) is not None:
                frames += 1
        assert frames >= 10  # 15 fps asked; generous for a loaded machine
    finally:
        camera.stop()
    # Top camera, kQVGA, kYUV422ColorSpace, 15 fps.
    assert fake.calls("ALVideoDevice.subscribeCamera")[0]["args"] == ["comptine", 0, 1, 9, 15]
    handle = fake.calls("ALVideoDevice.subscribeCamera")  # subscribed once
    assert len(handle) == 1
    assert fake.wait_call("ALVideoDevice.unsubscribe")[0]["args"] == ["comptine_0"]


@pytest.mark.shared_data
def test_vga_bgr_can_still_be_asked_for(fake: FakeNaoqi) -> None:
    camera = NaoqiCamera(
        NaoqiTarget(fake.url),
        image_format=HeadCameraFormat(resolution="vga", color_space="bgr", fps=10),
    )
    camera.start()
    try:
        first = camera.wait_frame(10.0)
        assert first is not None and first.image.shape == (480, 640, 3)
    finally:
        camera.stop()
    assert fake.calls("ALVideoDevice.subscribeCamera")[0]["args"] == ["comptine", 0, 2, K_BGR, 10]


@pytest.mark.shared_data
def test_a_lost_robot_camera_comes_back(fake: FakeNaoqi) -> None:
    camera = NaoqiCamera(NaoqiTarget(fake.url), reconnect_max_s=0.5)
    camera.start()
    try:
        assert camera.wait_frame(10.0) is not None
        fake.kill()
        end = time.monotonic() + 5.0
        while camera.connected and time.monotonic() < end:
            time.sleep(0.02)
        assert not camera.connected
        camera.wait_frame(0.0)  # a frame from before the kill, not yet taken: not the proof
        fake.restart()
        assert camera.wait_frame(15.0) is not None
        assert camera.connected
    finally:
        camera.stop()


@pytest.mark.shared_data
def test_robot_camera_frames_reach_the_pose_pipeline(fake: FakeNaoqi) -> None:
    async def main() -> list[PoseObservation]:
        seen: list[PoseObservation] = []
        enough = asyncio.Event()

        def observe(obs: PoseObservation) -> None:
            seen.append(obs)
            if len(seen) >= 5:
                enough.set()

        pipeline = open_pipeline(
            parse_camera_spec("naoqi"),
            recogniser=Recogniser(load_classifier("mains-en-lair")),
            on_observation=observe,
            loop=asyncio.get_running_loop(),
            load_estimator=load_estimator,
            fps=10.0,
            robot_target=NaoqiTarget(fake.url),  # as the services hand the driven robot's
        )
        pipeline.start()
        try:
            await asyncio.wait_for(enough.wait(), 30.0)
        finally:
            await asyncio.to_thread(pipeline.stop)
        return seen

    seen = asyncio.run(main())
    assert len(seen) >= 5
    assert any(obs.person_visible for obs in seen)
