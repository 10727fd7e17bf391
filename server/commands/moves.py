"""`comptine evaluate` on a folder of takes (``DIR/<label>/<take>.json``): how the game would
judge each recorded movement (server/vision/recognition/move_evaluation.py).

Every take is played from its first frame through the game's recogniser (the static
classifier given by ``--model`` and every movement recogniser), for the default response
window, hold time and confidence threshold of a session (server/game/session/settings.py).
"""

from __future__ import annotations

import argparse
import functools
import json
import os
from typing import Any

from server.game.session.settings import SessionSettings
from server.vision.recognition.classifier import PoseClassifier
from server.vision.recognition.move_evaluation import MoveEvaluation, evaluate_takes
from server.vision.recognition.recogniser import Recogniser
from server.vision.takes import TakeError, read_takes


class TakesRefused(Exception):
    """The takes cannot be evaluated; the message says why (names the file)."""


def evaluate_moves(args: argparse.Namespace, classifier: PoseClassifier) -> int:
    """Evaluate the takes under ``args.data``; print the figures (one JSON object with
    ``--json``)."""
    try:
        takes = read_takes(args.data)
    except (TakeError, FileNotFoundError) as exc:
        raise TakesRefused(str(exc)) from exc
    if not takes:
        raise TakesRefused(f"no take under {args.data}")
    window_s, hold_s, threshold = (
        float(SessionSettings.model_fields[name].default)
        for name in ("response_window_s", "hold_s", "confidence_threshold")
    )
    ev = evaluate_takes(
        functools.partial(Recogniser, classifier),
        takes,
        window_s=window_s,
        hold_s=hold_s,
        threshold=threshold,
        # Each take is judged alone: the cores share them.
        workers=len(os.sched_getaffinity(0)),
    )
    figures: dict[str, Any] = {
        "model": str(args.model),
        "data": str(args.data),
        "response_window_s": window_s,
        "hold_s": hold_s,
        "threshold": threshold,
        **ev.to_dict(),
    }
    if args.json:
        print(json.dumps(figures), flush=True)
    else:
        _print(ev, figures)
    return 0


def _print(ev: MoveEvaluation, figures: dict[str, Any]) -> None:
    print(
        f"{figures['model']} on {figures['data']}: {figures['takes']} takes, each judged for "
        f"{figures['response_window_s']:g} s from its first frame"
    )
    per_subject = figures["per_subject"]
    print(f"  {'movement':<15} {'takes':>5} {'recall':>7} {'worst':>7} {'false':>7} {'worst':>7}")
    for label, move in figures["moves"].items():
        subjects = [s[label] for s in per_subject.values() if label in s]
        recalls = [s["recall"] for s in subjects if s["recall"] is not None]
        falses = [s["false_accept"] for s in subjects if s["false_accept"] is not None]
        worst_recall = min(recalls, default=0.0)
        worst_false = max(falses, default=0.0)
        print(
            f"  {label:<15} {move['takes']:>5} {move['recall']:>7.3f} {worst_recall:>7.3f}"
            f" {move['false_accept']:>7.3f} {worst_false:>7.3f}"
        )
    labels, m = ev.confusion()
    width = max(len(lab) for lab in labels) + 1
    print("confusion over takes (rows: the take's label, columns: the game's answer)")
    print(" " * width + " ".join(f"{lab[:7]:>7}" for lab in labels))
    for lab, row in zip(labels, m, strict=True):
        if sum(row):
            print(f"{lab:<{width}}" + " ".join(f"{v:>7}" for v in row))
