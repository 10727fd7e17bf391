"""Two people in view: a session judges only its child, and never switches silently."""

from __future__ import annotations

import asyncio
import csv
import functools
import threading
import time
from collections.abc import Callable
from pathlib import Path

import cv2
import numpy as np
import pytest
from numpy.typing import NDArray

from server.commands.pose import fitted
from server.paths import SHARED_DATA_DIR
from server.vision.cameras.base import SkeletonSource
from server.vision.cameras.browser.source import BrowserCamera
from server.vision.child.lock import ChildLock
from server.vision.estimation.estimators import load_estimator
from server.vision.observation import Person, PoseObservation
from server.vision.openpose_json import read_openpose
from server.vision.pipeline import PosePipeline
from server.vision.recognition.classifier import load_classifier
from server.vision.recognition.recogniser import Recogniser
from server.vision.skeleton import Skeleton
from tests.conftest import black_jpeg
from tests.snapshots import snapshot

CLIP = SHARED_DATA_DIR / "videos" / "mmaction2_demo_skeleton.mp4"
needs_clip = pytest.mark.skipif(not CLIP.is_file(), reason=f"{CLIP} absent")


def standing(x: float, size: float = 200.0) -> Skeleton:
    """A person standing with their left edge at x, ``size`` pixels tall."""
    kp = np.zeros((18, 3), np.float32)
    kp[:, 0] = x + np.linspace(0.0, size / 2, 18)
    kp[:, 1] = 50.0 + np.linspace(0.0, size, 18)
    kp[:, 2] = 0.9
    return Skeleton(kp)


def person(pid: int, x: float, size: float = 200.0) -> Person:
    return Person.of(pid, standing(x, size))


def test_the_largest_person_is_taken_and_the_child_is_never_switched_silently() -> None:
    lock = ChildLock()
    child, notices = lock.choose([person(1, 400.0, 150.0), person(2, 0.0, 300.0)])
    assert child is not None and child.id == 2, "the nearest (largest) one is in front"
    assert [n.kind for n in notices] == ["child_chosen"]
    # The child walks out; the adult stays beside: the child is not in view.
    child, notices = lock.choose([person(1, 400.0, 150.0)])
    assert child is None and lock.state == "lost" and lock.child_id == 2
    assert [n.kind for n in notices] == ["child_lost"]
    for _ in range(30):
        child, notices = lock.choose([person(1, 400.0, 150.0)])
        assert child is None and notices == []
    # Someone new far from where the child left is not taken either.
    child, _ = lock.choose([person(1, 400.0, 150.0), person(3, 900.0)])
    assert child is None


def test_the_only_newcomer_where_the_child_left_is_taken_back_with_an_alert() -> None:
    lock = ChildLock()
    lock.choose([person(1, 400.0, 150.0), person(2, 0.0, 300.0)])
    lock.choose([person(1, 400.0, 150.0)])
    child, notices = lock.choose([person(1, 400.0, 150.0), person(5, 40.0, 300.0)])
    assert child is not None and child.id == 5 and lock.state == "locked"
    assert [n.kind for n in notices] == ["child_reacquired"]
    assert "person 5" in notices[0].text.lower()


def test_two_newcomers_wait_for_the_therapist_who_can_pick_anyone_in_view() -> None:
    lock = ChildLock()
    lock.choose([person(2, 0.0, 300.0)])
    lock.choose([])
    child, _ = lock.choose([person(3, 0.0, 300.0), person(4, 60.0, 300.0)])
    assert child is None, "two people back at once: no guess"
    with pytest.raises(KeyError):
        lock.pick(9)
    lock.pick(4)
    child, notices = lock.choose([person(3, 0.0, 300.0), person(4, 60.0, 300.0)])
    assert child is not None and child.id == 4
    assert [n.kind for n in notices] == ["child_picked"]


def test_a_pick_says_whether_it_took_effect_on_the_next_frame() -> None:
    lock = ChildLock()
    both = [person(3, 0.0, 300.0), person(4, 60.0, 300.0)]
    lock.choose(both)
    gone = lock.pick(4)
    assert not gone.done(), "answered by the frame that applies it"
    child, notices = lock.choose([person(3, 0.0, 300.0)])  # 4 left before that frame
    assert gone.result(0) is False
    assert "child_pick_failed" in [n.kind for n in notices]
    assert child is None or child.id != 4
    replaced = lock.pick(3)
    taken = lock.pick(3)  # pressed twice: the newer pick answers, the older says no
    assert replaced.result(0) is False
    child, _ = lock.choose(both)
    assert taken.result(0) is True and child is not None and child.id == 3


