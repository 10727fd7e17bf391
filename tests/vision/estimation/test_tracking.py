"""Following everyone in view: stable ids, the detector only when needed, ids never reused."""

from __future__ import annotations

import time

import numpy as np
import pytest
from numpy.typing import NDArray

from server.vision.estimation.detect_ahead import DETECT_LAG
from server.vision.estimation.tracking import MultiPersonTracker, usable_frame
from server.vision.observation import Box, box_iou
from server.vision.skeleton import Skeleton

FRAME = np.zeros((480, 640, 3), np.uint8)


def body(x: float, y: float = 100.0, size: float = 200.0) -> Skeleton:
    """A skeleton standing at (x, y): joints spread over a size x size box."""
    kp = np.zeros((18, 3), np.float32)
    rng = np.random.default_rng(int(x))
    kp[:, 0] = x + rng.uniform(0, size, 18)
    kp[:, 1] = y + rng.uniform(0, size, 18)
    kp[:, 2] = 0.9
    return Skeleton(kp)


class Scene(MultiPersonTracker[Box]):
    """Outside the project: the detector and the landmark model, over a scene of people.

    ``people`` maps a name to the box the person stands in; the detector finds the boxes of
    ``detectable`` people, the landmark model finds whoever a region mostly covers.
    """

    def __init__(self, **kwargs: int) -> None:
        super().__init__(**kwargs)  # type: ignore[arg-type]
        self.people: dict[str, Box] = {}
        self.hidden: set[str] = set()
        self.detections = 0
        self.duplicate_detections = False
        self.undetectable: set[str] = set()  # the detector misses them (a hug)
        self.slip: set[str] = set()  # their crop loses them once (drifted onto the other)

    def place(self, name: str, x: float) -> None:
        self.people[name] = (x, 100.0, x + 200.0, 300.0)

    def _detect(self, frame_bgr: NDArray[np.uint8], look: int | None) -> list[Box]:
        del frame_bgr, look
        self.detections += 1
        seen = self.hidden | self.undetectable
        boxes = [b for n, b in self.people.items() if n not in seen]
        return boxes * 2 if self.duplicate_detections else boxes

    def _follow(
        self, frame_bgr: NDArray[np.uint8], region: Box, timings: dict[str, float]
    ) -> tuple[Skeleton, Box] | None:
        del frame_bgr, timings
        for name, b in self.people.items():
            if name not in self.hidden and box_iou(region, b) > 0.3:
                if name in self.slip:
                    self.slip.discard(name)
                    return None
                return body(b[0]), b
        return None

    def _shift(self, region: Box, dx: float, dy: float) -> Box | None:
        w, h = region[2] - region[0], region[3] - region[1]
        return (region[0] + dx * w, region[1] + dy * h, region[2] + dx * w, region[3] + dy * h)

    def _region_box(self, region: Box) -> Box:
        return region


