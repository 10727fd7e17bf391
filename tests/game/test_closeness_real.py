""" "How close" agrees with the outcome and its cause on real people (issue 21, point 2).

Recorded streams: every take of kinect-poses-dev (real adults, Kinect skeletons; the frames
of one take in their order, 10 a second, looped over a 3 s response window), played against
each pose of the rhyme as the target through the verdict's own pieces (the shipped
recogniser, :class:`ResponseJudge`, :class:`WindowAnalysis`) as the game's script plays them.
Evaluation only: nothing is tuned on these people.
"""

from __future__ import annotations

import csv
from collections import defaultdict
from collections.abc import Iterator
from dataclasses import dataclass

import pytest

from server.game.prompting.causes import STILL_CLOSENESS, WindowAnalysis
from server.game.prompting.judge import ResponseJudge, Verdict
from server.game.session.settings import SessionSettings
from server.library.loading import load_library
from server.paths import RHYMES_DIR, SHARED_DATA_DIR
from server.vision.openpose_json import read_openpose
from server.vision.recognition.classifier import PoseClassifier, PoseScores, load_classifier
from server.vision.skeleton import Skeleton

DEV = SHARED_DATA_DIR / "kinect-poses-dev"
pytestmark = pytest.mark.skipif(
    not (DEV / "index.csv").is_file(), reason=f"{DEV} is absent (shared data not mounted)"
)
TARGETS = ("hands_up", "hands_on_head", "hands_on_shoulders", "arms_forward", "arms_crossed")
WINDOW_S, FPS = 3.0, 10
DEFAULTS = SessionSettings(child_name="x", rhyme_id="x")
HOLD_S, THRESHOLD = DEFAULTS.hold_s, DEFAULTS.confidence_threshold


@dataclass(frozen=True)
class Window:
    take: str
    label: str
    target: str
    verdict: Verdict | None
    cause: str | None
    closeness: float | None


def _takes() -> dict[tuple[str, str, str], list[Skeleton]]:
    with (DEV / "index.csv").open(encoding="utf-8", newline="") as f:
        rows = sorted(csv.DictReader(f), key=lambda r: int(r["frame"]))
    takes: dict[tuple[str, str, str], list[Skeleton]] = defaultdict(list)
    for row in rows:
        (skeleton, *_) = read_openpose(DEV / row["file"])
        takes[(row["subject"], row["motion"], row["label"])].append(skeleton)
    return takes


Played = tuple[Verdict | None, str | None, float | None]


class Scored:
    """The shipped recogniser's scores of each recorded skeleton, worked out once (a take's
    frames are played in a loop, against every target)."""

    def __init__(self, clf: PoseClassifier) -> None:
        self._clf = clf
        self._scores: dict[int, PoseScores] = {}

    def __call__(self, skeleton: Skeleton) -> PoseScores:
        key = id(skeleton)
        if key not in self._scores:
            self._scores[key] = self._clf.classify(skeleton)
        return self._scores[key]


POSES = load_library(RHYMES_DIR).poses


def _play(frames: list[Skeleton], target: str, clf: Scored) -> Iterator[Played]:
    pose = POSES[target]
    judge = ResponseJudge(target, hold_s=HOLD_S, threshold=THRESHOLD, mirror_ok=pose.mirror_ok)
    analysis = WindowAnalysis.for_pose(pose, hold_s=HOLD_S, threshold=THRESHOLD)
    verdict = None
    for i in range(int(WINDOW_S * FPS)):
        t = i / FPS
        skeleton = frames[i % len(frames)]
        scores = clf(skeleton)
        analysis.update(t, scores, skeleton)
        verdict = judge.update(t, scores)
        if verdict is not None:
            break
    if verdict is not None and verdict.kind == "correct":
        best = analysis.best
        yield verdict, None, best.score if best else None
        return
    finding = analysis.conclude(verdict.label if verdict is not None else None)
    yield verdict, finding.cause, finding.likeness.score if finding.likeness else None


@pytest.fixture(scope="module")
def windows() -> list[Window]:
    clf = Scored(load_classifier("mains-en-lair"))
    out = []
    for (subject, motion, label), frames in _takes().items():
        for target in TARGETS:
            for verdict, cause, closeness in _play(frames, target, clf):
                out.append(Window(f"{subject}/{motion}", label, target, verdict, cause, closeness))
            if label == "none":  # the same person standing still on one frame
                for verdict, cause, closeness in _play(frames[:1], target, clf):
                    out.append(Window(f"{subject}/still", label, target, verdict, cause, closeness))
    return out


def test_a_correct_response_reads_at_least_the_threshold(windows: list[Window]) -> None:
    correct = [w for w in windows if w.verdict is not None and w.verdict.kind == "correct"]
    assert len(correct) >= 20, len(correct)
    low = [w for w in correct if w.closeness is None or w.closeness < THRESHOLD]
    assert low == [], low[:5]


def test_a_failed_window_never_reads_as_reached(windows: list[Window]) -> None:
    """The complaint: "no response — tried another pose" at 100 % close."""
    failed = [w for w in windows if w.verdict is None or w.verdict.kind != "correct"]
    assert len(failed) >= 500, len(failed)
    reached = [w for w in failed if w.closeness is not None and w.closeness >= THRESHOLD]
    assert reached == [], reached[:5]
    # Another pose held instead reads far from the target, whatever the angles say.
    other = [w.closeness or 0.0 for w in failed if w.verdict is not None]
    assert other and sum(other) / len(other) < THRESHOLD / 4, other


def test_did_not_move_reads_as_not_moved(windows: list[Window]) -> None:
    """The complaint: "did not move" at 94 % and 81 % close."""
    still = [w for w in windows if w.cause == "no_movement"]
    assert len(still) >= 20, len(still)
    moved = [w for w in still if (w.closeness or 0.0) > STILL_CLOSENESS]
    assert moved == [], moved[:5]
