"""Training the pose classifier: fitted models save, load back and recognise poses."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from server.vision.recognition.classifier import PoseClassifier, load_classifier
from server.vision.recognition.training import FitOptions, fit_classifier
from server.vision.synthetic import SyntheticConfig, generate_pose, generate_pose_dataset

HELD_OUT = SyntheticConfig(seed=4242, samples_per_pose=40)


@pytest.fixture(scope="module")
def small_model() -> PoseClassifier:
    cfg = SyntheticConfig(
        seed=5,
        samples_per_pose=60,
        negatives=200,
        poses=("hands_up", "hands_on_hips", "arms_crossed"),
    )
    return fit_classifier(generate_pose_dataset(cfg, negative_families=False), FitOptions(seed=5))


def test_a_saved_model_loads_back_and_answers_the_same(
    small_model: PoseClassifier, tmp_path: Path
) -> None:
    path = tmp_path / "m.json"
    small_model.save(path)
    doc = json.loads(path.read_text())
    assert doc["feature_kind"] == "robust" and "pickle" not in path.read_text()
    loaded = load_classifier(path)
    assert loaded.pose_ids == small_model.pose_ids
    sks = generate_pose("hands_up", 10, HELD_OUT)
    assert [r.label for r in loaded.classify_many(sks)] == [
        r.label for r in small_model.classify_many(sks)
    ]
    np.testing.assert_allclose(
        [r.confidence for r in loaded.classify_many(sks)],
        [r.confidence for r in small_model.classify_many(sks)],
    )


def test_paper_features_can_be_trained_too() -> None:
    cfg = SyntheticConfig(
        seed=6, samples_per_pose=40, negatives=0, poses=("hands_up", "hands_on_hips")
    )
    clf = fit_classifier(generate_pose_dataset(cfg), FitOptions(feature_kind="paper"))
    assert clf.feature_kind == "paper"
    # 100 held-out people: on 20 the recall moves by a tenth with the generator's draws.
    res = clf.classify_many(generate_pose("hands_up", 100, HELD_OUT))
    assert np.mean([r.label == "hands_up" for r in res]) >= 0.6


def test_data_that_cannot_train_a_classifier_is_refused_with_the_reason() -> None:
    cfg = SyntheticConfig(seed=7, samples_per_pose=4, negatives=0, poses=("hands_up",))
    with pytest.raises(ValueError, match="no pose label"):
        fit_classifier({"none": generate_pose("hands_up", 10, cfg)})
    with pytest.raises(ValueError, match="'hands_up' has 4 usable skeletons"):
        fit_classifier(generate_pose_dataset(cfg))


def test_the_build_is_reproducible_and_the_shipped_model_says_how_it_was_built() -> None:
    """Same seed, same model, bit for bit (small counts: the real build takes minutes)."""
    cfg = SyntheticConfig(
        seed=3, samples_per_pose=24, negatives=2600, poses=("hands_up", "arms_forward")
    )
    options = FitOptions(seed=3, max_none_components=2, calibration_folds=2)
    first = fit_classifier(generate_pose_dataset(cfg), options).to_dict()
    again = fit_classifier(generate_pose_dataset(cfg), options).to_dict()
    assert json.dumps(first) == json.dumps(again)
    shipped = load_classifier("mains-en-lair").metadata
    built = SyntheticConfig(seed=0, samples_per_pose=600, negatives=6000).to_dict()
    assert shipped["generator"] == json.loads(
        json.dumps({"module": "server.vision.synthetic", **built})
    )
    assert shipped["training"]["options"]["max_none_components"] == 2
