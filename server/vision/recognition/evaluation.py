"""Evaluation of a pose classifier: accuracy, recall, confusion, cross-validation.

Beside the classifier, not in the command line: `comptine evaluate`, `comptine train`, the
personal training (server/personal) and scripts/build_classifier.py all measure through
these functions.
"""

from __future__ import annotations

import logging
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from server.vision.recognition.classifier import NONE_LABEL, PoseClassifier, coarse_label
from server.vision.recognition.training import FitOptions, fit_classifier
from server.vision.skeleton import Skeleton

logger = logging.getLogger(__name__)


# ----- metrics -------------------------------------------------------------------------
@dataclass
class Evaluation:
    """Accuracy, per-class recall and the confusion matrix (rows: truth, columns: answer)."""

    labels: list[str]
    confusion: list[list[int]]
    mirrored: int = 0

    @property
    def total(self) -> int:
        """Number of skeletons evaluated."""
        return int(np.sum(self.confusion))

    @property
    def accuracy(self) -> float:
        """Share of skeletons given their true label."""
        m = np.asarray(self.confusion)
        return float(np.trace(m) / m.sum()) if m.sum() else 0.0

    def recall(self) -> dict[str, float]:
        """Per true label, the share given that label."""
        m = np.asarray(self.confusion)
        return {lab: float(m[i, i] / m[i].sum()) for i, lab in enumerate(self.labels) if m[i].sum()}

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready figures."""
        return {
            "n": self.total,
            "accuracy": round(self.accuracy, 4),
            "recall": {k: round(v, 4) for k, v in self.recall().items()},
            "labels": self.labels,
            "confusion": self.confusion,
            "mirrored": self.mirrored,
        }


def evaluate_labelled(clf: PoseClassifier, data: dict[str, list[Skeleton]]) -> Evaluation:
    """Classify every skeleton (mirror counted) and compare with its label (families → none)."""
    truth: list[str] = []
    answers: list[str] = []
    mirrored = 0
    for label, skeletons in data.items():
        for res in clf.classify_many(skeletons):
            truth.append(coarse_label(label))
            answers.append(res.label)
            mirrored += res.mirrored
    order = [*clf.pose_ids, NONE_LABEL]
    labels = order + sorted(set(truth + answers) - set(order))
    index = {lab: i for i, lab in enumerate(labels)}
    m = np.zeros((len(labels), len(labels)), dtype=int)
    for t, a in zip(truth, answers, strict=True):
        m[index[t], index[a]] += 1
    return Evaluation(labels, m.tolist(), mirrored)


@dataclass
class CrossValidation:
    """Stratified k-fold figures, the way the study reports train and test accuracy."""

    folds: int
    train_accuracy: list[float] = field(default_factory=list)
    test_accuracy: list[float] = field(default_factory=list)
    test_pose_accuracy: list[float] = field(default_factory=list)
    test: Evaluation | None = None

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready figures (means and per fold)."""
        return {
            "folds": self.folds,
            "train_accuracy": round(float(np.mean(self.train_accuracy)), 4),
            "test_accuracy": round(float(np.mean(self.test_accuracy)), 4),
            "test_accuracy_std": round(float(np.std(self.test_accuracy)), 4),
            "test_pose_accuracy": round(float(np.mean(self.test_pose_accuracy)), 4),
            "train_accuracy_per_fold": [round(v, 4) for v in self.train_accuracy],
            "test_accuracy_per_fold": [round(v, 4) for v in self.test_accuracy],
            "test_pooled": self.test.to_dict() if self.test else None,
        }


def _subset(
    data: dict[str, list[Skeleton]], keys: list[tuple[str, int]]
) -> dict[str, list[Skeleton]]:
    out: dict[str, list[Skeleton]] = {}
    for label, i in keys:
        out.setdefault(label, []).append(data[label][i])
    return out


def _pose_accuracy(ev: Evaluation) -> float:
    m = np.asarray(ev.confusion)
    rows = [i for i, lab in enumerate(ev.labels) if lab != NONE_LABEL and m[i].sum()]
    total = m[rows].sum()
    return float(sum(m[i, i] for i in rows) / total) if total else 0.0


def cross_validate(
    data: dict[str, list[Skeleton]],
    folds: int,
    options: FitOptions,
    fit: Callable[[dict[str, list[Skeleton]]], PoseClassifier] | None = None,
) -> CrossValidation:
    """Stratified k-fold cross-validation (by label, negative families included).

    Args:
        data: skeletons per label.
        folds: the number of folds.
        options: fitting options (``seed`` also seeds the split).
        fit: trains a classifier on one fold's training part (default:
            :func:`fit_classifier` with ``options``; a personal model starts from a base).

    Raises:
        ValueError: for fewer than 2 folds or a class with fewer samples than folds.
    """
    from sklearn.model_selection import StratifiedKFold

    if folds < 2:
        raise ValueError("cross-validation needs at least 2 folds")
    keys = [(label, i) for label, sks in data.items() for i in range(len(sks))]
    y = [label for label, _ in keys]
    small = [lab for lab, sks in data.items() if len(sks) < folds]
    if small:
        raise ValueError(f"classes {small} have fewer skeletons than the {folds} folds")
    cv = CrossValidation(folds)
    tests: list[Evaluation] = []
    splitter = StratifiedKFold(n_splits=folds, shuffle=True, random_state=options.seed)
    for k, (tr, te) in enumerate(splitter.split(np.zeros(len(y)), y)):
        train = _subset(data, [keys[i] for i in tr])
        test = _subset(data, [keys[i] for i in te])
        clf = fit(train) if fit is not None else fit_classifier(train, options)
        ev_train, ev_test = evaluate_labelled(clf, train), evaluate_labelled(clf, test)
        cv.train_accuracy.append(ev_train.accuracy)
        cv.test_accuracy.append(ev_test.accuracy)
        cv.test_pose_accuracy.append(_pose_accuracy(ev_test))
        tests.append(ev_test)
        logger.info(
            "fold %s/%s: train %.4f test %.4f", k + 1, folds, ev_train.accuracy, ev_test.accuracy
        )
    labels = list(dict.fromkeys(lab for ev in tests for lab in ev.labels))
    pooled = sum((_align(ev, labels) for ev in tests), np.zeros((len(labels),) * 2, dtype=int))
    cv.test = Evaluation(labels, pooled.tolist())
    return cv


def _align(ev: Evaluation, labels: list[str]) -> NDArray[np.int64]:
    """The confusion matrix re-indexed to ``labels`` (a superset of ``ev.labels``)."""
    idx = [labels.index(lab) for lab in ev.labels]
    m = np.zeros((len(labels), len(labels)), dtype=np.int64)
    m[np.ix_(idx, idx)] = np.asarray(ev.confusion)
    return m
