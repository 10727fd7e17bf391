"""Takes: one recording of one movement in one JSON file (docs/design.md, "Contracts").

``{"label", "fps", "width", "height", "keypoints": "COCO-18", "frames": [[x0, y0, c0, ...]
| null]}``; other fields (``subject``, ``dataset``, ``motion``, ...) are kept as they are.
A folder of takes is ``DIR/<label>/<take>.json`` (../shared/data/kinect-moves-dev).
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from server.jsonfile import read_json
from server.vision.openpose_json import skeleton_from_flat
from server.vision.skeleton import DEFAULT_CONFIDENCE_THRESHOLD, Skeleton


class TakeError(ValueError):
    """A file that is not a readable take; the message names the file and the field."""


@dataclass(frozen=True)
class Take:
    """One recorded movement.

    Attributes:
        path: the file it was read from.
        label: the movement it shows (``none``: none of the library's).
        fps: its frame rate.
        frames: one skeleton per frame, None where nobody was seen.
        info: the file's other fields (``subject``, ``dataset``, ``motion``, ...).
    """

    path: Path
    label: str
    fps: float
    frames: list[Skeleton | None]
    info: dict[str, Any] = field(default_factory=dict)

    @property
    def subject(self) -> str:
        """Who made it (dataset and subject when the file says; else the file's name)."""
        who = self.info.get("subject")
        if who is None:
            return self.path.stem
        return f"{self.info.get('dataset', '')}:{who}".lstrip(":")

    def timed(self) -> Iterator[tuple[float, Skeleton | None]]:
        """Each frame with its time from the first, seconds, at the take's own rate."""
        for i, sk in enumerate(self.frames):
            yield i / self.fps, sk


def is_take(doc: Any) -> bool:
    """Whether a parsed JSON document is a take (rather than OpenPose frames)."""
    return isinstance(doc, dict) and "frames" in doc and "people" not in doc


def parse_take(path: Path, doc: Any, threshold: float = DEFAULT_CONFIDENCE_THRESHOLD) -> Take:
    """A take from its parsed JSON.

    Raises:
        TakeError: a field is missing or wrong; the message names the file and the field.
    """
    if not isinstance(doc, dict):
        raise TakeError(f"{path}: a take is a JSON object, not {type(doc).__name__}")
    fps = doc.get("fps")
    if not isinstance(fps, int | float) or isinstance(fps, bool) or not 0 < fps <= 1000:
        raise TakeError(f"{path}: fps must be a number of frames per second, got {fps!r}")
    if not math.isfinite(float(fps)):
        raise TakeError(f"{path}: fps must be finite")
    label = doc.get("label", path.parent.name)
    if not isinstance(label, str) or not label:
        raise TakeError(f"{path}: label must be a non-empty string, got {label!r}")
    keypoints = doc.get("keypoints", "COCO-18")
    if keypoints not in ("COCO-18", "BODY_25"):
        raise TakeError(f"{path}: keypoints must be COCO-18 or BODY_25, got {keypoints!r}")
    raw = doc.get("frames")
    if not isinstance(raw, list) or not raw:
        raise TakeError(f"{path}: frames must be a non-empty list")
    frames: list[Skeleton | None] = []
    for i, values in enumerate(raw):
        if values is None:
            frames.append(None)
            continue
        if not isinstance(values, list) or not all(
            isinstance(v, int | float) and not isinstance(v, bool) for v in values
        ):
            raise TakeError(f"{path}: frames[{i}] must be a list of numbers or null")
        try:
            frames.append(skeleton_from_flat(values, threshold))
        except ValueError as exc:
            raise TakeError(f"{path}: frames[{i}]: {exc}") from exc
    info = {k: v for k, v in doc.items() if k not in ("frames", "label", "fps")}
    return Take(path, label, float(fps), frames, info)


def read_take(path: Path, threshold: float = DEFAULT_CONFIDENCE_THRESHOLD) -> Take:
    """Read one take file.

    Raises:
        TakeError: the file cannot be read, is not JSON or is not a take (names the file).
    """
    try:
        doc = read_json(path)
    except ValueError as exc:
        raise TakeError(f"{path}: {exc}") from exc
    return parse_take(path, doc, threshold)


def holds_takes(folder: Path) -> bool:
    """Whether ``folder`` is a folder of takes: its first JSON file under a label folder
    is a take."""
    for label_dir in sorted(p for p in folder.iterdir() if p.is_dir()):
        for path in sorted(label_dir.glob("*.json")):
            try:
                return is_take(read_json(path))
            except ValueError:
                return False
    return False


def read_takes(folder: Path) -> list[Take]:
    """Every take of ``DIR/<label>/<take>.json``, by label then file name.

    Raises:
        TakeError: one file is not a readable take (the message names it).
        FileNotFoundError: ``folder`` does not exist.
    """
    if not folder.is_dir():
        raise FileNotFoundError(f"{folder}: no such folder")
    takes = []
    for label_dir in sorted(p for p in folder.iterdir() if p.is_dir()):
        for path in sorted(label_dir.glob("*.json")):
            take = read_take(path)
            takes.append(Take(take.path, label_dir.name, take.fps, take.frames, take.info))
    return takes