def test_a_new_session_takes_the_one_in_front_unless_the_therapist_picked() -> None:
    lock = ChildLock()
    people = [person(1, 400.0, 150.0), person(2, 0.0, 300.0)]
    lock.choose(people)
    lock.pick(1)
    lock.choose(people)
    lock.follow_state(snapshot(**{"session_id": "s1", "status": "running"}))
    child, _ = lock.choose(people)
    assert child is not None and child.id == 1, "the therapist's pick holds"
    lock2 = ChildLock()
    lock2.choose([person(1, 400.0, 300.0)])  # before the session, only the adult
    lock2.follow_state(snapshot(**{"session_id": "s2", "status": "running"}))
    child, notices = lock2.choose([person(1, 400.0, 150.0), person(2, 0.0, 300.0)])
    assert child is not None and child.id == 2 and notices[0].kind == "child_chosen"


def test_a_new_session_that_takes_the_same_child_again_says_nothing_new() -> None:
    """The dashboard heard "taken as the child" once; each Start after it is not news."""
    lock = ChildLock()
    people = [person(1, 400.0, 150.0), person(2, 0.0, 300.0)]
    _, notices = lock.choose(people)
    assert [n.kind for n in notices] == ["child_chosen"]
    for session in ("s1", "s2"):
        lock.follow_state(snapshot(**{"session_id": session, "status": "running"}))
        child, notices = lock.choose(people)
        assert child is not None and child.id == 2 and notices == [], session
    # Someone else in front at the next Start: that is news.
    lock.follow_state(snapshot(**{"session_id": "s3", "status": "running"}))
    child, notices = lock.choose([person(1, 400.0, 150.0), person(7, 0.0, 320.0)])
    assert child is not None and child.id == 7
    assert [n.kind for n in notices] == ["child_chosen"]


def _clip_frames() -> list[NDArray[np.uint8]]:
    """The clip's frames at the robot camera's size, their shape kept (1920x1080 -> 640x360:
    squeezed to 4:3 the two men are a quarter thinner and merge in the hug)."""
    cap = cv2.VideoCapture(str(CLIP))
    frames = []
    while True:
        ok, frame = cap.read()
        if not ok:
            break
        size = fitted(frame.shape[1], frame.shape[0], (640, 480))
        frames.append(np.asarray(cv2.resize(frame, size), np.uint8))
    cap.release()
    return frames


@needs_clip
def test_on_a_real_two_person_clip_the_child_keeps_their_id_and_is_the_only_one_judged() -> None:
    estimator = load_estimator()
    lock = ChildLock()
    frames = _clip_frames()
    assert len(frames) > 60
    two = 0
    child_ids = set()
    unseen = 0
    for i, frame in enumerate(frames):
        people = estimator.track(frame, i / 30.0)
        child, _ = lock.choose(people)
        if child is None:  # the hug hides one of them for a frame or two: never the other
            unseen += 1
            continue
        child_ids.add(child.id)
        others = [p for p in people if p.id != child.id]
        two += bool(others)
        for other in others:
            assert other.skeleton is not child.skeleton
    assert len(child_ids) == 1, "the child keeps one id through the clip"
    assert unseen <= 3, f"the child, in view all along, unseen on {unseen} frames"
    assert two >= 30, "the second person is followed on most frames before they hug"


@needs_clip
def test_on_the_real_clip_both_people_are_followed_through_the_hug_with_their_ids() -> None:
    """Two men walk up to each other and hug: both are in view on every frame. Both keep
    their two ids through it and are both followed on most frames of a loop of it."""
    estimator = load_estimator()
    frames = _clip_frames()
    both = 0
    ids: set[int] = set()
    for i, frame in enumerate(frames + frames):  # a loop of it: the hug ends, a new start
        people = estimator.track(frame, i / 30.0)
        both += len(people) == 2
        if i < len(frames):  # the loop's jump back to the start is a new scene
            ids |= {p.id for p in people}
    assert len(ids) == 2, f"ids given through the clip: {sorted(ids)}"
    # Nine in ten (issue 20): the deepest part of the hug may hide one of them briefly.
    assert both >= 0.9 * 2 * len(frames), f"both followed on {both} of {2 * len(frames)}"


