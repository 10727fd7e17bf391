"""Takes (one recorded movement per JSON file): read, refused with the file and the field
named, and played by the replay camera at the take's own rate."""

from __future__ import annotations

import json
import time
from pathlib import Path
from typing import Any

import pytest

from server.vision.cameras.registry import parse_camera_spec
from server.vision.cameras.replay.source import ReplaySource
from server.vision.takes import TakeError, holds_takes, read_take, read_takes


def _frame(x: float) -> list[float]:
    values: list[float] = []
    for j in range(18):
        values += [x + j, 100.0 + 10 * j, 0.9 if j < 14 else 0.0]
    return values


def _take(label: str = "wave", fps: float = 25.0, n: int = 5, **extra: Any) -> dict[str, Any]:
    frames: list[list[float] | None] = [_frame(10.0 * i) for i in range(n)]
    frames[2] = None  # nobody in view on one frame
    return {
        "label": label,
        "fps": fps,
        "width": 640,
        "height": 480,
        "keypoints": "COCO-18",
        "frames": frames,
        **extra,
    }


def _write(path: Path, doc: object) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(doc), encoding="utf-8")
    return path


def test_a_take_is_read_with_its_frames_rate_and_subject(tmp_path: Path) -> None:
    path = _write(tmp_path / "wave" / "a.json", _take(subject="7", dataset="lab"))
    take = read_take(path)
    assert (take.label, take.fps, len(take.frames), take.subject) == ("wave", 25.0, 5, "lab:7")
    assert take.frames[2] is None and take.frames[1] is not None
    assert [round(t, 2) for t, _ in take.timed()] == [0.0, 0.04, 0.08, 0.12, 0.16]


@pytest.mark.parametrize(
    ("doc", "field"),
    [
        ([1, 2], "JSON object"),
        ({**_take(), "fps": 0}, "fps"),
        ({**_take(), "fps": "fast"}, "fps"),
        ({**_take(), "frames": []}, "frames"),
        ({**_take(), "frames": [[1, 2, 3]]}, "frames[0]"),
        ({**_take(), "frames": [["a"] * 54]}, "frames[0]"),
        ({**_take(), "keypoints": "MPII"}, "keypoints"),
    ],
)
def test_a_broken_take_is_refused_naming_the_file_and_the_field(
    tmp_path: Path, doc: object, field: str
) -> None:
    path = _write(tmp_path / "clap" / "broken.json", doc)
    with pytest.raises(TakeError) as caught:
        read_take(path)
    assert "broken.json" in str(caught.value) and field in str(caught.value)


def test_a_file_that_is_not_json_is_refused_by_name(tmp_path: Path) -> None:
    path = tmp_path / "clap" / "oops.json"
    path.parent.mkdir()
    path.write_text("{oops", encoding="utf-8")
    with pytest.raises(TakeError, match="oops.json"):
        read_take(path)


def test_a_folder_of_takes_is_told_from_a_folder_of_openpose_frames(tmp_path: Path) -> None:
    _write(tmp_path / "takes" / "wave" / "a.json", _take())
    _write(tmp_path / "takes" / "none" / "b.json", _take(label="none"))
    _write(tmp_path / "frames" / "hands_up" / "f.json", {"people": []})
    assert holds_takes(tmp_path / "takes") and not holds_takes(tmp_path / "frames")
    labels = [t.label for t in read_takes(tmp_path / "takes")]
    assert labels == ["none", "wave"], "the folder names the label"


def test_replay_plays_a_take_at_its_own_rate_with_nobody_on_empty_frames(tmp_path: Path) -> None:
    path = _write(tmp_path / "take.json", _take(fps=20.0, n=5))
    config = parse_camera_spec(f"replay:{path}")
    assert config.gives_skeletons
    source = ReplaySource.open_path(path, fps=2.0)  # the wiring's rate is not the take's
    start = time.monotonic()
    got = [source.wait_skeletons(1.0) for _ in range(6)]
    elapsed = time.monotonic() - start
    assert all(g is not None for g in got)
    people = [len(g[1]) for g in got if g is not None]
    assert people == [1, 1, 0, 1, 1, 1], "the empty frame shows nobody; then the take loops"
    xs = [round(float(g[1][0].keypoints[0, 0])) for g in got if g is not None and g[1]]
    assert xs == [0, 10, 30, 40, 0]
    assert 5 * 0.05 - 0.02 <= elapsed < 1.0, "20 frames a second, not the wiring's 2"


def test_replay_of_a_broken_take_names_the_file(tmp_path: Path) -> None:
    path = _write(tmp_path / "bad-take.json", {**_take(), "fps": -1})
    with pytest.raises(ValueError, match="bad-take.json"):
        ReplaySource.open_path(path, fps=10.0)
