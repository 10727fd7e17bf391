"""Skeleton files in OpenPose JSON: COCO-18 and BODY_25 in, COCO-18 out, clear errors."""

import json
from pathlib import Path

import pytest

from server.vision.openpose_json import (
    SkeletonFileError,
    iter_json_files,
    read_openpose,
    write_openpose,
)
from server.vision.skeleton import Joint


def _body25() -> list[float]:
    flat = [0.0] * 75
    # BODY_25: MidHip is 8, RHip 9, LHip 12, LBigToe 19
    for idx, (x, y) in {2: (10, 20), 5: (30, 20), 9: (12, 80), 12: (28, 80), 19: (5, 5)}.items():
        flat[idx * 3 : idx * 3 + 3] = [x, y, 0.9]
    return flat


def test_body25_is_mapped_to_coco18(tmp_path: Path) -> None:
    path = tmp_path / "p.json"
    path.write_text(json.dumps({"version": 1.3, "people": [{"pose_keypoints_2d": _body25()}]}))
    (sk,) = read_openpose(path)
    assert sk.point(Joint.RIGHT_HIP) == (12.0, 80.0)
    assert sk.point(Joint.LEFT_HIP) == (28.0, 80.0)
    assert sk.point(Joint.NECK) == (20.0, 20.0)  # derived from the shoulders


def test_round_trip_writes_coco18_with_missing_joints_as_zero(tmp_path: Path) -> None:
    src = tmp_path / "in.json"
    src.write_text(json.dumps({"people": [{"pose_keypoints_2d": _body25()}]}))
    out = tmp_path / "out.json"
    write_openpose(out, read_openpose(src))
    doc = json.loads(out.read_text())
    assert doc["version"] == 1.3
    flat = doc["people"][0]["pose_keypoints_2d"]
    assert len(flat) == 54
    assert flat[0:3] == [0.0, 0.0, 0.0]  # nose missing
    (again,) = read_openpose(out)
    assert again.point(Joint.LEFT_HIP) == (28.0, 80.0)


@pytest.mark.parametrize(
    ("content", "reason"),
    [
        ("", "not valid JSON"),
        ("{not json", "not valid JSON"),
        ('{"foo": 1}', 'no "people" list'),
        ('{"people": [{"pose_keypoints_2d": [1, 2, 3]}]}', "expected 54"),
        ('{"people": [{"face": []}]}', "pose_keypoints_2d"),
    ],
)
def test_bad_files_are_named_with_the_reason(tmp_path: Path, content: str, reason: str) -> None:
    path = tmp_path / "bad.json"
    path.write_text(content)
    with pytest.raises(SkeletonFileError) as info:
        read_openpose(path)
    assert str(path) in str(info.value)
    assert reason in str(info.value)


def test_folders_expand_to_their_json_files(tmp_path: Path) -> None:
    (tmp_path / "a").mkdir()
    (tmp_path / "a" / "2.json").write_text("{}")
    (tmp_path / "a" / "1.json").write_text("{}")
    (tmp_path / "a" / "note.txt").write_text("x")
    assert [p.name for p in iter_json_files([tmp_path])] == ["1.json", "2.json"]
