"""`comptine evaluate --data DIR` on a folder of movement takes, as a user runs it."""

from __future__ import annotations

import functools
import json
from pathlib import Path

import numpy as np
import pytest

from server.cli import main
from server.paths import SHARED_DATA_DIR
from server.vision.recognition.classifier import load_classifier
from server.vision.recognition.move_evaluation import evaluate_takes
from server.vision.recognition.recogniser import Recogniser
from server.vision.synthetic.clips import Sequence
from server.vision.synthetic.sequences import drum, rolling_hands
from server.vision.takes import read_takes

MOVES_DEV = SHARED_DATA_DIR / "kinect-moves-dev"


def _write_take(path: Path, seq: Sequence, subject: str) -> None:
    """A synthetic clip as a take: its frames at their mean rate."""
    times = [t for t, _ in seq.frames]
    fps = (len(times) - 1) / (times[-1] - times[0])
    frames = [
        None if sk is None else [float(v) for v in sk.keypoints.reshape(-1)] for _, sk in seq.frames
    ]
    doc = {"label": seq.label, "fps": fps, "subject": subject, "frames": frames}
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(doc), encoding="utf-8")


@pytest.fixture(scope="module")
def takes(tmp_path_factory: pytest.TempPathFactory) -> Path:
    root = tmp_path_factory.mktemp("takes")
    for i in range(3):
        rng = np.random.default_rng(100 + i)
        _write_take(root / "rolling_hands" / f"r{i}.json", rolling_hands(rng, 6.0), f"s{i}")
        _write_take(
            root / "none" / f"d{i}.json", drum(np.random.default_rng(200 + i), 6.0), f"s{i}"
        )
    return root


def test_evaluate_takes_prints_recall_and_false_accept_per_movement_as_json(
    takes: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["evaluate", "--data", str(takes), "--json"]) == 0
    lines = [line for line in capsys.readouterr().out.splitlines() if line.strip()]
    assert len(lines) == 1, "one JSON object and nothing else"
    out = json.loads(lines[0])
    assert out["takes"] == 6 and out["response_window_s"] == 8.0
    rolling = out["moves"]["rolling_hands"]
    assert rolling["takes"] == 3 and rolling["recall"] == 1.0
    assert rolling["false_accept"] == 0.0, "drumming is not rolling"
    assert set(out["per_subject"]) == {"s0", "s1", "s2"}
    assert out["per_subject"]["s0"]["rolling_hands"]["takes"] == 1
    labels, confusion = out["labels"], out["confusion"]
    assert confusion[labels.index("rolling_hands")][labels.index("rolling_hands")] == 3


def test_evaluate_takes_prints_a_table_and_the_confusion_matrix(
    takes: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["evaluate", "--data", str(takes)]) == 0
    out = capsys.readouterr().out
    assert "6 takes" in out and "rolling_hands" in out and "confusion over takes" in out


def test_a_broken_take_is_an_error_naming_it(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    (tmp_path / "wave").mkdir()
    (tmp_path / "wave" / "a.json").write_text(
        json.dumps({"label": "wave", "fps": 30, "frames": [[1, 2]]}), encoding="utf-8"
    )
    assert main(["evaluate", "--data", str(tmp_path), "--json"]) == 1
    err = capsys.readouterr().err
    assert "a.json" in err and "frames[0]" in err


@pytest.mark.skipif(not MOVES_DEV.is_dir(), reason=f"{MOVES_DEV} is absent (shared data)")
def test_evaluate_reads_the_real_takes_format(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    for label in ("wave", "none"):
        first = sorted((MOVES_DEV / label).glob("*.json"))[0]
        (tmp_path / label).mkdir()
        (tmp_path / label / first.name).symlink_to(first)
    assert main(["evaluate", "--data", str(tmp_path), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["takes"] == 2 and out["moves"]["wave"]["takes"] == 1


def test_the_takes_shared_among_processes_get_the_same_answers(takes: Path) -> None:
    classifier = load_classifier("mains-en-lair")
    every = read_takes(takes)
    alone = evaluate_takes(functools.partial(Recogniser, classifier), every)
    shared = evaluate_takes(functools.partial(Recogniser, classifier), every, workers=2)
    assert [(a.take.path, a.label, a.at_s) for a in shared.answers] == [
        (a.take.path, a.label, a.at_s) for a in alone.answers
    ]
    assert shared.to_dict() == alone.to_dict()
