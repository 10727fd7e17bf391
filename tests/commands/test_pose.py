"""`comptine pose detect` and `comptine pose bench` as a user runs them."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from server.cli import main
from server.paths import SHARED_DATA_DIR

PHOTO = SHARED_DATA_DIR / "keypoints-gt" / "mpii" / "005808361.jpg"
VIDEO = SHARED_DATA_DIR / "videos" / "mmpose_demo.mp4"


@pytest.mark.skipif(not PHOTO.is_file(), reason=f"{PHOTO} absent")
def test_detect_prints_coco18_keypoints_and_names_unreadable_images(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    bad = tmp_path / "not-an-image.jpg"
    bad.write_text("hello")
    code = main(["pose", "detect", "--json", str(bad), str(PHOTO)])
    out, err = capsys.readouterr()
    assert code == 1
    assert "not-an-image.jpg" in err
    lines = [json.loads(line) for line in out.splitlines()]
    assert len(lines) == 1 and lines[0]["image"] == str(PHOTO)
    (person,) = lines[0]["people"]
    kp = person["keypoints"]
    assert len(kp) == 18
    x, y, c = kp["right_shoulder"]
    assert abs(x - 902) < 50 and abs(y - 253) < 50 and 0.5 <= c <= 1.0
    assert kp["right_ankle"] is None  # out of the picture: missing, not zero


@pytest.mark.skipif(not PHOTO.is_file(), reason=f"{PHOTO} absent")
def test_detect_human_output_is_readable(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["pose", "detect", str(PHOTO)]) == 0
    out = capsys.readouterr().out
    assert "1 person" in out
    assert "right_wrist" in out and "missing" in out


@pytest.mark.skipif(not VIDEO.is_file(), reason=f"{VIDEO} absent")
def test_bench_reports_latency_fps_memory_and_stages(capsys: pytest.CaptureFixture[str]) -> None:
    # 12 frames of a 5-frame clip: the video loops.
    code = main(["pose", "bench", str(VIDEO), "--frames", "12", "--warmup", "1", "--json"])
    out = capsys.readouterr().out
    assert code == 0
    (line,) = out.splitlines()
    r = json.loads(line)
    assert r["frames"] == 12 and r["width"] == 640 and r["height"] == 480
    assert 0 < r["p50_ms"] <= r["p95_ms"] and r["fps"] > 0 and r["peak_rss_mb"] > 0
    assert r["frames_with_person"] == 12
    assert r["warmup_detector_runs"] == 1 and r["detector_runs"] == 0
    assert {"decode", "detector", "landmarks", "postprocess"} <= set(r["stages"])


def test_bench_on_a_missing_video_is_an_error_not_a_traceback(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["pose", "bench", str(tmp_path / "none.mp4"), "--frames", "2"]) == 2
    assert "none.mp4" in capsys.readouterr().err
