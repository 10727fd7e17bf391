"""Bodies of /api/poses: the library's poses."""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel

from server.library.gestures import Gesture


class PoseOut(BaseModel):
    """One pose of the library."""

    id: str
    labels: dict[str, str]
    kind: Literal["static", "movement"]
    mirror_ok: bool
    picture_url: str
    gesture: Gesture