@needs_clip
def test_on_the_real_clip_a_picked_child_hidden_by_the_other_is_not_replaced() -> None:
    frames = _clip_frames()
    hidden: set[int] = set()
    for picked in (1, 2):  # the therapist says this one is the child, each in turn
        estimator, lock = load_estimator(), ChildLock()
        first = estimator.track(frames[0], 0.0)
        lock.choose(first)
        assert {p.id for p in first} == {1, 2}
        lock.pick(picked)
        states = []
        for i, frame in enumerate(frames[1:], start=1):
            people = estimator.track(frame, i / 30.0)
            child, _ = lock.choose(people)
            if child is not None:
                assert child.id == picked, f"frame {i}: the other one taken for the child"
            elif people:
                states.append(lock.state)
        # Hidden in the hug: "not in view", never the adult instead.
        assert set(states) <= {"lost"}, states
        if states:
            hidden.add(picked)
    assert hidden, "the hug hides one of them on some frame: the case under test"


class TwoPeople(SkeletonSource):
    """Outside the project: a skeleton source; the child leaves after ``leave_after`` frames."""

    def __init__(self, leave_after: int) -> None:
        self.n = 0
        self.leave_after = leave_after
        self._stop = threading.Event()

    @property
    def connected(self) -> bool:
        return True

    def start(self) -> None:
        self._stop.clear()

    def stop(self) -> None:
        self._stop.set()

    def wait_skeletons(self, timeout: float) -> tuple[float, list[Skeleton]] | None:
        self._stop.wait(min(timeout, 0.005))
        self.n += 1
        adult = standing(400.0, 150.0)
        if self.n <= self.leave_after:
            return time.monotonic(), [standing(0.0, 300.0), adult]
        return time.monotonic(), [adult]


def test_the_pipeline_gives_the_game_only_the_child_and_tells_the_dashboard() -> None:
    got: list[PoseObservation] = []
    alerts: list[tuple[str, str]] = []

    async def main() -> None:
        loop = asyncio.get_running_loop()
        pipeline = PosePipeline(
            TwoPeople(leave_after=5),
            None,
            Recogniser(load_classifier("mains-en-lair")),
            got.append,
            loop,
            on_alert=lambda kind, msg, values: alerts.append((kind, msg.format(**values))),
        )
        pipeline.start()
        try:
            for _ in range(300):
                if len(got) >= 12:
                    break
                await asyncio.sleep(0.01)
        finally:
            pipeline.stop()

    asyncio.run(main())
    assert len(got) >= 12
    child_id = got[0].child_id
    assert child_id is not None
    for obs in got[:5]:
        assert obs.person_visible and obs.skeleton is not None
        (child,) = [p for p in obs.people if p.id == child_id]
        assert obs.skeleton is child.skeleton
    for obs in got[6:12]:
        assert len(obs.people) == 1, "the adult is still in view"
        assert not obs.person_visible and obs.skeleton is None and obs.scores is None
        assert obs.child_id == child_id and obs.child_state == "lost"
    payload = got[8].to_payload()
    assert payload["person_visible"] is False and payload["child_state"] == "lost"
    assert [p["child"] for p in payload["people"]] == [False]
    assert [k for k, _ in alerts] == ["child_chosen", "child_lost"]


class BrokenEstimator:
    """Outside the project: a pose model that raises on every frame while ``broken``."""

    def __init__(self) -> None:
        self.broken = False

    def estimate(self, frame_bgr: NDArray[np.uint8]) -> list[Skeleton]:
        del frame_bgr
        if self.broken:
            raise RuntimeError("model crashed")
        return [standing(0.0)]


def test_an_estimator_that_keeps_raising_marks_the_camera_lost_until_frames_work_again() -> None:
    connection: list[bool] = []
    got: list[PoseObservation] = []
    estimator = BrokenEstimator()
    jpeg = black_jpeg(64, 48)

    async def feed_until(done: Callable[[], bool]) -> None:
        for _ in range(200):
            camera.push_jpeg(jpeg)
            await asyncio.sleep(0.02)
            if done():
                return
        raise AssertionError(f"camera connection {connection}, {len(got)} observations")

    camera = BrowserCamera(stale_s=5.0)

    async def main() -> None:
        loop = asyncio.get_running_loop()
        pipeline = PosePipeline(
            camera,
            estimator,
            Recogniser(load_classifier("mains-en-lair")),
            got.append,
            loop,
            on_connection=connection.append,
        )
        pipeline.start()
        try:
            await feed_until(lambda: bool(got))
            estimator.broken = True  # frames keep coming, every one fails
            await feed_until(lambda: connection[-1:] == [False])
            seen = len(got)
            estimator.broken = False
            await feed_until(lambda: connection[-1:] == [True] and len(got) > seen)
        finally:
            pipeline.stop()

    asyncio.run(main())
    assert connection == [True, False, True], "lost while failing, back once frames work"
    assert got[-1].person_visible


