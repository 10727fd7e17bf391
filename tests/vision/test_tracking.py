"""The shared tracking step: follow the person, detect only when lost, on the same frame."""

import numpy as np
import pytest

from server.vision.skeleton import Skeleton
from server.vision.tracking import follow_or_detect, usable_frame

PERSON = Skeleton(np.ones((18, 3), dtype=np.float32))


class Scene:
    """A detector and a landmark model that find the person only in region "here"."""

    def __init__(self, detector_finds: str | None) -> None:
        self.detector_finds = detector_finds
        self.detections = 0
        self.followed: list[str] = []

    def detect(self) -> str | None:
        self.detections += 1
        return self.detector_finds

    def follow(self, region: str) -> Skeleton | None:
        self.followed.append(region)
        return PERSON if region == "here" else None


def test_a_followed_person_never_runs_the_detector() -> None:
    scene = Scene("here")
    timings = {"detector": 0.0}
    assert follow_or_detect("here", scene.detect, scene.follow, timings) is PERSON
    assert scene.detections == 0 and timings["detector"] == 0.0


def test_a_lost_person_is_detected_again_on_the_same_frame() -> None:
    scene = Scene("here")
    timings = {"detector": 0.0}
    assert follow_or_detect("gone", scene.detect, scene.follow, timings) is PERSON
    assert scene.detections == 1 and scene.followed == ["gone", "here"]


@pytest.mark.parametrize("finds", [None, "empty corner"])
def test_nobody_found_after_one_detection_gives_none(finds: str | None) -> None:
    scene = Scene(finds)
    assert follow_or_detect(None, scene.detect, scene.follow, {"detector": 0.0}) is None
    assert scene.detections == 1


def test_frames_are_checked() -> None:
    assert usable_frame(np.zeros((4, 4, 3), dtype=np.uint8))
    assert not usable_frame(np.zeros((0, 4, 3), dtype=np.uint8))
    with pytest.raises(ValueError, match="H x W x 3"):
        usable_frame(np.zeros((4, 4), dtype=np.uint8))
