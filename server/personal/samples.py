"""A child's recorded pose samples: store, list, count, delete, export as OpenPose JSON.

Each sample is one confirmed skeleton (COCO-18 OpenPose JSON, never an image) of a child
doing a pose. The export is the layout `comptine train` reads: ``DIR/<pose_id>/<n>.json``.
"""

from __future__ import annotations

import io
import json
import logging
import zipfile
from dataclasses import dataclass, fields
from datetime import datetime
from pathlib import Path
from typing import Any

from server.store import samples as rows
from server.store.engine import SessionFactory
from server.store.models import PoseSample
from server.vision.openpose_json import parse_openpose, to_openpose, write_openpose
from server.vision.skeleton import Skeleton

logger = logging.getLogger(__name__)

# The study trained on 20 samples per pose: the capture page aims for as many.
TARGET_PER_POSE = 20


@dataclass(frozen=True)
class Sample:
    """One stored sample.

    Attributes:
        id: its row id.
        child_id: whose it is.
        pose_id: the pose the child was asked to do.
        skeleton: the OpenPose JSON document (one person).
        confirmed_by: who kept it.
        session_id: the game session it was captured in, if any.
        captured_at: when (UTC).
    """

    id: int
    child_id: int
    pose_id: str
    skeleton: dict[str, Any]
    confirmed_by: str | None
    session_id: str | None
    captured_at: datetime

    def to_skeleton(self) -> Skeleton:
        """The stored skeleton."""
        return parse_openpose(self.skeleton)[0]


def _sample(row: PoseSample) -> Sample:
    # A sample's fields are its row's columns, name for name.
    return Sample(**{f.name: getattr(row, f.name) for f in fields(Sample)})


def skeleton_document(sk: Skeleton) -> dict[str, Any]:
    """The OpenPose JSON document (one person) stored for a skeleton."""
    return to_openpose([sk])


def parse_sample_document(doc: Any) -> Skeleton:
    """The one skeleton of an OpenPose JSON document sent as a sample.

    Raises:
        ValueError: not an OpenPose document, or not exactly one person in it.
    """
    skeletons = parse_openpose(doc)
    if len(skeletons) != 1:
        raise ValueError(f"a sample holds exactly one person, this one holds {len(skeletons)}")
    return skeletons[0]


def record_sample(
    sessions: SessionFactory,
    child_id: int,
    pose_id: str,
    skeleton: Skeleton,
    *,
    confirmed_by: str | None = None,
    session_id: str | None = None,
) -> Sample:
    """Store one confirmed sample.

    Args:
        sessions: the store's session factory.
        child_id: an existing child's id.
        pose_id: the pose it shows.
        skeleton: what the camera saw.
        confirmed_by: who kept it (the therapist).
        session_id: the game session it was captured in, if any.
    """
    row = rows.insert_sample(
        sessions,
        child_id,
        pose_id,
        skeleton_document(skeleton),
        confirmed_by=confirmed_by,
        session_id=session_id,
    )
    sample = _sample(row)
    logger.info("child %s: sample %s of %s stored", child_id, sample.id, pose_id)
    return sample


def list_samples(sessions: SessionFactory, child_id: int) -> list[Sample]:
    """The child's samples, oldest first."""
    return [_sample(row) for row in rows.child_samples(sessions, child_id)]


def count_by_pose(samples: list[Sample]) -> dict[str, int]:
    """Number of samples per pose id, in the order the poses first appear."""
    counts: dict[str, int] = {}
    for s in samples:
        counts[s.pose_id] = counts.get(s.pose_id, 0) + 1
    return counts


def delete_sample(sessions: SessionFactory, child_id: int, sample_id: int) -> bool:
    """Delete one of the child's samples; False when the child has no such sample."""
    if not rows.delete_sample(sessions, child_id, sample_id):
        return False
    logger.info("child %s: sample %s deleted", child_id, sample_id)
    return True


def training_data(samples: list[Sample]) -> dict[str, list[Skeleton]]:
    """Skeletons per pose id, the shape :func:`server.personal.training.train_personal` takes."""
    data: dict[str, list[Skeleton]] = {}
    for s in samples:
        data.setdefault(s.pose_id, []).append(s.to_skeleton())
    return data


def export_dir(samples: list[Sample], root: Path) -> int:
    """Write ``root/<pose_id>/<n>.json`` (COCO-18 OpenPose JSON); returns the file count."""
    n = 0
    for pose_id, skeletons in training_data(samples).items():
        folder = root / pose_id
        folder.mkdir(parents=True, exist_ok=True)
        for i, sk in enumerate(skeletons, start=1):
            write_openpose(folder / f"{i:03d}.json", [sk])
            n += 1
    return n


def export_zip(samples: list[Sample]) -> bytes:
    """The same layout as :func:`export_dir`, as the bytes of a zip archive."""
    buf = io.BytesIO()
    numbers: dict[str, int] = {}
    with zipfile.ZipFile(buf, "w", zipfile.ZIP_DEFLATED) as archive:
        for s in samples:
            numbers[s.pose_id] = numbers.get(s.pose_id, 0) + 1
            doc = skeleton_document(s.to_skeleton())
            archive.writestr(f"{s.pose_id}/{numbers[s.pose_id]:03d}.json", json.dumps(doc))
    return buf.getvalue()