DEV = SHARED_DATA_DIR / "kinect-poses-dev"
needs_dev = pytest.mark.skipif(not (DEV / "index.csv").is_file(), reason=f"{DEV} absent")


@functools.cache
def _files() -> dict[tuple[str, str], list[Path]]:
    """kinect-poses-dev's files by (subject, label), from its index."""
    found: dict[tuple[str, str], list[Path]] = {}
    with (DEV / "index.csv").open(encoding="utf-8") as handle:
        for row in csv.DictReader(handle):
            found.setdefault((row["subject"], row["label"]), []).append(DEV / row["file"])
    return found


# Where everyone's feet are on the picture: one floor, one camera.
FLOOR_Y = 440.0


def real(subject: str, pose: str, index: int, *, scale: float = 1.0) -> Skeleton:
    """A real person's skeleton (kinect-poses-dev) scaled about their feet and standing at
    x=320 on the floor at :data:`FLOOR_Y`: a scale of 0.6 is a young child at an adult's
    distance."""
    sk = read_openpose(_files()[(subject, pose)][index])[0]
    kp = sk.keypoints.copy()
    seen = kp[:, 2] > 0
    feet_y = float(kp[seen, 1].max())
    centre_x = float(kp[seen, 0].mean())
    kp[seen, 0] = 320.0 + (kp[seen, 0] - centre_x) * scale
    kp[seen, 1] = FLOOR_Y + (kp[seen, 1] - feet_y) * scale
    return Skeleton(kp)


CHILD, ADULT = "565", "1"  # two of the real people: one made child-sized, one as they are


@needs_dev
def test_an_adult_stepping_into_the_child_s_place_is_never_judged_as_the_child() -> None:
    lock = ChildLock()
    child = real(CHILD, "none", 0, scale=0.6)
    for _ in range(20):
        seen, _ = lock.choose([Person.of(2, child)])
        assert seen is not None and seen.id == 2
    for _ in range(10):  # the child steps out for a third of a second
        assert lock.choose([])[0] is None
    # An adult steps into the same place holding the pose; the tracker gives them the id.
    adult = real(ADULT, "arms_forward", 0)
    seen, notices = lock.choose([Person.of(2, adult)])
    assert seen is None, "the adult's pose is never the child's"
    assert lock.state == "lost"
    assert [n.kind for n in notices] == ["child_unconfirmed"]
    for _ in range(30):
        seen, notices = lock.choose([Person.of(2, adult)])
        assert seen is None and notices == []  # asked once, nobody judged meanwhile
    # A newcomer's id, the same: an adult where the child was is not taken back.
    seen, notices = lock.choose([Person.of(7, adult)])
    assert seen is None and [n.kind for n in notices] == ["child_unconfirmed"]
    # The child walks back in under a new number: their body matches, they are taken back.
    seen, notices = lock.choose([Person.of(8, real(CHILD, "hands_up", 0, scale=0.6))])
    assert seen is not None and seen.id == 8
    assert [n.kind for n in notices] == ["child_reacquired"]


@needs_dev
def test_the_child_given_their_id_back_after_a_gap_is_still_the_child() -> None:
    lock = ChildLock()
    for i in range(20):
        lock.choose([Person.of(2, real(CHILD, "none", i % 3, scale=0.6))])
    for _ in range(10):
        lock.choose([])
    seen, notices = lock.choose([Person.of(2, real(CHILD, "hands_up", 1, scale=0.6))])
    assert seen is not None and seen.id == 2 and lock.state == "locked"
    assert notices == []


@needs_dev
def test_the_therapist_confirms_who_the_child_is_when_asked() -> None:
    lock = ChildLock()
    for _ in range(10):
        lock.choose([Person.of(2, real(CHILD, "none", 0, scale=0.6))])
    lock.choose([])
    lock.choose([])
    lock.choose([])
    lock.choose([])
    other = real(CHILD, "none", 1, scale=0.6 * 1.6)  # the child seen much nearer: too big to tell
    assert lock.choose([Person.of(2, other)])[0] is None
    lock.pick(2)  # "yes, that is Alex"
    seen, notices = lock.choose([Person.of(2, other)])
    assert seen is not None and [n.kind for n in notices] == ["child_picked"]


