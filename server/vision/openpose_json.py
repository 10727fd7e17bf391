"""Skeleton files in OpenPose's ``--write_json`` format: read COCO-18 and BODY_25, write COCO-18.

``{"version": 1.3, "people": [{"pose_keypoints_2d": [x0, y0, c0, x1, ...]}]}``. OpenPose
writes a joint it did not find as (0, 0, 0); that becomes a missing joint here.
"""

from __future__ import annotations

import json
from collections.abc import Iterable, Iterator
from pathlib import Path
from typing import Any

import numpy as np

from server.jsonfile import read_json
from server.vision.skeleton import DEFAULT_CONFIDENCE_THRESHOLD, NUM_JOINTS, Skeleton

# BODY_25 index for each COCO-18 joint (BODY_25 adds MidHip at 8 and six foot points).
BODY25_TO_COCO18: tuple[int, ...] = (0, 1, 2, 3, 4, 5, 6, 7, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18)


class SkeletonFileError(ValueError):
    """A file that is not a readable OpenPose JSON skeleton; the message names the file."""


def skeleton_from_flat(
    values: list[float] | tuple[float, ...],
    threshold: float = DEFAULT_CONFIDENCE_THRESHOLD,
) -> Skeleton:
    """Turn a flat ``pose_keypoints_2d`` list (18 or 25 joints) into a COCO-18 skeleton.

    Raises:
        ValueError: when the list holds neither 18*3 nor 25*3 numbers.
    """
    arr = np.asarray(values, dtype=np.float32)
    if arr.size == NUM_JOINTS * 3:
        kp = arr.reshape(NUM_JOINTS, 3)
    elif arr.size == 25 * 3:
        kp = arr.reshape(25, 3)[list(BODY25_TO_COCO18)]
    else:
        raise ValueError(
            f"pose_keypoints_2d has {arr.size} numbers, expected 54 (COCO-18) or 75 (BODY_25)"
        )
    if not np.isfinite(kp).all():
        raise ValueError("pose_keypoints_2d holds a non-finite number")
    return Skeleton.from_array(kp, threshold)


def parse_openpose(doc: Any, threshold: float = DEFAULT_CONFIDENCE_THRESHOLD) -> list[Skeleton]:
    """The skeletons of every person in an already-decoded OpenPose JSON document.

    Raises:
        ValueError: when the document does not have the OpenPose shape.
    """
    if not isinstance(doc, dict) or not isinstance(doc.get("people"), list):
        raise ValueError('not an OpenPose JSON document (no "people" list)')
    skeletons = []
    for i, person in enumerate(doc["people"]):
        if not isinstance(person, dict) or not isinstance(person.get("pose_keypoints_2d"), list):
            raise ValueError(f'people[{i}] has no "pose_keypoints_2d" list')
        try:
            skeletons.append(skeleton_from_flat(person["pose_keypoints_2d"], threshold))
        except (TypeError, ValueError) as exc:
            raise ValueError(f"people[{i}]: {exc}") from exc
    return skeletons


def read_openpose(path: Path, threshold: float = DEFAULT_CONFIDENCE_THRESHOLD) -> list[Skeleton]:
    """Read every person of one OpenPose JSON file.

    Raises:
        SkeletonFileError: the file cannot be read, is not JSON, or is not a skeleton file.
    """
    try:
        return parse_openpose(read_json(path), threshold)
    except ValueError as exc:
        raise SkeletonFileError(f"{path}: {exc}") from exc


def to_openpose(skeletons: Iterable[Skeleton]) -> dict[str, Any]:
    """An OpenPose JSON document (COCO-18) for these skeletons; missing joints are (0, 0, 0)."""
    people = []
    for sk in skeletons:
        kp = sk.keypoints.astype(np.float64).copy()
        kp[~sk.present] = 0.0
        people.append({"pose_keypoints_2d": [round(float(v), 3) for v in kp.ravel()]})
    return {"version": 1.3, "people": people}


def write_openpose(path: Path, skeletons: Iterable[Skeleton]) -> None:
    """Write skeletons to ``path`` as COCO-18 OpenPose JSON."""
    path.write_text(json.dumps(to_openpose(skeletons)), encoding="utf-8")


def iter_json_files(inputs: Iterable[Path]) -> Iterator[Path]:
    """Expand files and folders (recursively, sorted) into the JSON files they hold."""
    for item in inputs:
        if item.is_dir():
            yield from sorted(p for p in item.rglob("*.json") if p.is_file())
        else:
            yield item
