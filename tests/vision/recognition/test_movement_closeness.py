"""How close a child came to a movement, and what the robot coaches: from the movement
recogniser's own measures (times, size, the whole definition)."""

from __future__ import annotations

import pytest

from server.game.prompting.causes import WindowAnalysis
from server.library.shipped import shipped_poses
from server.paths import SHARED_DATA_DIR
from server.vision.recognition.classifier import load_classifier
from server.vision.recognition.recogniser import Recogniser
from server.vision.recognition.similarity import Likeness, movement_similarity
from server.vision.takes import Take, read_take

MOVES_DEV = SHARED_DATA_DIR / "kinect-moves-dev"


def test_too_few_times_is_coached_to_keep_going() -> None:
    got = movement_similarity(
        {
            "reps": 1.0,
            "reps_needed": 2.0,
            "amplitude_sw": 0.5,
            "amplitude_needed_sw": 0.3,
            "score": 0.0,
        }
    )
    assert got is not None and got.fix == "move_more"
    assert 0.0 < got.score < 1.0


def test_too_small_is_coached_to_be_bigger() -> None:
    got = movement_similarity(
        {
            "reps": 3.0,
            "reps_needed": 2.0,
            "amplitude_sw": 0.1,
            "amplitude_needed_sw": 0.4,
            "score": 0.2,
        }
    )
    assert got is not None and got.fix == "move_bigger"


def test_times_and_size_right_but_not_the_movement_is_coached_to_watch() -> None:
    got = movement_similarity(
        {
            "reps": 3.0,
            "reps_needed": 2.0,
            "amplitude_sw": 0.5,
            "amplitude_needed_sw": 0.4,
            "score": 0.1,
        }
    )
    assert got is not None and got.fix == "move_like_me"


def test_the_movement_made_needs_no_coaching_and_an_empty_window_cannot_be_judged() -> None:
    got = movement_similarity({"reps": 2.0, "reps_needed": 2.0, "score": 1.0})
    assert got is not None and got.fix is None and got.score == 1.0
    assert movement_similarity({}) is None


@pytest.mark.skipif(not MOVES_DEV.is_dir(), reason=f"{MOVES_DEV} is absent (shared data)")
def test_a_movement_line_s_analysis_says_how_close_a_real_person_came() -> None:
    """A clap line's window analysis feeds the clap's own recogniser: someone clapping
    comes close; someone who only stands there does not, and is told what to fix."""
    clap = shipped_poses()["clap"]
    assert set(clap.fix_keys) == {"move_more", "move_bigger", "move_like_me"}

    recogniser = Recogniser(load_classifier("mains-en-lair"))

    def best(take: Take) -> Likeness | None:
        analysis = WindowAnalysis.for_pose(clap, hold_s=0.5, threshold=0.5)
        recogniser.reset()
        for t, sk in take.timed():
            analysis.update(t, recogniser.update(t, sk) if sk is not None else None, sk)
        return analysis.best

    clapping = [best(read_take(p)) for p in sorted((MOVES_DEV / "clap").glob("*.json"))[:4]]
    assert all(b is not None for b in clapping)
    assert max(b.score for b in clapping if b is not None) >= 0.5, "held: a correct clap"
    still = read_take(sorted((MOVES_DEV / "clap").glob("*.json"))[0])
    standing = Take(still.path, "none", still.fps, [still.frames[0]] * 90, still.info)
    got = best(standing)
    assert got is not None and got.score < 0.5 and got.fix in clap.fix_keys
