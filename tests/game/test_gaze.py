"""The head in the game: at the child in the response window, at the tablet while demonstrating.

The real engine and manager with the simulated robot on its worker (tests/game/harness.py),
a real :class:`GazeDirector` following the session's states, and a camera made of recorded
skeletons: two real people of ../shared/data/kinect-poses-dev (Kinect v1 projected with
f = 525 px on a 640x480 frame, not mirrored), the child on the robot's left and, from the
second second on, a larger adult on its right. Who the child is comes from the real
:class:`ChildLock`, so the head must follow the child and never the adult.
"""

from __future__ import annotations

import asyncio
import csv
import math
import threading
import time
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest

from server.events import Publish
from server.game.head.gaze import TABLET_POSE, GazeDirector, gaze_for
from server.game.head.head_follow import CameraView, HeadFollower, face_point
from server.game.manager import SessionManager
from server.game.virtual_time import VirtualTimeLoop, run_virtual
from server.paths import SHARED_DATA_DIR
from server.robot.backends.sim.robot import SimulatedRobot
from server.robot.head import NEUTRAL_HEAD, HeadGlide, HeadPose
from server.safety.envelope import JOINT_LIMITS, MAX_JOINT_SPEED, PEAK_TO_MEAN
from server.vision.child.lock import ChildLock
from server.vision.observation import Person, PoseObservation
from server.vision.openpose_json import read_openpose
from server.vision.skeleton import Skeleton
from tests.game.harness import Harness, never
from tests.robot.faces import SIZE, face_at, seen_from
from tests.snapshots import snapshot

KINECT = SHARED_DATA_DIR / "kinect-poses-dev"
needs_kinect = pytest.mark.skipif(not KINECT.is_dir(), reason=f"{KINECT} absent")
KINECT_VIEW = CameraView(2 * math.atan(320 / 525), moves_with_head=False)
FPS = 15.0
TOL = 1e-6


def recording(subject: str, motion: str) -> list[Skeleton]:
    """One recorded person's frames, in order (index.csv: subject, motion, frame)."""
    with (KINECT / "index.csv").open() as f:
        rows = [r for r in csv.DictReader(f) if r["subject"] == subject and r["motion"] == motion]
    rows.sort(key=lambda r: int(r["frame"]))
    return [read_openpose(KINECT / r["file"])[0] for r in rows]


def moved(sk: Skeleton, dx: float, scale: float = 1.0) -> Skeleton:
    """The skeleton shifted ``dx`` pixels and scaled about its neck (nearer: larger)."""
    kp = sk.keypoints.copy()
    neck = kp[1, :2].copy()
    kp[:, :2] = neck + (kp[:, :2] - neck) * scale + np.array([dx, 0.0], np.float32)
    return Skeleton(kp)


class Track:
    """Two recorded people, looped: the child from the start, the adult from ``adult_from``."""

    def __init__(self, adult_from: float = 1.0) -> None:
        self.child = [moved(s, -170.0) for s in recording("1", "walking in place")]
        self.adult = [moved(s, 150.0, 1.3) for s in recording("2", "jogging in place")]
        self.adult_from = adult_from
        self.lock = ChildLock()

    def observation(self, i: int, t: float) -> PoseObservation:
        people = [Person.of(1, self.child[i % len(self.child)])]
        if i / FPS >= self.adult_from:
            people.append(Person.of(2, self.adult[i % len(self.adult)]))
        child, _ = self.lock.choose(people)
        sk = child.skeleton if child is not None else None
        return PoseObservation(
            t, sk is not None, sk, None, tuple(people), self.lock.child_id, "locked", SIZE
        )


class TimedActions:
    """The simulated robot's events with the real time they were published (its clock)."""

    def __init__(self, publish: Publish) -> None:
        self.publish = publish
        self.lock = threading.Lock()
        self.events: list[tuple[float, dict[str, Any]]] = []

    def __call__(self, topic: str, payload: dict[str, Any]) -> None:
        if topic == "robot":
            with self.lock:
                self.events.append((time.monotonic(), payload))
        self.publish(topic, payload)

    def looks(self) -> list[tuple[float, dict[str, Any]]]:
        with self.lock:
            return [(t, e) for t, e in self.events if e["action"] == "look"]


def run_game(
    feed: Callable[[int, float], PoseObservation],
    seconds: float,
    *,
    enabled: bool = True,
    view: CameraView = KINECT_VIEW,
    pause_after: float | None = None,
    **settings: Any,
) -> tuple[Harness, TimedActions, int]:
    """A session with a child who never imitates, its camera fed by ``feed`` at 15 fps.

    With ``pause_after``, the therapist pauses that long into the first response window
    and the camera goes on for ``seconds``. Returns the harness, the robot's timed events,
    and how many head targets there were when the pause came.
    """
    timed: list[TimedActions] = []

    def make_robot(publish: Publish) -> SimulatedRobot:
        timed.append(TimedActions(publish))
        return SimulatedRobot(timed[0], time_scale=0.0)

    async def main(loop: VirtualTimeLoop) -> tuple[Harness, int]:
        h = Harness(loop, policy=never, settings=settings, make_robot=make_robot)
        director = GazeDirector(h.worker, HeadFollower(view), enabled=enabled, now=loop.time)
        h.manager = SessionManager(
            h.library, h.worker, h.trials, h.publish, on_state=director.follow_state
        )
        at_pause = -1
        async with h:
            await h.session.start()
            if pause_after is not None:
                await h.until_phase("respond")
            for i in range(int(seconds * FPS)):
                if pause_after is not None and at_pause < 0 and i / FPS >= pause_after:
                    await h.session.pause()
                    await h.real_wait(lambda: not h.worker.busy)
                    at_pause = len(timed[0].looks())
                obs = feed(i, loop.time())
                h.manager.observe(obs)
                director.observe(obs)
                await asyncio.sleep(1 / FPS)
        return h, at_pause

    h, at_pause = run_virtual(main)
    return h, timed[0], at_pause