def ids(scene: Scene) -> dict[float, int]:
    """Person id by the x of their box, on the next frame."""
    return {p.box[0] // 100 * 100: p.id for p in scene.track(FRAME, 0.0)}


def test_everyone_in_view_gets_a_stable_id_and_the_detector_stays_idle() -> None:
    scene = Scene(redetect_every=30)
    scene.place("child", 0.0)
    scene.place("adult", 400.0)
    first = scene.track(FRAME)
    assert len(first) == 2 and scene.detections == 1
    for _ in range(20):
        now = scene.track(FRAME)
        assert [p.id for p in now] == [p.id for p in first]
    assert scene.detections == 1, "nobody lost and no period elapsed: no detection"


def test_the_detector_runs_periodically_and_finds_a_newcomer() -> None:
    scene = Scene(redetect_every=5)
    scene.place("child", 0.0)
    assert len(scene.track(FRAME)) == 1
    scene.place("newcomer", 400.0)
    # The look after 5 frames, its answer DETECT_LAG frames later, confirmed on the next.
    counts = [len(scene.track(FRAME)) for _ in range(6 + DETECT_LAG)]
    assert counts[-2] == 1 and counts[-1] == 2 and scene.detections == 2


class SlowScene(Scene):
    """A detector that takes longer than several frames (a busy machine)."""

    def _detect(self, frame_bgr: NDArray[np.uint8], look: int | None) -> list[Box]:
        time.sleep(0.05)
        return super()._detect(frame_bgr, look)


def test_a_slow_detector_finds_the_newcomer_on_the_same_frame_as_a_fast_one() -> None:
    counts = []
    for scene in (Scene(redetect_every=5), SlowScene(redetect_every=5)):
        scene.place("child", 0.0)
        scene.track(FRAME)
        scene.place("newcomer", 400.0)
        counts.append([len(scene.track(FRAME)) for _ in range(6 + DETECT_LAG)])
    assert counts[0] == counts[1]
    assert counts[1][-1] == 2


def test_a_person_who_leaves_loses_their_id_for_good() -> None:
    scene = Scene(redetect_every=5, keep_lost_frames=2)
    scene.place("child", 0.0)
    scene.place("adult", 400.0)
    before = ids(scene)
    del scene.people["child"]
    for _ in range(4):
        scene.track(FRAME)
    scene.place("stranger", 0.0)  # someone else where the child stood, after the grace period
    for _ in range(6):
        after = ids(scene)
    assert after[400.0] == before[400.0], "the adult keeps their id"
    assert after[0.0] not in before.values(), "a lost id is never handed to someone else"


def test_a_one_frame_dropout_keeps_the_id() -> None:
    scene = Scene(redetect_every=30)
    scene.place("child", 0.0)
    scene.place("adult", 400.0)
    before = ids(scene)
    scene.hidden = {"child"}
    assert list(ids(scene).values()) == [before[400.0]]
    scene.hidden = set()
    for _ in range(5 + DETECT_LAG):  # looked for again within a few frames
        after = ids(scene)
    assert after == before


def test_the_same_person_detected_twice_is_followed_once_and_people_are_bounded() -> None:
    scene = Scene(max_people=2)
    scene.duplicate_detections = True
    scene.place("a", 0.0)
    assert len(scene.track(FRAME)) == 1
    scene.reset()
    for i in range(4):
        scene.place(str(i), 150.0 * i)
    assert len(scene.track(FRAME)) == 2


def test_frames_are_checked() -> None:
    assert usable_frame(np.zeros((4, 4, 3), dtype=np.uint8))
    assert not usable_frame(np.zeros((0, 4, 3), dtype=np.uint8))
    with pytest.raises(ValueError, match="H x W x 3"):
        usable_frame(np.zeros((4, 4), dtype=np.uint8))


def test_when_one_hides_behind_another_the_one_in_front_keeps_their_id() -> None:
    scene = Scene(redetect_every=30)
    scene.place("adult", 400.0)  # found first: the older id
    scene.place("child", 0.0)
    before = ids(scene)
    assert before[400.0] < before[0.0]
    # The adult walks behind the child: the adult's crop now holds the child's body.
    scene.people["adult"] = scene.people["child"]
    assert ids(scene) == {0.0: before[0.0]}, "the child keeps their id; the adult is lost"


def test_in_a_hug_the_body_found_where_the_child_slipped_out_is_the_child() -> None:
    """Two people lost near one place: the one lost a moment ago is taken back before the
    one lost earlier, even where the earlier one's last region overlaps more."""
    scene = Scene(redetect_every=30, keep_lost_frames=15)
    scene.place("adult", 200.0)
    scene.place("child", 0.0)
    first = ids(scene)
    scene.hidden = {"adult"}  # the adult goes behind the child, lost for a few frames
    for _ in range(5):
        scene.track(FRAME)
    scene.place("child", 100.0)  # the child moves toward where the adult was
    scene.track(FRAME)
    scene.hidden = {"adult", "child"}  # the child slips out of their crop for a frame
    scene.track(FRAME)
    scene.hidden = {"adult"}
    scene.place("child", 160.0)  # found again, overlapping the adult's last place more
    assert ids(scene) == {100.0: first[0.0]}, "the child keeps their id"


@pytest.mark.parametrize("searching", [True, False])
def test_in_a_hug_the_one_the_detector_cannot_see_is_searched_for_and_keeps_their_id(
    searching: bool,
) -> None:
    """The detector sees one body in a hug; the one whose crop slipped is found again where
    they were, with their id (without the search: lost, then forgotten)."""
    scene = Scene(redetect_every=30, keep_lost_frames=15)
    scene.search_lost = searching
    scene.place("child", 0.0)
    scene.place("adult", 150.0)
    first = ids(scene)
    for _ in range(5):
        scene.track(FRAME)
    scene.undetectable = {"adult"}
    scene.slip = {"adult"}
    scene.track(FRAME)  # the adult's crop loses them
    after = [ids(scene) for _ in range(20)]
    if searching:
        assert all(seen == first for seen in after), after
    else:
        assert after[-1] == {0.0: first[0.0]}, "without the search the adult is gone"
