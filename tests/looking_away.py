"""Replay frames (OpenPose JSON) of a child who keeps looking away, for the replay camera."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

FPS = 15  # the replay camera's pace
# Nose and eyes (COCO-18): what turning away hides; the ears stay, as from behind.
FACE = (0, 14, 15)
BODY: dict[int, tuple[float, float]] = {
    0: (320, 100),
    1: (320, 150),
    2: (260, 150),
    3: (250, 230),
    4: (245, 300),
    5: (380, 150),
    6: (390, 230),
    7: (395, 300),
    8: (290, 300),
    9: (290, 390),
    10: (290, 470),
    11: (350, 300),
    12: (350, 390),
    13: (350, 470),
    14: (305, 90),
    15: (335, 90),
    16: (290, 95),
    17: (350, 95),
}


def frame(i: int, facing: bool) -> dict[str, Any]:
    """Frame ``i``: a child standing arms down, the face seen or turned away.

    A pixel of jitter, as every estimator gives: a perfectly still body is not a child.
    """
    keypoints: list[float] = []
    for joint in range(18):
        x, y = BODY[joint]
        jitter = ((i * 7 + joint * 3) % 5 - 2) * 0.5
        hidden = not facing and joint in FACE
        keypoints += [x + jitter, y - jitter, 0.0 if hidden else 0.9]
    return {"version": 1.3, "people": [{"pose_keypoints_2d": keypoints}]}


def write_frames(folder: Path, *, toward_s: float = 1.0, away_s: float = 3.0) -> Path:
    """One loop of the replay: ``toward_s`` facing the robot, then ``away_s`` looking away."""
    folder.mkdir(parents=True, exist_ok=True)
    toward = round(toward_s * FPS)
    for i in range(toward + round(away_s * FPS)):
        (folder / f"{i:03d}.json").write_text(json.dumps(frame(i, i < toward)), encoding="utf-8")
    return folder