def check_limits_and_cap(actions: TimedActions) -> list[HeadPose]:
    """Every head target is inside the limits, and the head drawn from them (each motion
    eased from where the last one had it, a rest back to neutral) never beats the cap."""
    glide = HeadGlide.still(NEUTRAL_HEAD)
    targets: list[HeadPose] = []
    for t, event in actions.events:
        if event["action"] == "rest":
            glide = HeadGlide.still(NEUTRAL_HEAD, t)
        if event["action"] != "look":
            continue
        target = HeadPose(event["yaw"], event["pitch"])
        assert JOINT_LIMITS["HeadYaw"][0] <= target.yaw <= JOINT_LIMITS["HeadYaw"][1]
        assert JOINT_LIMITS["HeadPitch"][0] <= target.pitch <= JOINT_LIMITS["HeadPitch"][1]
        start = glide.at(t)
        distance = start.distance(target)
        if distance > 0:
            assert PEAK_TO_MEAN * distance / event["duration_s"] <= MAX_JOINT_SPEED + TOL
        glide = HeadGlide(start, target, t, event["duration_s"])
        targets.append(target)
    return targets


@needs_kinect
def test_on_a_recorded_two_person_track_the_head_follows_the_child_within_limits_and_cap() -> None:
    track = Track(adult_from=1.0)
    h, actions, _ = run_game(track.observation, 40.0, response_window_s=6.0)
    targets = check_limits_and_cap(actions)
    child_face = face_point(track.child[0])
    adult_face = face_point(track.adult[0])
    assert child_face is not None and adult_face is not None
    child_yaw, child_pitch = KINECT_VIEW.angles(*child_face, SIZE)
    adult_yaw, _ = KINECT_VIEW.angles(*adult_face, SIZE)
    assert child_yaw > 0.2 and adult_yaw < -0.2  # the child on the robot's left, the adult right
    following = [p for p in targets if p != TABLET_POSE and p != NEUTRAL_HEAD]
    assert following, "the head never followed anyone"
    # Toward the child every time, never toward the adult, though the adult is larger.
    for pose in following:
        assert abs(pose.yaw - child_yaw) < 0.12, pose
        assert abs(pose.pitch - child_pitch) < 0.12, pose
    # The response windows were open long enough to be followed, and the adult was in view.
    assert sum(1 for p in h.topics("state") if p["phase"] == "respond") >= 2
    # No jitter: a few targets per window, not one per frame (the child walks in place).
    windows = sum(
        1
        for a, b in zip(h.topics("state"), h.topics("state")[1:], strict=False)
        if b["phase"] == "respond" and a["phase"] != "respond"
    )
    assert len(following) <= 3 * windows
    # The demonstration bows the head to the tablet; the ladder's prompts did too.
    assert TABLET_POSE in targets


def still_child(yaw: float, pitch: float) -> Callable[[int, float], PoseObservation]:
    """A camera seeing one child's face at (yaw, pitch) from its axis, frame after frame."""
    x, y = seen_from(KINECT_VIEW, yaw, pitch)
    return lambda _i, t: PoseObservation(t, True, face_at(x, y), None, image_size=SIZE)


def test_the_head_bows_to_the_tablet_before_the_gesture_then_faces_the_child() -> None:
    _, actions, _ = run_game(still_child(0.4, 0.1), 20.0)
    check_limits_and_cap(actions)
    events = [e for _, e in actions.events]
    bow = next(i for i, e in enumerate(events) if e["action"] == "look" and e["pitch"] == 0.5)
    assert [e["action"] for e in events[:bow]] == ["rest", "look", "speak"]  # ahead, greets
    assert events[bow + 1]["action"] == "gesture"  # the head bows, then the arms move
    followed = [HeadPose(e["yaw"], e["pitch"]) for _, e in actions.looks()]
    assert any(abs(p.yaw - 0.4) < 0.07 and abs(p.pitch - 0.1) < 0.07 for p in followed)


def test_paused_the_head_is_left_alone_and_with_the_setting_off_it_never_moves() -> None:
    _, actions, at_pause = run_game(still_child(0.4, 0.1), 6.0, pause_after=2.0)
    assert at_pause > 0  # it followed the child before the pause
    assert len(actions.looks()) == at_pause  # then nothing, though the child is still seen
    _, actions, _ = run_game(still_child(0.4, 0.1), 20.0, enabled=False)
    assert actions.looks() == []
    assert "gesture" in [e["action"] for _, e in actions.events]  # the game did play


def test_where_the_head_looks_in_each_state() -> None:
    assert (
        gaze_for(snapshot(**{"status": "running", "phase": "respond", "stop_latched": True}))
        is None
    )
    assert (
        gaze_for(snapshot(**{"status": "paused", "phase": "paused", "stop_latched": False})) is None
    )
    assert (
        gaze_for(snapshot(**{"status": "running", "phase": "respond", "stop_latched": False}))
        == "child"
    )
    assert (
        gaze_for(snapshot(**{"status": "running", "phase": "prompt", "highlight": False}))
        == "child"
    )
    assert (
        gaze_for(snapshot(**{"status": "running", "phase": "prompt", "highlight": True}))
        == "tablet"
    )
    assert gaze_for(snapshot(**{"status": "running", "phase": "demonstrate"})) == "tablet"
    assert gaze_for(snapshot(**{"status": "running", "phase": "praise"})) == "neutral"
