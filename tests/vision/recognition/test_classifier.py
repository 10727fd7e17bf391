"""The Gaussian-mixture pose classifier: shipped model, rejection, mirror, model files."""

from __future__ import annotations

import dataclasses
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from server.paths import REPO_ROOT
from server.vision.openpose_json import write_openpose
from server.vision.recognition.classifier import (
    ClassifierLoadError,
    PoseClassifier,
    load_classifier,
    log_chi2_sf_even,
)
from server.vision.synthetic import SyntheticConfig, class_rng, generate_pose
from server.vision.synthetic.generators import POSE_SPECS
from server.vision.synthetic.poses import NEGATIVE_SPECS
from server.vision.synthetic.sampling import sample_pose

HELD_OUT = SyntheticConfig(seed=4242, samples_per_pose=40)


@pytest.fixture(scope="module")
def shipped() -> PoseClassifier:
    return load_classifier("mains-en-lair")


@pytest.mark.parametrize("pose_id", sorted(POSE_SPECS))
def test_shipped_model_recognises_unseen_synthetic_people(
    shipped: PoseClassifier, pose_id: str
) -> None:
    results = shipped.classify_many(generate_pose(pose_id, 40, HELD_OUT))
    recall = np.mean([r.label == pose_id for r in results])
    assert recall >= 0.7, f"{pose_id}: {recall:.2f}"
    assert all(0.0 <= v <= 1.0 for r in results for v in r.scores.values())


@pytest.mark.parametrize("kind", ["stand", "t_pose", "one_arm_up", "salute", "seated_lap", "wave"])
def test_shipped_model_rejects_what_is_not_a_pose(shipped: PoseClassifier, kind: str) -> None:
    rng = class_rng(4242, kind)
    spec = NEGATIVE_SPECS[kind][0]
    results = shipped.classify_many([sample_pose(rng, spec) for _ in range(40)])
    assert np.mean([r.label == "none" for r in results]) >= 0.9


def test_a_left_hand_at_the_lips_is_recognised_through_the_mirror(shipped: PoseClassifier) -> None:
    # Trained with the right hand only; the child mirroring the robot uses the left.
    right = generate_pose("finger_on_lips", 30, HELD_OUT)
    left = [sk.mirrored() for sk in right]
    results = shipped.classify_many(left)
    hits = [r for r in results if r.label == "finger_on_lips"]
    assert len(hits) >= 0.7 * len(left)
    assert all(r.mirrored for r in hits)
    assert not shipped.classify(right[0]).mirrored


def test_a_missing_skeleton_part_gives_none_not_an_error(shipped: PoseClassifier) -> None:
    sk = generate_pose("hands_up", 1, HELD_OUT)[0]
    kp = sk.keypoints.copy()
    kp[:8, 2] = 0.0
    res = shipped.classify(dataclasses.replace(sk, keypoints=kp))
    assert res.label == "none"


def test_chi_square_tail_matches_the_closed_forms() -> None:
    x = np.array([0.0, 1.0, 4.0, 10.0])
    np.testing.assert_allclose(np.exp(log_chi2_sf_even(x, 2)), np.exp(-x / 2))
    np.testing.assert_allclose(np.exp(log_chi2_sf_even(x, 4)), np.exp(-x / 2) * (1 + x / 2))


def test_unknown_names_and_broken_files_give_clear_errors(tmp_path: Path) -> None:
    with pytest.raises(ClassifierLoadError, match="no-such-model"):
        load_classifier("no-such-model")
    with pytest.raises(ClassifierLoadError, match="does not exist"):
        load_classifier(tmp_path / "absent.json")
    broken = tmp_path / "broken.json"
    broken.write_text("{not json")
    with pytest.raises(ClassifierLoadError, match="broken.json"):
        load_classifier(broken)
    other = tmp_path / "other.json"
    other.write_text(json.dumps({"format": "something-else"}))
    with pytest.raises(ClassifierLoadError, match="not a pose classifier"):
        load_classifier(other)


def test_a_tampered_model_is_refused(shipped: PoseClassifier, tmp_path: Path) -> None:
    doc = shipped.to_dict()
    label = shipped.pose_ids[0]
    doc["classes"][label]["covariances"][0][0][0] = -1.0
    path = tmp_path / "tampered.json"
    path.write_text(json.dumps(doc))
    with pytest.raises(ClassifierLoadError, match="tampered.json"):
        load_classifier(path)


RUNTIME_PROBE = """
import sys
from pathlib import Path
from server.vision.recognition.classifier import load_classifier
from server.vision.openpose_json import read_openpose
clf = load_classifier("mains-en-lair")
print(clf.classify(read_openpose(Path(sys.argv[1]))[0]).label)
print(" ".join(m for m in sys.modules if m.split(".")[0] == "sklearn" or m.endswith(".training")))
"""


def test_classifying_needs_neither_the_training_code_nor_scikit_learn(
    shipped: PoseClassifier, tmp_path: Path
) -> None:
    # The game loads a model and classifies: that must not pull in the training stack.
    sk = generate_pose("hands_up", 1, HELD_OUT)[0]
    path = tmp_path / "one.json"
    write_openpose(path, [sk])
    run = subprocess.run(
        [sys.executable, "-c", RUNTIME_PROBE, str(path)],
        cwd=REPO_ROOT,
        capture_output=True,
        text=True,
        check=True,
    )
    label, loaded = (run.stdout.splitlines() + ["", ""])[:2]
    assert label == shipped.classify(sk).label
    assert loaded == "", f"imported at run time: {loaded}"


def test_negative_families_weigh_their_share_and_old_files_load_without_priors(
    shipped: PoseClassifier, tmp_path: Path
) -> None:
    families = [c for c in shipped.classes if c.startswith("none/")]
    assert families and set(shipped.priors) == set(families)
    # The families together weigh what the negatives were drawn as, not 40 poses' worth.
    samples = shipped.metadata["training"]["samples"]
    per_pose = np.mean([samples[p] for p in shipped.pose_ids])
    total = sum(samples[f] for f in families) / per_pose
    assert sum(shipped.priors.values()) == pytest.approx(total)
    doc = shipped.to_dict()
    for label in families:
        doc["classes"][label].pop("prior")
    path = tmp_path / "old.json"
    path.write_text(json.dumps(doc))
    old = load_classifier(path)
    assert old.priors == {}
    sk = generate_pose("hands_up", 1, HELD_OUT)[0]
    assert old.classify(sk).label == shipped.classify(sk).label == "hands_up"
