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
    people = lines[0]["people"]
    assert len(people) == 2, "the annotated curler and the one seen from the back"
    assert len({p["id"] for p in people}) == 2
    # The annotated one: the right shoulder nearest the ground truth (902, 253).
    person = min(
        (p for p in people if p["keypoints"]["right_shoulder"]),
        key=lambda p: abs(p["keypoints"]["right_shoulder"][0] - 902),
    )
    kp = person["keypoints"]
    assert len(kp) == 18
    x, y, c = kp["right_shoulder"]
    assert abs(x - 902) < 50 and abs(y - 253) < 50 and 0.5 <= c <= 1.0
    assert kp["right_ankle"] is None  # out of the picture: missing, not zero


@pytest.mark.skipif(not PHOTO.is_file(), reason=f"{PHOTO} absent")
def test_detect_human_output_is_readable(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["pose", "detect", str(PHOTO)]) == 0
    out = capsys.readouterr().out
    assert "2 people" in out and "person 1:" in out
    assert "right_wrist" in out and "missing" in out


@pytest.mark.skipif(not VIDEO.is_file(), reason=f"{VIDEO} absent")
def test_bench_reports_latency_fps_memory_and_stages(capsys: pytest.CaptureFixture[str]) -> None:
    # 12 frames of a 5-frame clip: the video loops.
    code = main(["pose", "bench", str(VIDEO), "--frames", "12", "--warmup", "1", "--json"])
    out = capsys.readouterr().out
    assert code == 0
    (line,) = out.splitlines()
    r = json.loads(line)
    # The 16:9 clip fitted within 640x480, its shape kept (never squeezed to 4:3).
    assert r["frames"] == 12 and (r["width"], r["height"]) == (640, 360)
    assert 0 < r["p50_ms"] <= r["p95_ms"] and r["fps"] > 0 and r["peak_rss_mb"] > 0
    assert r["frames_with_person"] == 12
    assert r["warmup_detector_runs"] >= 1 and r["detector_runs"] == 0
    assert r["people_per_frame"] == {"1": 12} and r["mean_people"] == 1.0
    assert r["by_people"]["1"]["frames"] == 12
    assert {"decode", "detector", "landmarks", "postprocess"} <= set(r["stages"])


CROWDPOSE = SHARED_DATA_DIR / "keypoints-gt" / "crowdpose"


@pytest.mark.skipif(not CROWDPOSE.is_dir(), reason=f"{CROWDPOSE} absent")
def test_detect_lists_every_person_of_the_crowdpose_photos(
    capsys: pytest.CaptureFixture[str],
) -> None:
    truth = json.loads((CROWDPOSE / "test_crowdpose.json").read_text(encoding="utf-8"))
    # People with at least one visible joint; 106848's third annotation is a 35 x 30 px
    # reflection in the window behind, with no joint annotated.
    expected: dict[str, int] = {}
    names = {im["id"]: im["file_name"] for im in truth["images"]}
    for ann in truth["annotations"]:
        if ann["num_keypoints"] > 0:
            name = names[ann["image_id"]]
            expected[name] = expected.get(name, 0) + 1
    photos = [str(CROWDPOSE / name) for name in sorted(names.values())]
    assert main(["pose", "detect", "--json", *photos]) == 0
    found = {}
    for line in capsys.readouterr().out.splitlines():
        record = json.loads(line)
        people = record["people"]
        assert len({p["id"] for p in people}) == len(people), "one id per person"
        for p in people:
            x0, y0, x1, y1 = p["box"]
            assert x1 > x0 and y1 > y0 and len(p["keypoints"]) == 18
        found[Path(record["image"]).name] = len(people)
    assert found == expected == {"103319.jpg": 2, "106848.jpg": 2}


def test_bench_on_a_missing_video_is_an_error_not_a_traceback(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["pose", "bench", str(tmp_path / "none.mp4"), "--frames", "2"]) == 2
    assert "none.mp4" in capsys.readouterr().err
