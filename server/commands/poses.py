"""`comptine classify`, `comptine train` and `comptine evaluate` on OpenPose JSON files.

Files that cannot be read as skeletons are reported by name on stderr and skipped. With
``--json`` stdout holds only JSON objects, one per line.

Evaluation itself (:func:`evaluate_labelled`, :func:`cross_validate`) lives beside the
classifier in :mod:`server.vision.recognition.evaluation`.
"""

from __future__ import annotations

import argparse
import functools
import json
import logging
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

from server.commands.moves import TakesRefused, evaluate_moves
from server.personal.training import TrainingError, train_personal
from server.vision.openpose_json import SkeletonFileError, iter_json_files, read_openpose
from server.vision.recognition.classifier import (
    NONE_LABEL,
    ClassifierLoadError,
    PoseClassifier,
    is_negative,
    load_classifier,
)
from server.vision.recognition.evaluation import (
    CrossValidation,
    Evaluation,
    cross_validate,
    evaluate_labelled,
)
from server.vision.recognition.training import FitOptions, fit_classifier
from server.vision.skeleton import Skeleton
from server.vision.takes import holds_takes

logger = logging.getLogger(__name__)


def _warn(message: str) -> None:
    print(f"warning: {message}", file=sys.stderr)


def _emit(obj: dict[str, Any]) -> None:
    print(json.dumps(obj), flush=True)


def read_skeleton_file(path: Path) -> list[Skeleton] | None:
    """The skeletons of a file, or None (with a warning naming it) when it is unusable."""
    try:
        skeletons = read_openpose(path)
    except SkeletonFileError as exc:
        _warn(f"skipped {exc}")
        return None
    if not skeletons:
        _warn(f"skipped {path}: no person in the file")
        return None
    return skeletons


# ----- labelled folders ----------------------------------------------------------------
def label_of(path: Path, root: Path) -> str:
    """The label of a file under ``root``: its top folder; ``none/<kind>/`` is a family."""
    parts = path.relative_to(root).parts
    if len(parts) >= 3 and parts[0] == NONE_LABEL:
        return f"{NONE_LABEL}/{parts[1]}"
    return parts[0]


def load_labelled(root: Path) -> dict[str, list[Skeleton]]:
    """Skeletons per label from ``root/<label>/**/*.json`` (every person of every file).

    Raises:
        FileNotFoundError: when ``root`` is not a folder.
    """
    if not root.is_dir():
        raise FileNotFoundError(f"{root} is not a folder")
    data: dict[str, list[Skeleton]] = {}
    for path in iter_json_files([root]):
        if path.parent == root:
            _warn(f"skipped {path}: not in a <label>/ folder")
            continue
        skeletons = read_skeleton_file(path)
        if skeletons:
            data.setdefault(label_of(path, root), []).extend(skeletons)
    return data


def train_from_dir(
    data_dir: Path,
    out: Path,
    *,
    folds: int,
    options: FitOptions,
    metadata: dict[str, Any] | None = None,
) -> tuple[PoseClassifier, CrossValidation | None]:
    """What `comptine train` does: load, cross-validate, fit on everything, save.

    Args:
        data_dir: ``DIR/<pose_id>/*.json``; ``DIR/none/`` (or ``DIR/none/<kind>/``) negatives.
        out: where to write the model (JSON).
        folds: cross-validation folds (0 or 1: no cross-validation).
        options: fitting options.
        metadata: stored in the model file, with the cross-validation figures.

    Raises:
        FileNotFoundError: when ``data_dir`` is not a folder.
        ValueError: when the data cannot train a classifier.
    """
    data = load_labelled(data_dir)
    if not data:
        raise ValueError(f"no usable skeleton files under {data_dir}")
    cv = cross_validate(data, folds, options) if folds >= 2 else None
    info = dict(metadata or {})
    if cv is not None:
        info["cross_validation"] = {k: v for k, v in cv.to_dict().items() if k != "test_pooled"}
    clf = fit_classifier(data, options, info)
    clf.save(out)
    return clf, cv


# ----- commands ------------------------------------------------------------------------
class _Refused(Exception):
    """A command cannot go on: its message goes to stderr, ``code`` is the exit status."""

    def __init__(self, message: str, code: int) -> None:
        super().__init__(message)
        self.code = code


def _command(run: Callable[[argparse.Namespace], int]) -> Callable[[argparse.Namespace], int]:
    """``run``, with a refusal printed as ``error: ...`` and its code returned."""

    @functools.wraps(run)
    def command(args: argparse.Namespace) -> int:
        try:
            return run(args)
        except _Refused as exc:
            print(f"error: {exc}", file=sys.stderr)
            return exc.code

    return command


def _load(model: str) -> PoseClassifier:
    """The classifier ``model`` names (exit status 2 when it does not load)."""
    try:
        return load_classifier(model)
    except ClassifierLoadError as exc:
        raise _Refused(str(exc), 2) from exc


