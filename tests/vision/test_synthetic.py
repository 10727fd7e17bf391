"""The synthetic generator: reproducible, varied, and in the skeleton contract."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from server.library.shipped import shipped_poses
from server.vision.openpose_json import read_openpose
from server.vision.skeleton import Joint
from server.vision.synthetic import (
    SyntheticConfig,
    generate_pose,
    generate_pose_dataset,
    write_dataset,
)
from server.vision.synthetic.body import sample_body
from server.vision.synthetic.sequences import generate_sequences


def test_the_same_seed_gives_the_same_skeletons() -> None:
    a = generate_pose("hands_up", 5, SyntheticConfig(seed=3))
    b = generate_pose("hands_up", 5, SyntheticConfig(seed=3))
    c = generate_pose("hands_up", 5, SyntheticConfig(seed=4))
    assert all(np.array_equal(x.keypoints, y.keypoints) for x, y in zip(a, b, strict=True))
    assert not np.array_equal(a[0].keypoints, c[0].keypoints)


def test_skeletons_fit_a_640x480_image_with_missing_joints_marked() -> None:
    sks = generate_pose("hands_on_hips", 200, SyntheticConfig(seed=1))
    for sk in sks:
        pres = sk.present
        assert (sk.keypoints[pres, 0] >= 0).all() and (sk.keypoints[pres, 0] < 640).all()
        assert (sk.keypoints[pres, 1] >= 0).all() and (sk.keypoints[pres, 1] < 480).all()
        assert (sk.keypoints[~pres, 2] < sk.threshold).all()
    hips_missing = np.mean([not sk.present[Joint.RIGHT_HIP] for sk in sks])
    assert 0.05 < hips_missing < 0.5  # some hips out of view, most not
    widths = [
        abs(sk.keypoints[Joint.LEFT_SHOULDER, 0] - sk.keypoints[Joint.RIGHT_SHOULDER, 0])
        for sk in sks
    ]
    assert min(widths) < 50 < 120 < max(widths)  # far children and close adults


def test_children_have_bigger_heads_and_shorter_arms_than_adults() -> None:
    rng = np.random.default_rng(0)
    kids = [sample_body(rng, child_fraction=1.0) for _ in range(100)]
    adults = [sample_body(rng, child_fraction=0.0) for _ in range(100)]
    assert np.mean([b.head_height / b.height for b in kids]) > 1.2 * np.mean(
        [b.head_height / b.height for b in adults]
    )
    assert np.mean([(b.upper_arm + b.forearm) for b in kids]) < np.mean(
        [(b.upper_arm + b.forearm) for b in adults]
    )


def test_dataset_is_written_as_openpose_folders(tmp_path: Path) -> None:
    data = generate_pose_dataset(
        SyntheticConfig(seed=2, samples_per_pose=3, negatives=40, poses=("hands_up",))
    )
    assert "hands_up" in data and any(label.startswith("none/") for label in data)
    n = write_dataset(data, tmp_path)
    assert n == sum(map(len, data.values()))
    files = sorted((tmp_path / "hands_up").glob("*.json"))
    assert len(files) == 3
    back = read_openpose(files[0])[0]
    np.testing.assert_allclose(
        back.keypoints[back.present, :2], data["hands_up"][0].keypoints[back.present, :2], atol=1e-2
    )
    assert any((tmp_path / "none").iterdir())


def test_sequences_are_reproducible_and_timed() -> None:
    a, b = generate_sequences(1, 2, 6), generate_sequences(1, 2, 6)
    assert [s.kind for s in a] == [s.kind for s in b]
    movements = {p.id for p in shipped_poses().values() if p.kind == "movement"}
    assert {s.label for s in a} == {*movements, "none"}
    for s in a:
        times = [t for t, _ in s.frames]
        assert times == sorted(times) and times[-1] > 2.0
