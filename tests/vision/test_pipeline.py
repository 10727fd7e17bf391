"""The pose pipeline: a source on its own thread, observations handed to the asyncio loop."""

from __future__ import annotations

import asyncio
import threading
from pathlib import Path

import numpy as np
import pytest
from numpy.typing import NDArray

from server.vision.cameras.browser.source import BrowserCamera
from server.vision.cameras.registry import parse_camera_spec
from server.vision.cameras.replay.source import ReplaySource
from server.vision.cameras.sim_child.source import SimChild, SimChildConfig, SimChildSource
from server.vision.observation import PoseObservation
from server.vision.openpose_json import write_openpose
from server.vision.pipeline import PosePipeline, open_pipeline
from server.vision.recognition.classifier import load_classifier
from server.vision.recognition.recogniser import Recogniser
from server.vision.skeleton import Skeleton
from tests.conftest import black_jpeg
from tests.snapshots import snapshot


def recogniser() -> Recogniser:
    return Recogniser(load_classifier("mains-en-lair"))


async def collect(pipeline: PosePipeline, got: list[PoseObservation], n: int) -> None:
    pipeline.start()
    try:
        for _ in range(300):
            if len(got) >= n:
                return
            await asyncio.sleep(0.01)
        raise AssertionError(f"only {len(got)} observations")
    finally:
        pipeline.stop()


def test_replayed_skeletons_reach_the_loop_as_observations(tmp_path: Path) -> None:
    child = SimChild(SimChildConfig(p_correct=1.0, p_wrong=0.0, p_leave=0.0, delay_s=(0, 0)))
    child.set_target("hands_up", now=0.0)
    for i in range(4):
        sk = child.skeleton_at(1.0 + i)
        assert sk is not None
        write_openpose(tmp_path / f"f{i}.json", [sk])
    (tmp_path / "f9_empty.json").write_text('{"people": []}', encoding="utf-8")
    got: list[PoseObservation] = []
    threads: set[str] = set()

    def on_obs(obs: PoseObservation) -> None:
        threads.add(threading.current_thread().name)
        got.append(obs)

    async def main() -> None:
        loop = asyncio.get_running_loop()
        pipeline = PosePipeline(ReplaySource(tmp_path, fps=60.0), None, recogniser(), on_obs, loop)
        await collect(pipeline, got, 5)

    asyncio.run(main())
    assert threads == {"MainThread"}, "observations arrive on the loop's thread"
    assert [o.person_visible for o in got[:5]] == [True, True, True, True, False]
    assert got[0].scores is not None and got[0].scores.label == "hands_up"
    assert got[4].scores is None and got[4].skeleton is None


def test_the_simulated_child_feeds_the_pipeline() -> None:
    got: list[PoseObservation] = []

    async def main() -> None:
        loop = asyncio.get_running_loop()
        source = SimChildSource(SimChild(), fps=60.0)
        pipeline = PosePipeline(source, None, recogniser(), got.append, loop)
        pipeline.follow_state(
            snapshot(**{"phase": "respond", "status": "running", "line": {"pose_id": "x"}})
        )
        assert source.child.target == "x"
        await collect(pipeline, got, 10)
        assert pipeline.connected

    asyncio.run(main())
    assert all(o.skeleton is not None for o in got[:3])


class FakeEstimator:
    """Outside the project: a pose estimator model. Gives one fixed skeleton per frame."""

    def __init__(self) -> None:
        self.frames: list[tuple[int, ...]] = []

    def estimate(self, frame_bgr: NDArray[np.uint8]) -> list[Skeleton]:
        self.frames.append(frame_bgr.shape)
        kp = np.zeros((18, 3), np.float32)
        kp[:, 0], kp[:, 1], kp[:, 2] = np.arange(18) * 5.0, 100.0, 0.9
        return [Skeleton(kp)]


def test_a_lost_camera_is_reported_and_previews_follow_the_privacy_setting() -> None:
    connection: list[bool] = []
    got: list[PoseObservation] = []
    estimator = FakeEstimator()
    jpeg = black_jpeg(64, 48)

    async def run(allow_preview: bool) -> bytes | None:
        loop = asyncio.get_running_loop()
        camera = BrowserCamera(stale_s=0.3)
        pipeline = PosePipeline(
            camera,
            estimator,
            recogniser(),
            got.append,
            loop,
            on_connection=connection.append,
            allow_preview=allow_preview,
        )
        pipeline.start()
        try:
            for _ in range(5):
                camera.push_jpeg(jpeg)
                await asyncio.sleep(0.05)
            preview = pipeline.latest_preview_jpeg()
            for _ in range(80):  # the pipeline notices within LOST_AFTER_S
                if connection[-1:] == [False]:
                    break
                await asyncio.sleep(0.05)
            return preview
        finally:
            pipeline.stop()

    assert asyncio.run(run(allow_preview=False)) is None
    assert connection == [True, False]
    assert estimator.frames[0] == (48, 64, 3) and got
    preview = asyncio.run(run(allow_preview=True))
    assert preview is not None and preview[:2] == b"\xff\xd8"


def test_a_camera_frame_source_needs_an_estimator() -> None:
    async def main() -> None:
        with pytest.raises(ValueError, match="needs a pose estimator"):
            PosePipeline(BrowserCamera(), None, recogniser(), print, asyncio.get_running_loop())

    asyncio.run(main())


def test_open_pipeline_builds_from_a_spec_and_loads_an_estimator_only_for_images() -> None:
    loaded: list[int] = []

    def load() -> FakeEstimator:
        loaded.append(1)
        return FakeEstimator()

    async def main() -> None:
        loop = asyncio.get_running_loop()
        sim = open_pipeline(
            parse_camera_spec("sim-child"),
            recogniser=recogniser(),
            on_observation=print,
            loop=loop,
            load_estimator=load,
        )
        assert isinstance(sim.source, SimChildSource) and loaded == []
        with pytest.raises(ValueError, match="not the browser's"):
            sim.push_jpeg(b"")
        browser = open_pipeline(
            parse_camera_spec("browser"),
            recogniser=recogniser(),
            on_observation=print,
            loop=loop,
            load_estimator=load,
        )
        assert loaded == [1]
        with pytest.raises(ValueError, match="not a JPEG"):
            browser.push_jpeg(b"nope")
        with pytest.raises(ValueError, match="pose estimator is needed"):
            open_pipeline(
                parse_camera_spec("browser"),
                recogniser=recogniser(),
                on_observation=print,
                loop=loop,
            )

    asyncio.run(main())
