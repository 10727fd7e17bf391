"""Training a child's classifier from the shipped one: better on that child, sources kept."""

from __future__ import annotations

import pytest

from server.personal.training import TrainingError, train_personal
from server.vision.recognition.classifier import PoseClassifier, load_classifier
from server.vision.recognition.evaluation import evaluate_labelled
from tests.personal.bodies import child_samples


@pytest.fixture(scope="module")
def shipped() -> PoseClassifier:
    return load_classifier("mains-en-lair")


def test_the_childs_model_beats_the_shipped_one_on_that_child(shipped: PoseClassifier) -> None:
    data = child_samples(shipped.pose_ids, 20)
    result = train_personal(data, shipped, base_name="mains-en-lair")
    ev = result.evaluation()
    # Cross-validated: each held-out fold scored by a model trained without it.
    assert ev["accuracy"] >= ev["shipped_accuracy"] + 0.15, ev
    assert set(ev["sources"].values()) == {"child"}
    # And on new tries of the same child, never seen by either model.
    fresh = child_samples(shipped.pose_ids, 30, seed=99)
    child_acc = evaluate_labelled(result.classifier, fresh).accuracy
    shipped_acc = evaluate_labelled(shipped, fresh).accuracy
    assert child_acc >= shipped_acc + 0.2, (child_acc, shipped_acc)
    print(f"cv {ev['accuracy']} vs {ev['shipped_accuracy']}; fresh {child_acc} vs {shipped_acc}")


def test_a_pose_with_too_few_samples_keeps_the_shipped_components(
    shipped: PoseClassifier,
) -> None:
    data = child_samples(("hands_up", "hands_on_head"), 12)
    data["arms_crossed"] = child_samples(("arms_crossed",), 3)["arms_crossed"]
    result = train_personal(data, shipped, base_name="mains-en-lair", min_samples=8)
    ev = result.evaluation()
    assert ev["sources"]["hands_up"] == "child"
    assert ev["sources"]["arms_crossed"] == "shipped"
    assert ev["sources"]["finger_on_lips"] == "shipped"
    assert ev["samples"]["arms_crossed"] == 3
    clf = result.classifier
    assert clf.pose_ids == shipped.pose_ids
    assert clf.mixtures["arms_crossed"] is shipped.mixtures["arms_crossed"]
    assert clf.mixtures["hands_up"] is not shipped.mixtures["hands_up"]
    negatives = [k for k in shipped.mixtures if k.startswith("none")]
    assert negatives and all(clf.mixtures[k] is shipped.mixtures[k] for k in negatives)
    assert ev["kept_poses"]["n"] == 3  # the kept pose's samples, scored by the final model


def test_no_pose_with_enough_samples_says_so(shipped: PoseClassifier) -> None:
    data = child_samples(("hands_up",), 5)
    with pytest.raises(TrainingError, match="no pose has 8 samples"):
        train_personal(data, shipped, base_name="mains-en-lair")