@_command
def classify(args: argparse.Namespace) -> int:
    """`comptine classify --model NAME|PATH INPUT... [--json]`."""
    clf = _load(args.model)
    seen = 0
    for path in iter_json_files(args.inputs):
        if not path.exists():
            _warn(f"skipped {path}: no such file")
            continue
        skeletons = read_skeleton_file(path)
        if skeletons is None:
            continue
        for person, res in enumerate(clf.classify_many(skeletons)):
            seen += 1
            if args.json:
                _emit(
                    {
                        "file": str(path),
                        "person": person,
                        "label": res.label,
                        "confidence": round(res.confidence, 4),
                        "mirrored": res.mirrored,
                        "scores": {k: round(v, 4) for k, v in res.scores.items()},
                    }
                )
            else:
                mirror = " (mirrored)" if res.mirrored else ""
                print(f"{path}\tperson {person}\t{res.label}\t{res.confidence:.2f}{mirror}")
    if seen == 0:
        raise _Refused("no skeleton could be read from the inputs", 1)
    return 0


@_command
def train(args: argparse.Namespace) -> int:
    """`comptine train --data DIR --out PATH [--folds K] [--seed S] [--base M] [--json]`."""
    if getattr(args, "base", None):
        return _train_from_base(args)
    options = FitOptions(seed=args.seed)
    try:
        clf, cv = train_from_dir(args.data, args.out, folds=args.folds, options=options)
    except (FileNotFoundError, ValueError) as exc:
        raise _Refused(str(exc), 1) from exc
    counts = clf.metadata["training"]["samples"]
    if args.json:
        _emit(
            {
                "model": str(args.out),
                "pose_ids": list(clf.pose_ids),
                "samples": counts,
                "components": clf.metadata["training"]["components"],
                "cross_validation": cv.to_dict() if cv else None,
            }
        )
        return 0
    negatives = sum(n for lab, n in counts.items() if is_negative(lab))
    print(
        f"trained {len(clf.pose_ids)} poses ({sum(counts.values()) - negatives} skeletons, {negatives} negatives)"
    )
    if cv is not None:
        d = cv.to_dict()
        print(
            f"{cv.folds}-fold cross-validation: train accuracy {100 * d['train_accuracy']:.2f} %, "
            f"test accuracy {100 * d['test_accuracy']:.2f} % (+/- {100 * d['test_accuracy_std']:.2f}), "
            f"test accuracy on poses only {100 * d['test_pose_accuracy']:.2f} %"
        )
        if cv.test is not None:
            _print_evaluation(cv.test, heading="pooled held-out folds")
    print(f"wrote {args.out}")
    return 0


def _train_from_base(args: argparse.Namespace) -> int:
    """`comptine train --base M`: what the personalise page's "Train" does, from a folder."""
    base = _load(args.base)
    try:
        data = load_labelled(args.data)
        result = train_personal(
            data,
            base,
            base_name=str(args.base),
            min_samples=args.min_samples,
            folds=args.folds,
            seed=args.seed,
        )
    except (FileNotFoundError, TrainingError) as exc:
        raise _Refused(str(exc), 1) from exc
    evaluation = result.evaluation()
    result.classifier.metadata["cross_validation"] = evaluation
    result.classifier.save(args.out)
    if args.json:
        _emit(
            {
                "model": str(args.out),
                "base": str(args.base),
                "pose_ids": list(result.classifier.pose_ids),
                "samples": result.samples,
                "sources": result.sources,
                "cross_validation": evaluation,
            }
        )
        return 0
    for pose_id, source in result.sources.items():
        n = result.samples.get(pose_id, 0)
        print(f"  {pose_id:<20} {n:>4} samples  from {'DIR' if source == 'child' else args.base}")
    print(
        f"{result.folds}-fold cross-validation on DIR: accuracy {100 * result.cross_validated.accuracy:.2f} %"
        f" (the base model on the same samples: {100 * result.base_on_held_out.accuracy:.2f} %)"
    )
    _print_evaluation(result.cross_validated, heading="pooled held-out folds")
    print(f"wrote {args.out}")
    return 0


@_command
def evaluate(args: argparse.Namespace) -> int:
    """`comptine evaluate --model NAME|PATH --data DIR [--json]`: a folder of skeleton
    files by pose, or of movement takes (server/commands/moves.py)."""
    clf = _load(args.model)
    if args.data.is_dir() and holds_takes(args.data):
        try:
            return evaluate_moves(args, clf)
        except TakesRefused as exc:
            raise _Refused(str(exc), 1) from exc
    try:
        data = load_labelled(args.data)
    except FileNotFoundError as exc:
        raise _Refused(str(exc), 1) from exc
    if not data:
        raise _Refused(f"no usable skeleton files under {args.data}", 1)
    ev = evaluate_labelled(clf, data)
    if args.json:
        _emit({"model": str(args.model), "data": str(args.data), **ev.to_dict()})
    else:
        _print_evaluation(ev, heading=f"{args.model} on {args.data}")
    return 0


def _print_evaluation(ev: Evaluation, heading: str) -> None:
    print(f"{heading}: {ev.total} skeletons, accuracy {100 * ev.accuracy:.2f} %")
    for label, r in ev.recall().items():
        print(f"  recall {label:<20} {100 * r:6.2f} %")
    width = max(len(lab) for lab in ev.labels) + 1
    print("confusion (rows: truth, columns: answer)")
    print(" " * width + " ".join(f"{lab[:8]:>8}" for lab in ev.labels))
    for lab, row in zip(ev.labels, ev.confusion, strict=True):
        if sum(row):
            print(f"{lab:<{width}}" + " ".join(f"{v:>8}" for v in row))
