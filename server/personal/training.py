"""A child's own classifier, starting from the shipped one.

Poses with at least ``min_samples`` of the child's skeletons get mixtures (and rejection
thresholds) fitted on those skeletons; every other pose keeps the base model's components,
and so do the rejection classes (``none`` families: the child's recordings hold none).
A pose's typicality threshold depends only on its own mixture, so the parts can be mixed.

The figures come from stratified k-fold cross-validation on the child's samples of the
fitted poses, each fold's model built the same way; the base model is scored on the same
held-out samples (it never saw them), so the two accuracies compare like with like.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field
from typing import Any, Literal

from server.vision.recognition.classifier import PoseClassifier, is_negative
from server.vision.recognition.evaluation import Evaluation, cross_validate, evaluate_labelled
from server.vision.recognition.training import FitOptions, fit_classifier
from server.vision.skeleton import Skeleton

logger = logging.getLogger(__name__)

# Below this, a fold's training part leaves the calibration too few samples (6 per pose).
MIN_SAMPLES_FLOOR = 8
DEFAULT_MIN_SAMPLES = 8
DEFAULT_FOLDS = 4
PERSONAL_REG_COVAR = 3e-3
THRESHOLD_FLOOR_FACTOR = 2.0
Source = Literal["child", "shipped"]


class TrainingError(ValueError):
    """The samples cannot train a personal model; the message says why (HTTP 422)."""


@dataclass
class PersonalResult:
    """A trained personal classifier and its figures.

    Attributes:
        classifier: the model (the base's poses and negatives, the child's where fitted).
        sources: per pose id, whether its components come from the child or the base.
        samples: the child's sample count per pose id.
        cross_validated: held-out figures of models trained like this one.
        base_on_held_out: the base model on the same held-out samples.
        kept_poses: the final model on the child's samples of the poses kept from the base
            (never trained on), when there are any.
        folds: the folds used.
        min_samples: the samples a pose needed to be fitted on the child.
    """

    classifier: PoseClassifier
    sources: dict[str, Source]
    samples: dict[str, int]
    cross_validated: Evaluation
    base_on_held_out: Evaluation
    kept_poses: Evaluation | None = None
    folds: int = DEFAULT_FOLDS
    min_samples: int = DEFAULT_MIN_SAMPLES
    fold_accuracy: list[float] = field(default_factory=list)

    def evaluation(self) -> dict[str, Any]:
        """The JSON stored in ``ClassifierModel.evaluation`` and returned by the API."""
        cv = self.cross_validated.to_dict()
        return {
            "accuracy": cv["accuracy"],
            "recall": cv["recall"],
            "labels": cv["labels"],
            "confusion": cv["confusion"],
            "n": cv["n"],
            "folds": self.folds,
            "fold_accuracy": [round(a, 4) for a in self.fold_accuracy],
            "min_samples": self.min_samples,
            "samples": self.samples,
            "sources": self.sources,
            "shipped_accuracy": round(self.base_on_held_out.accuracy, 4),
            "shipped": self.base_on_held_out.to_dict(),
            "kept_poses": self.kept_poses.to_dict() if self.kept_poses is not None else None,
        }


def compose(
    child: PoseClassifier, base: PoseClassifier, metadata: dict[str, Any] | None = None
) -> PoseClassifier:
    """The base model with the child's poses' mixtures and thresholds put in.

    Args:
        child: fitted on the child's skeletons of some poses (same feature kind as ``base``).
        base: the starting model (its negatives are kept).
        metadata: stored in the model.

    Raises:
        TrainingError: the two use different features.
    """
    if child.feature_kind != base.feature_kind:
        raise TrainingError(
            f"the child's model uses {child.feature_kind!r} features, the base {base.feature_kind!r}"
        )
    extra = tuple(p for p in child.pose_ids if p not in base.pose_ids)
    mixtures = {**base.mixtures, **{p: child.mixtures[p] for p in child.pose_ids}}
    # Calibrated on ~20 samples, a threshold is about the least typical one: a single odd
    # sample would make the pose accept anything (we measured e^-700). Floor it at twice
    # the base's most lenient threshold: never far more lenient than the shipped model.
    floor = THRESHOLD_FLOOR_FACTOR * min(base.thresholds.values())
    thresholds = {
        **base.thresholds,
        **{p: max(child.thresholds[p], floor) for p in child.pose_ids},
    }
    return PoseClassifier(
        pose_ids=base.pose_ids + extra,
        mixtures=mixtures,
        thresholds=thresholds,
        feature_kind=base.feature_kind,
        min_posterior=base.min_posterior,
        metadata=metadata,
        priors=base.priors,
    )


def _options(base: PoseClassifier, seed: int) -> FitOptions:
    # 20 skeletons of one child in 14 dimensions: the shipped floor on the spread (1e-3)
    # lets a pose's mixture hug its few samples and reject the child's next try; 3e-3
    # (about 5 % of a shoulder width) measured better on held-out samples.
    return FitOptions(
        feature_kind=base.feature_kind,
        min_posterior=base.min_posterior,
        seed=seed,
        reg_covar=PERSONAL_REG_COVAR,
    )


def fit_personal(
    data: dict[str, list[Skeleton]], base: PoseClassifier, options: FitOptions
) -> PoseClassifier:
    """Fit the poses in ``data`` on its skeletons and put them into ``base`` (no figures)."""
    poses = {label: sks for label, sks in data.items() if not is_negative(label)}
    if not poses:
        raise TrainingError("no pose to fit")
    child = fit_classifier(poses, options)
    return compose(child, base, child.metadata)


def train_personal(
    data: dict[str, list[Skeleton]],
    base: PoseClassifier,
    *,
    base_name: str,
    min_samples: int = DEFAULT_MIN_SAMPLES,
    folds: int = DEFAULT_FOLDS,
    seed: int = 0,
    metadata: dict[str, Any] | None = None,
) -> PersonalResult:
    """Train a child's classifier from their skeletons, starting from ``base``.

    CPU-bound (seconds): call it from a thread, never on the event loop.

    Args:
        data: the child's skeletons per pose id (``none`` labels are ignored: negatives
            come from the base).
        base: the model to start from (the shipped one).
        base_name: its name, kept in the model's metadata.
        min_samples: the samples a pose needs to be fitted on the child.
        folds: cross-validation folds (at most ``min_samples // 2``).
        seed: seeds the folds and the mixtures.
        metadata: more facts for the model file.

    Raises:
        TrainingError: ``min_samples`` too small, or no pose has enough samples.
    """
    if min_samples < MIN_SAMPLES_FLOOR:
        raise TrainingError(f"min_samples must be at least {MIN_SAMPLES_FLOOR}")
    folds = max(2, min(folds, min_samples // 2))
    counts = {label: len(sks) for label, sks in data.items() if not is_negative(label)}
    fitted = {label: data[label] for label, n in counts.items() if n >= min_samples}
    if not fitted:
        best = max(counts.values(), default=0)
        raise TrainingError(
            f"no pose has {min_samples} samples yet (the most any pose has is {best})"
        )
    options = _options(base, seed)
    sources: dict[str, Source] = dict.fromkeys(base.pose_ids, "shipped")
    sources.update(dict.fromkeys(fitted, "child"))
    try:
        cv = cross_validate(fitted, folds, options, fit=lambda d: fit_personal(d, base, options))
        clf = fit_personal(fitted, base, options)
    except ValueError as exc:  # e.g. skeletons without the joints the features need
        raise TrainingError(str(exc)) from exc
    assert cv.test is not None
    kept = {label: sks for label, sks in data.items() if label in counts and label not in fitted}
    info = dict(metadata or {})
    info["personal"] = {
        "base": base_name,
        "sources": sources,
        "samples": counts,
        "min_samples": min_samples,
        "training": clf.metadata.get("training"),
    }
    clf.metadata = info
    result = PersonalResult(
        classifier=clf,
        sources=sources,
        samples=counts,
        cross_validated=cv.test,
        base_on_held_out=evaluate_labelled(base, fitted),
        kept_poses=evaluate_labelled(clf, kept) if kept else None,
        folds=folds,
        min_samples=min_samples,
        fold_accuracy=list(cv.test_accuracy),
    )
    logger.info(
        "personal model: %s fitted on the child, CV accuracy %.3f (base %.3f)",
        sorted(fitted),
        result.cross_validated.accuracy,
        result.base_on_held_out.accuracy,
    )
    return result
