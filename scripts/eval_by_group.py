#!/usr/bin/env python3
"""Recall of a classifier on a labelled folder, broken down by a column of its index.csv.

The folder is laid out as for `comptine evaluate` (``DIR/<label>/*.json``) and holds an
``index.csv`` with a ``file`` column (relative to DIR), a ``label`` column and the columns
to group by (for ../shared/data/kinect-poses-dev: dataset, subject, group, motion).

Usage:
    python scripts/eval_by_group.py --data ../shared/data/kinect-poses-dev --by motion
    python scripts/eval_by_group.py --data DIR --by subject --model PATH --json

Each row: the group, the true label, how many files, the share given the true label, and
what the others were answered.
"""

from __future__ import annotations

import argparse
import csv
import json
import sys
from collections import Counter, defaultdict
from pathlib import Path
from typing import Any

REPO_ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO_ROOT))

from server.vision.openpose_json import read_openpose  # noqa: E402
from server.vision.recognition.classifier import load_classifier  # noqa: E402
from server.vision.skeleton import Skeleton  # noqa: E402


def breakdown(model: str, data: Path, by: str) -> list[dict[str, Any]]:
    """Per (group, true label): files, recall and the answers given.

    Raises:
        FileNotFoundError: no index.csv in ``data``.
        KeyError: ``by`` is not a column of the index.
    """
    with (data / "index.csv").open(encoding="utf-8", newline="") as f:
        rows = list(csv.DictReader(f))
    if rows and by not in rows[0]:
        raise KeyError(f"index.csv has no column {by!r} (columns: {', '.join(rows[0])})")
    clf = load_classifier(model)
    skeletons: list[Skeleton] = []
    kept: list[dict[str, str]] = []
    for row in rows:
        people = read_openpose(data / row["file"])
        if people:
            skeletons.append(people[0])
            kept.append(row)
    answers: dict[tuple[str, str], Counter[str]] = defaultdict(Counter)
    for row, verdict in zip(kept, clf.classify_many(skeletons), strict=True):
        answers[(row[by], row["label"])][verdict.label] += 1
    out = []
    for (group, label), counts in sorted(answers.items()):
        n = sum(counts.values())
        out.append(
            {
                by: group,
                "label": label,
                "n": n,
                "recall": round(counts[label] / n, 4),
                "answers": dict(counts.most_common()),
            }
        )
    return out


def main(argv: list[str] | None = None) -> int:
    """Print the breakdown (a table, or JSON lines with --json); returns the exit code."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--model", default="mains-en-lair", help="classifier NAME|PATH")
    parser.add_argument("--data", type=Path, required=True, metavar="DIR")
    parser.add_argument("--by", default="motion", help="index.csv column (default: motion)")
    parser.add_argument("--json", action="store_true", help="one JSON object per line")
    args = parser.parse_args(argv)
    try:
        rows = breakdown(args.model, args.data, args.by)
    except (OSError, KeyError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    width = max((len(str(row[args.by])) for row in rows), default=0) + 2
    for row in rows:
        if args.json:
            print(json.dumps(row, ensure_ascii=False))
        else:
            others = ", ".join(f"{k} {v}" for k, v in row["answers"].items() if k != row["label"])
            print(
                f"{row[args.by]:<{width}} {row['label']:<19} {row['n']:>4} "
                f"{100 * row['recall']:6.1f} %  {others}"
            )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