def test_a_pick_of_someone_who_left_is_said_to_have_failed() -> None:
    lock = ChildLock()
    lock.choose([person(1, 400.0, 150.0), person(2, 0.0, 300.0)])
    lock.pick(1)
    seen, notices = lock.choose([person(2, 0.0, 300.0)])  # person 1 left meanwhile
    assert seen is not None and seen.id == 2
    assert [n.kind for n in notices] == ["child_pick_failed"]


def test_the_default_child_is_the_one_in_front_of_the_robot_not_the_biggest() -> None:
    adult_aside, child_in_front = person(1, 20.0, 300.0), person(2, 300.0, 180.0)
    seen, _ = ChildLock().choose([adult_aside, child_in_front], image_width=640.0)
    assert seen is not None and seen.id == 2
    far_behind = person(3, 300.0, 60.0)  # someone in the background, in the middle
    seen, _ = ChildLock().choose([adult_aside, far_behind], image_width=640.0)
    assert seen is not None and seen.id == 1


@needs_dev
def test_an_adult_stepping_in_on_the_very_frame_the_child_leaves_does_not_inherit_the_lock() -> (
    None
):
    """No frame missing: the tracker keeps the child's id on the adult who took their place.
    The body changed size from one frame to the next: someone else, asked about, not judged,
    and never learnt as the child's body."""
    lock = ChildLock()
    for i in range(20):
        seen, _ = lock.choose([Person.of(2, real(CHILD, "none", i % 3, scale=0.6))])
        assert seen is not None and seen.id == 2
    adult = real(ADULT, "arms_forward", 0)
    seen, notices = lock.choose([Person.of(2, adult)])
    assert seen is None and lock.state == "lost"
    assert [n.kind for n in notices] == ["child_unconfirmed"]
    for _ in range(30):
        seen, notices = lock.choose([Person.of(2, adult)])
        assert seen is None and notices == []
    # The child, back at their size, is still known by it.
    seen, _ = lock.choose([Person.of(9, real(CHILD, "hands_up", 0, scale=0.6))])
    assert seen is not None and seen.id == 9


@needs_dev
def test_a_child_walking_up_to_the_robot_keeps_the_lock() -> None:
    """Growing on the picture as they come nearer (twice as big in 2 s at 30 frames a
    second) is the same body, frame after frame."""
    lock = ChildLock()
    for i in range(61):
        scale = 0.6 * 2 ** (i / 60)
        seen, notices = lock.choose([Person.of(2, real(CHILD, "none", i % 3, scale=scale))])
        assert seen is not None and seen.id == 2, i
        assert [n.kind for n in notices] in ([], ["child_chosen"])


def test_without_the_picture_s_width_the_default_child_is_the_one_nearest_not_the_biggest() -> None:
    """Skeletons replayed or simulated carry no picture size: the one whose feet are lowest
    in the picture stands nearest the camera; an adult a step behind is bigger, not nearer."""

    def at(pid: int, x: float, size: float, feet_y: float) -> Person:
        sk = standing(x, size)
        sk.keypoints[:, 1] += feet_y - float(sk.keypoints[:, 1].max())
        return Person.of(pid, sk)

    adult_behind, child_in_front = at(1, 20.0, 300.0, 380.0), at(2, 300.0, 180.0, 460.0)
    seen, _ = ChildLock().choose([adult_behind, child_in_front])
    assert seen is not None and seen.id == 2
    side_by_side = [at(3, 20.0, 300.0, 460.0), at(4, 300.0, 180.0, 460.0)]
    seen, _ = ChildLock().choose(side_by_side)
    assert seen is not None and seen.id == 3, "as near: the one in view first"


@needs_dev
def test_a_child_who_bows_or_turns_in_a_moment_keeps_the_lock() -> None:
    """A bow shortens the torso on the picture at once, a turn narrows the shoulders: one
    part changes, not the body. The simulated child (a new posture, shoulders kept) too."""
    lock = ChildLock()
    for i in range(10):
        lock.choose([Person.of(2, real(CHILD, "none", i % 3, scale=0.6))])
    bow = real(CHILD, "none", 0, scale=0.6)
    neck, hip = bow.keypoints[1, 1], bow.keypoints[[8, 11], 1].mean()
    bow.keypoints[[8, 11], 1] = neck + (hip - neck) * 0.5  # the torso half as long
    seen, notices = lock.choose([Person.of(2, bow)])
    assert seen is not None and notices == [] and lock.state == "locked"
