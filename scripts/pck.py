"""PCK@0.2 of the pose estimator for shoulders, elbows and wrists on real photos.

Reads the ground truth in ../shared/data/keypoints-gt (see its README): COCO-17
(``coco/test_coco.json``, ``ochuman/test_ochuman.json``), MPII (``mpii/test_mpii.json``),
CrowdPose and AI Challenger (14 joints). Top-down protocol, as in the standard evaluation of
single-person estimators: for each ground-truth person the estimator is reset and run on that
person's box (enlarged 1.25x, clipped to the image); the detector then finds the person in the
crop and the landmark model places the joints.

A joint is correct when the predicted point lies within 0.2 x torso of the ground truth.
Torso = the distance between the right shoulder and the left hip (the torso diameter of
Sapp & Taskar's FLIC protocol), or between the left shoulder and the right hip when one of
those is unlabelled; people with neither pair are skipped. The predicted location is used
whatever its confidence (as PCK does); a person the estimator misses counts every labelled
joint as wrong. Unlabelled joints (v = 0) are not scored.

``--max-side N`` (or ``--scale F``) first shrinks each photo (area averaging, as a camera's
lower resolution bins pixels) so that its longer side is at most N pixels, with the
ground truth and the person's box scaled alike: ``--max-side 320`` puts a 640x480 photo at
the robot camera's default 320x240 (server/vision/cameras/naoqi/source.py).

Usage: .venv/bin/python scripts/pck.py [--data DIR] [--alpha 0.2] [--max-side N | --scale F]
[--json]
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import cv2
import numpy as np
from numpy.typing import NDArray

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO))

from server.paths import SHARED_DATA_DIR  # noqa: E402
from server.vision.estimation.estimator import PoseEstimator  # noqa: E402
from server.vision.estimation.estimators import load_estimator  # noqa: E402
from server.vision.skeleton import Joint  # noqa: E402

EVAL_JOINTS = {
    "right_shoulder": Joint.RIGHT_SHOULDER,
    "left_shoulder": Joint.LEFT_SHOULDER,
    "right_elbow": Joint.RIGHT_ELBOW,
    "left_elbow": Joint.LEFT_ELBOW,
    "right_wrist": Joint.RIGHT_WRIST,
    "left_wrist": Joint.LEFT_WRIST,
}
TORSO_JOINTS = ("right_shoulder", "left_shoulder", "right_hip", "left_hip")
# A child 1.5-2 m from Pepper's top camera (about 55 degrees wide) at 320x240 has shoulder
# joints about 35-45 px apart: people this size and larger are the clinic's case.
SMALL_PX = 32

# Ground-truth layouts: joint name -> index in that dataset's keypoint list.
COCO17 = {
    "right_shoulder": 6, "left_shoulder": 5, "right_elbow": 8, "left_elbow": 7,
    "right_wrist": 10, "left_wrist": 9, "right_hip": 12, "left_hip": 11,
}  # fmt: skip
CROWDPOSE14 = {
    "left_shoulder": 0, "right_shoulder": 1, "left_elbow": 2, "right_elbow": 3,
    "left_wrist": 4, "right_wrist": 5, "left_hip": 6, "right_hip": 7,
}  # fmt: skip
AIC14 = {
    "right_shoulder": 0, "right_elbow": 1, "right_wrist": 2, "left_shoulder": 3,
    "left_elbow": 4, "left_wrist": 5, "right_hip": 6, "left_hip": 9,
}  # fmt: skip
MPII16 = {
    "right_hip": 2, "left_hip": 3, "right_wrist": 10, "right_elbow": 11,
    "right_shoulder": 12, "left_shoulder": 13, "left_elbow": 14, "left_wrist": 15,
}  # fmt: skip


@dataclass
class Person:
    dataset: str
    image: Path
    box: tuple[float, float, float, float]  # x, y, w, h
    joints: dict[str, tuple[float, float]]  # labelled joints only


def _coco_style(folder: Path, name: str, layout: dict[str, int]) -> Iterator[Person]:
    data = json.loads((folder / name).read_text())
    files = {img["id"]: folder / img["file_name"] for img in data["images"]}
    for ann in data["annotations"]:
        kp = np.asarray(ann["keypoints"], np.float64).reshape(-1, 3)
        joints = {j: (kp[i, 0], kp[i, 1]) for j, i in layout.items() if kp[i, 2] > 0}
        x, y, w, h = (float(v) for v in ann["bbox"])
        yield Person(folder.name, files[ann["image_id"]], (x, y, w, h), joints)


def _mpii(folder: Path) -> Iterator[Person]:
    for rec in json.loads((folder / "test_mpii.json").read_text()):
        pts = np.asarray(rec["joints"], np.float64)
        vis = np.asarray(rec["joints_vis"])
        joints = {j: (pts[i, 0], pts[i, 1]) for j, i in MPII16.items() if vis[i] > 0}
        # MPII's person scale is the person's height / 200 around a body centre.
        side = float(rec["scale"]) * 200.0
        cx, cy = (float(v) for v in rec["center"])
        yield Person(
            "mpii", folder / rec["image"], (cx - side / 2, cy - side / 2, side, side), joints
        )


def load_people(root: Path) -> list[Person]:
    people: list[Person] = []
    sources = [
        ("coco", "test_coco.json", COCO17),
        ("ochuman", "test_ochuman.json", COCO17),
        ("crowdpose", "test_crowdpose.json", CROWDPOSE14),
        ("aic", "test_aic.json", AIC14),
    ]
    for folder, name, layout in sources:
        if (root / folder / name).is_file():
            people.extend(_coco_style(root / folder, name, layout))
    if (root / "mpii" / "test_mpii.json").is_file():
        people.extend(_mpii(root / "mpii"))
    return people


def torso_size(joints: dict[str, tuple[float, float]]) -> float | None:
    for a, b in (("right_shoulder", "left_hip"), ("left_shoulder", "right_hip")):
        if a in joints and b in joints:
            d = math.dist(joints[a], joints[b])
            if d > 0:
                return d
    return None


def predict(
    estimator: PoseEstimator, image: NDArray[np.uint8], box: tuple[float, float, float, float]
) -> NDArray[np.float32] | None:
    """COCO-18 (x, y, c) of the person in ``box`` (top-down), in image pixels."""
    x, y, w, h = box
    cx, cy = x + w / 2, y + h / 2
    w, h = w * 1.25, h * 1.25
    x0, y0 = max(0, int(cx - w / 2)), max(0, int(cy - h / 2))
    x1, y1 = min(image.shape[1], int(cx + w / 2)), min(image.shape[0], int(cy + h / 2))
    if x1 - x0 < 8 or y1 - y0 < 8:
        return None
    estimator.reset()
    people = estimator.estimate(np.ascontiguousarray(image[y0:y1, x0:x1]))
    if not people:
        return None
    kp = people[0].keypoints.copy()
    kp[:, 0] += x0
    kp[:, 1] += y0
    return kp


def shrink_factor(width: int, height: int, max_side: int | None, scale: float | None) -> float:
    """The factor (<= 1) an image of ``width`` x ``height`` is shrunk by."""
    if scale is not None:
        return min(1.0, scale)
    if max_side is not None:
        return min(1.0, max_side / max(width, height))
    return 1.0


def shrink(image: NDArray[np.uint8], factor: float) -> NDArray[np.uint8]:
    """The image scaled by ``factor`` (area averaging); itself when the factor is 1."""
    if factor >= 1.0:
        return image
    h, w = image.shape[:2]
    size = (max(1, round(w * factor)), max(1, round(h * factor)))
    return np.asarray(cv2.resize(image, size, interpolation=cv2.INTER_AREA), np.uint8)


def scaled(person: Person, factor: float) -> Person:
    """The person's box and ground truth in an image shrunk by ``factor``."""
    x, y, w, h = person.box
    box = (x * factor, y * factor, w * factor, h * factor)
    joints = {j: (px * factor, py * factor) for j, (px, py) in person.joints.items()}
    return Person(person.dataset, person.image, box, joints)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", type=Path, default=SHARED_DATA_DIR / "keypoints-gt")
    parser.add_argument("--alpha", type=float, default=0.2)
    size = parser.add_mutually_exclusive_group()
    size.add_argument(
        "--max-side", type=int, help="shrink each photo to at most N pixels on its longer side"
    )
    size.add_argument("--scale", type=float, help="shrink each photo by this factor (<= 1)")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    if (args.max_side is not None and args.max_side < 16) or (
        args.scale is not None and not 0 < args.scale <= 1
    ):
        parser.error("--max-side must be at least 16 and --scale in (0, 1]")
    people = load_people(args.data)
    if not people:
        print(f"no ground truth found under {args.data}", file=sys.stderr)
        return 1
    estimator = load_estimator()
    hits: dict[str, list[bool]] = {j: [] for j in EVAL_JOINTS}
    per_dataset: dict[str, list[bool]] = {}
    per_size: dict[str, list[bool]] = {}
    scored = missed = skipped = 0
    images: dict[Path, tuple[NDArray[np.uint8], float]] = {}
    sizes: list[tuple[int, int]] = []
    shoulders_px: list[float] = []
    for person in people:
        if torso_size(person.joints) is None or not any(j in person.joints for j in EVAL_JOINTS):
            skipped += 1
            continue
        if person.image not in images:
            img = cv2.imread(str(person.image))
            if img is None:
                print(f"cannot read {person.image}", file=sys.stderr)
                skipped += 1
                continue
            factor = shrink_factor(img.shape[1], img.shape[0], args.max_side, args.scale)
            small = shrink(np.asarray(img, np.uint8), factor)
            images[person.image] = (small, factor)
            sizes.append((small.shape[1], small.shape[0]))
        image, factor = images[person.image]
        person = scaled(person, factor)
        torso = torso_size(person.joints)
        assert torso is not None
        if "right_shoulder" in person.joints and "left_shoulder" in person.joints:
            shoulders_px.append(
                math.dist(person.joints["right_shoulder"], person.joints["left_shoulder"])
            )
        kp = predict(estimator, image, person.box)
        width = (
            math.dist(person.joints["right_shoulder"], person.joints["left_shoulder"])
            if "right_shoulder" in person.joints and "left_shoulder" in person.joints
            else None
        )
        bucket = (
            "shoulders unlabelled"
            if width is None
            else f"shoulders < {SMALL_PX} px"
            if width < SMALL_PX
            else f"shoulders >= {SMALL_PX} px"
        )
        scored += 1
        missed += kp is None
        for name, joint in EVAL_JOINTS.items():
            if name not in person.joints:
                continue
            ok = (
                kp is not None
                and math.dist(kp[joint, :2], person.joints[name]) <= args.alpha * torso
            )
            hits[name].append(bool(ok))
            per_dataset.setdefault(person.dataset, []).append(bool(ok))
            per_size.setdefault(bucket, []).append(bool(ok))
    all_hits = [h for v in hits.values() for h in v]
    result: dict[str, Any] = {
        "metric": f"PCK@{args.alpha} (torso = right shoulder to left hip)",
        "images": {
            "n": len(sizes),
            "max_side": args.max_side,
            "scale": args.scale,
            "median_size": [
                int(np.median([w for w, _ in sizes])),
                int(np.median([h for _, h in sizes])),
            ]
            if sizes
            else None,
            "median_shoulder_px": round(float(np.median(shoulders_px)), 1)
            if shoulders_px
            else None,
        },
        "people_scored": scored,
        "people_missed": missed,
        "people_skipped": skipped,
        "per_joint": {
            j: {"pck": round(float(np.mean(v)), 3) if v else None, "n": len(v)}
            for j, v in hits.items()
        },
        "per_dataset": {
            d: {"pck": round(float(np.mean(v)), 3), "n": len(v)}
            for d, v in sorted(per_dataset.items())
        },
        "per_person_size": {
            d: {"pck": round(float(np.mean(v)), 3), "n": len(v)}
            for d, v in sorted(per_size.items())
        },
        "overall": {
            "pck": round(float(np.mean(all_hits)), 3) if all_hits else None,
            "n": len(all_hits),
        },
    }
    if args.json:
        print(json.dumps(result))
        return 0
    print(f"{result['metric']} on {args.data}")
    info = result["images"]
    print(
        f"images {info['n']}, median size {info['median_size']}, median shoulder width "
        f"{info['median_shoulder_px']} px"
        + (f" (shrunk: max side {args.max_side})" if args.max_side else "")
        + (f" (shrunk: scale {args.scale})" if args.scale else "")
    )
    print(
        f"people scored {scored} (estimator found no one in {missed}), skipped {skipped} (no torso)"
    )
    for j, r in result["per_joint"].items():
        print(f"  {j:<15} {r['pck'] if r['pck'] is not None else 'n/a':>6}  (n={r['n']})")
    for d, r in result["per_dataset"].items():
        print(f"  [{d}] {r['pck']:.3f} (n={r['n']})")
    for d, r in result["per_person_size"].items():
        print(f"  [{d}] {r['pck']:.3f} (n={r['n']})")
    print(f"  overall         {result['overall']['pck']:>6}  (n={result['overall']['n']})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
