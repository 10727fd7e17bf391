"""What every camera source promises the pose pipeline (server/vision/cameras/base.py),
checked on each kind through its config, as the server opens it: it gives fresh frames or
skeletons once started, a frame source hands the latest one without waiting, and a stop
wakes a waiting reader at once.

A kind added to the registry runs these too once it has a rig (tests/vision/cameras/rigs.py;
docs/backends.md).
"""

from __future__ import annotations

import threading
import time
from collections.abc import Iterator

import numpy as np
import pytest

from server.vision.cameras.base import FrameSource, SkeletonSource
from server.vision.cameras.registry import CAMERA_KINDS, open_camera, parse_camera_spec
from server.vision.skeleton import Skeleton
from tests.device_params import check_every_kind_has_a_rig, device_params
from tests.vision.cameras.rigs import RIGS, Rig

FRESH_WITHIN_S = 15.0  # a loaded machine opens a stream or a qi session slowly


@pytest.fixture(params=device_params(CAMERA_KINDS))
def rig(request: pytest.FixtureRequest) -> Iterator[Rig]:
    with RIGS[request.param]() as made:
        if made.skip:
            pytest.skip(made.skip)
        yield made


@pytest.fixture
def running(rig: Rig) -> Iterator[FrameSource | SkeletonSource]:
    """The rig's source, started and fed, stopped at the end."""
    source = open_camera(rig.config, rig.wiring)
    source.start()
    done = threading.Event()
    feeder = None
    if rig.feed is not None:
        feeder = threading.Thread(target=rig.feed, args=(source, done), daemon=True)
        feeder.start()
    try:
        yield source
    finally:
        done.set()
        if feeder is not None:
            feeder.join(5.0)
        source.stop()


def next_item(source: FrameSource | SkeletonSource) -> tuple[float, object]:
    """The source's next (time, frame or skeletons), waiting for it."""
    end = time.monotonic() + FRESH_WITHIN_S
    while time.monotonic() < end:
        if isinstance(source, FrameSource):
            frame = source.wait_frame(0.5)
            if frame is not None:
                return frame.t, frame
        else:
            got = source.wait_skeletons(0.5)
            if got is not None:
                return got
    raise AssertionError(
        f"no frame or skeleton from {type(source).__name__} within {FRESH_WITHIN_S} s"
    )


def test_every_camera_kind_has_a_rig() -> None:
    check_every_kind_has_a_rig("camera kind(s)", CAMERA_KINDS, RIGS, "tests/vision/cameras/rigs.py")


def test_a_kind_s_spec_is_the_shorthand_of_its_config(rig: Rig) -> None:
    assert rig.config.kind in CAMERA_KINDS
    assert parse_camera_spec(rig.config.spec) == rig.config
    source = open_camera(rig.config, rig.wiring)
    # The source is of the sort the config says: the pipeline asks an estimator for images.
    assert isinstance(source, SkeletonSource if rig.config.gives_skeletons else FrameSource)


def test_a_started_source_gives_fresh_data(running: FrameSource | SkeletonSource) -> None:
    times: list[float] = []
    for _ in range(3):
        t, item = next_item(running)
        times.append(t)
        if isinstance(running, FrameSource):
            image = item.image  # type: ignore[attr-defined]
            assert image.dtype == np.uint8 and image.ndim == 3 and image.shape[2] == 3, "BGR"
        else:
            assert all(isinstance(sk, Skeleton) for sk in item)  # type: ignore[attr-defined]
    assert times == sorted(times) and len(set(times)) == 3, "each one fresh, in order"
    assert running.connected


def test_a_frame_source_hands_its_latest_frame_without_waiting(
    running: FrameSource | SkeletonSource,
) -> None:
    if not isinstance(running, FrameSource):
        pytest.skip("a skeleton source has no frames")
    next_item(running)
    started = time.monotonic()
    for _ in range(100):
        latest = running.latest()
        assert latest is not None
    assert time.monotonic() - started < 0.5, "latest() never waits"


def test_a_stop_wakes_a_waiting_reader_at_once(rig: Rig) -> None:
    source = open_camera(rig.config, rig.wiring)
    source.start()
    done = threading.Event()
    if rig.feed is not None:
        threading.Thread(target=rig.feed, args=(source, done), daemon=True).start()
    try:
        next_item(source)
        woke = threading.Event()

        def reader() -> None:
            for _ in range(1000):  # drain what is there, then wait on an empty source
                got = (
                    source.wait_frame(30.0)
                    if isinstance(source, FrameSource)
                    else source.wait_skeletons(30.0)
                )
                if got is None:
                    break
            woke.set()

        done.set()  # nothing more is pushed
        thread = threading.Thread(target=reader, daemon=True)
        thread.start()
        time.sleep(0.3)
        stopped = time.monotonic()
        source.stop()
        assert woke.wait(10.0), "the reader still waits after the stop"
        assert time.monotonic() - stopped < 6.0
    finally:
        done.set()
        source.stop()
