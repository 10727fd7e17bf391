#!/usr/bin/env python3
"""Convert the pose-classification-kit skeletons into OpenPose JSON folders for `comptine evaluate`.

The kit (../shared/data/pose-classification-kit, ArthurFDLR/pose-classification-kit, MIT)
stores one file per class: ``{"info": {...}, "data": [{"x": [25], "y": [25], "a": [25]}]}``,
BODY_25 coordinates already centred and scaled with y pointing *up*, a missing keypoint as
(0, 0) with confidence 0. Each entry becomes an image-like BODY_25 OpenPose JSON file (y
flipped, scaled to a 640x480 frame) so it goes through the normal skeleton-file path.

Layout written under OUT (never inside the repository; never train on it):

    OUT/<our pose id>/<KitClass>_NNNNN.json            (default)
    OUT/<KitClass>/<our pose id>/<KitClass>_NNNNN.json (--by-class: evaluate one class at a time)

Usage:
    python scripts/kit_to_openpose.py OUT [--kit DIR] [--classes main|extra|all] [--by-class]
"""

from __future__ import annotations

import argparse
import json
import logging
import sys
from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO_ROOT))

from server.paths import SHARED_DATA_DIR  # noqa: E402

logger = logging.getLogger("kit_to_openpose")

# Kit classes that match the rhyme's poses (issue 2): both hands up, and what must be `none`.
MAIN_CLASSES: dict[str, str] = {
    "Yoga_UpwardSalute": "hands_up",
    "Stand": "none",
    "T": "none",
    "Seated": "none",
}
# Informative extras: none of them is a pose of the rhyme.
EXTRA_CLASSES: dict[str, str] = {
    "Stand_LeftArmRaised": "none",
    "Stand_RightArmRaised": "none",
    "Traffic_AllStop": "none",
    "Traffic_FrontStop": "none",
    "MilitarySalute": "none",
}
# Pixels per kit unit, and where the kit's origin lands: a whole body fits a 640x480 frame.
SCALE = 320.0
CENTRE = (320.0, 240.0)


def kit_dir() -> Path:
    """The kit folder in the shared data."""
    return SHARED_DATA_DIR / "pose-classification-kit"


def entry_to_openpose(entry: dict[str, list[float]]) -> dict[str, object]:
    """One kit entry as a BODY_25 OpenPose JSON document in image-like pixels (y down).

    Raises:
        ValueError: when the entry does not hold 25 x, y and a values.
    """
    xs, ys, cs = entry["x"], entry["y"], entry["a"]
    if not (len(xs) == len(ys) == len(cs) == 25):
        raise ValueError("a kit entry needs 25 x, y and a values")
    flat: list[float] = []
    for x, y, c in zip(xs, ys, cs, strict=True):
        if c <= 0.0:
            flat += [0.0, 0.0, 0.0]
        else:
            flat += [round(CENTRE[0] + SCALE * x, 2), round(CENTRE[1] - SCALE * y, 2), round(c, 4)]
    return {"version": 1.3, "people": [{"pose_keypoints_2d": flat}]}


def convert(out: Path, classes: dict[str, str], *, kit: Path, by_class: bool) -> dict[str, int]:
    """Write the files; returns the count per kit class.

    Raises:
        FileNotFoundError: when a class file of the kit is missing.
    """
    counts: dict[str, int] = {}
    for kit_class, pose_id in classes.items():
        src = kit / f"{kit_class}_body.json"
        doc = json.loads(src.read_text(encoding="utf-8"))
        folder = (out / kit_class / pose_id) if by_class else (out / pose_id)
        folder.mkdir(parents=True, exist_ok=True)
        n = 0
        for i, entry in enumerate(doc["data"]):
            try:
                op = entry_to_openpose(entry)
            except (KeyError, TypeError, ValueError) as exc:
                logger.warning("%s entry %s skipped: %s", src.name, i, exc)
                continue
            (folder / f"{kit_class}_{i:05d}.json").write_text(json.dumps(op), encoding="utf-8")
            n += 1
        counts[kit_class] = n
        logger.info("%s: %s skeletons -> %s", kit_class, n, folder)
    return counts


def main(argv: list[str] | None = None) -> int:
    """Command-line entry point; returns the exit code."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument("out", type=Path, help="output folder (outside the repository)")
    parser.add_argument("--kit", type=Path, default=None, help="kit folder (default: shared data)")
    parser.add_argument("--classes", choices=["main", "extra", "all"], default="main")
    parser.add_argument("--by-class", action="store_true", help="one sub-folder per kit class")
    args = parser.parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(message)s", stream=sys.stderr)
    kit = args.kit or kit_dir()
    if not kit.is_dir():
        print(f"kit not found: {kit}", file=sys.stderr)
        return 1
    out = args.out.resolve()
    if out == REPO_ROOT or REPO_ROOT in out.parents:
        print(f"refusing to write real recordings inside the repository: {out}", file=sys.stderr)
        return 2
    classes = {
        "main": MAIN_CLASSES,
        "extra": EXTRA_CLASSES,
        "all": {**MAIN_CLASSES, **EXTRA_CLASSES},
    }[args.classes]
    try:
        convert(out, classes, kit=kit, by_class=args.by_class)
    except (OSError, ValueError, KeyError) as exc:
        print(f"conversion failed: {exc}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
