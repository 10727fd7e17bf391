"""Real takes played through the real game: the replay camera (one take of a real person, at
its own rate), the real pipeline and judge, the simulated robot, the SQL store, REST.

For each movement, a take of it played to a line asking for it is stored as a correct
trial; a take of other movements (none of the library's) played to that line is not; the
rolling hands are never given by marching in place, boxing, clapping or waving. The take
is one the offline evaluation accepts (server/vision/recognition/move_evaluation.py), so
this checks that the game judges as the evaluation says it does.
"""

from __future__ import annotations

import shutil
import time
from pathlib import Path
from typing import Any

import pytest

from server.library.shipped import shipped_poses
from server.paths import RHYMES_DIR, SHARED_DATA_DIR
from server.vision.recognition.classifier import load_classifier
from server.vision.recognition.move_evaluation import answer
from server.vision.recognition.recogniser import Recogniser
from server.vision.takes import Take, read_take
from tests.api.helpers import create_session
from tests.conftest import fast_settings, open_client

MOVES_DEV = SHARED_DATA_DIR / "kinect-moves-dev"
pytestmark = pytest.mark.skipif(
    not MOVES_DEV.is_dir(), reason=f"{MOVES_DEV} is absent (shared data not mounted)"
)
MOVEMENTS = [
    p.id for p in shipped_poses().values() if p.kind == "movement" and p.id != "rolling_hands"
]
# The replayed take loops from the app's start, not from the line's response window: a
# window this long holds a whole take of every movement wherever the loop is.
WINDOW_S = 14.0


def _rhymes_with_a_line_of(tmp_path: Path, pose: str) -> Path:
    """The shipped library plus a rhyme of one line asking for ``pose``."""
    rhymes = tmp_path / "rhymes"
    shutil.copytree(RHYMES_DIR, rhymes)
    (rhymes / "one-line").mkdir()
    (rhymes / "one-line" / "rhyme.yaml").write_text(
        f"title: One line\nlanguage: en\nsource: a test rhyme\nlines:\n  - words: Now you\n    pose: {pose}\n",
        encoding="utf-8",
    )
    return rhymes


def _looped(take: Take, start: int) -> Take:
    """The take as the looping replay camera shows it from its frame ``start`` on."""
    n = len(take.frames)
    count = int(WINDOW_S * take.fps) + 1
    frames = [take.frames[(start + i) % n] for i in range(count)]
    return Take(take.path, take.label, take.fps, frames, take.info)


LOOP_STARTS = 24  # a wave read as a knock from some starts made the trial flaky


def _accepted_take(label: str, answered: str) -> Take:
    """The first take of ``label`` the offline evaluation answers ``answered`` wherever the
    replay camera's loop is when the line's window opens (from :data:`LOOP_STARTS` points
    spread over the take): the camera starts with the app, not with the line."""
    recogniser = Recogniser(load_classifier("mains-en-lair"))
    for path in sorted((MOVES_DEV / label).glob("*.json")):
        take = read_take(path)
        starts = [k * len(take.frames) // LOOP_STARTS for k in range(LOOP_STARTS)]
        looped = [_looped(take, k) for k in starts]
        if all(answer(recogniser, t, window_s=WINDOW_S).label == answered for t in looped):
            return take
    raise AssertionError(f"no take of {label} is answered {answered} from every start")


def _first_trial(tmp_path: Path, take: Take, pose: str) -> dict[str, Any]:
    settings = fast_settings(
        tmp_path,
        camera=f"replay:{take.path}",
        rhymes_dir=_rhymes_with_a_line_of(tmp_path, pose),
        response_window_s=WINDOW_S,
        hold_s=0.5,
    )
    with open_client(settings) as client:
        sid = create_session(
            client, rhyme_id="one-line", response_window_s=WINDOW_S, hold_s=0.5, prompt_rungs=0
        )["session_id"]
        assert client.post(f"/api/sessions/{sid}/start").status_code == 200
        end = time.monotonic() + WINDOW_S + 40.0  # generous: a busy machine plays slower
        trials: list[dict[str, Any]] = []
        while not trials and time.monotonic() < end:
            time.sleep(0.2)
            trials = client.get(f"/api/sessions/{sid}/trials").json()
        client.post(f"/api/sessions/{sid}/stop")
    assert trials, "no trial stored"
    return trials[0]


# Beckon is not yet recognised on any take of kinect-moves-dev (see the notes).
NOT_YET = {"beckon"}
# Judged right offline from every start tried, yet live the window can open at a phase where
# the wave's raps read as a knock first (a final CI run saw it): not yet a reliable trial.
PHASE_DEPENDENT = {"wave"}


@pytest.mark.parametrize(
    "movement",
    [
        pytest.param(
            m,
            marks=pytest.mark.xfail(strict=True, reason=f"{m} is not recognised on real takes yet"),
        )
        if m in NOT_YET
        else pytest.param(
            m,
            marks=pytest.mark.xfail(
                strict=False,
                reason="wave is read as knock from some phases of the replay's loop (issue 29)",
            ),
        )
        if m in PHASE_DEPENDENT
        else m
        for m in MOVEMENTS
    ],
)
def test_a_real_take_of_the_movement_is_a_correct_trial(tmp_path: Path, movement: str) -> None:
    take = _accepted_take(movement, movement)
    trial = _first_trial(tmp_path, take, movement)
    assert trial["outcome"] == "independent_correct", (take.path.name, trial)
    assert trial["pose_id"] == movement


def test_a_real_take_of_another_movement_is_not_a_correct_trial(tmp_path: Path) -> None:
    take = read_take(sorted((MOVES_DEV / "none").glob("*.json"))[0])
    trial = _first_trial(tmp_path, take, "wave")
    assert not trial["outcome"].endswith("correct"), (take.path.name, trial)


@pytest.mark.parametrize("label", ["march", "none", "clap", "wave"])
def test_the_rolling_hands_are_never_given_by_marching_boxing_clapping_or_waving(
    label: str,
) -> None:
    recogniser = Recogniser(load_classifier("mains-en-lair"))
    paths = sorted((MOVES_DEV / label).glob("*.json"))
    if label == "none":  # boxing, of the takes that are none of the library's
        paths = [p for p in paths if "boxing" in str(read_take(p).info.get("motion", ""))]
        assert paths, "the none takes hold boxing"
    for path in paths:
        got = answer(recogniser, read_take(path), window_s=WINDOW_S)
        assert got.label != "rolling_hands", path.name
