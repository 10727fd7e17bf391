"""Bodies of /api/poses: the library's poses."""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, ConfigDict, Field

from server.library.gestures import Gesture


class PoseOut(BaseModel):
    """One pose of the library (read from its :class:`~server.library.poses.Pose`)."""

    model_config = ConfigDict(from_attributes=True)

    id: str
    labels: dict[str, str]
    kind: Literal["static", "movement"]
    mirror_ok: bool
    picture_url: str = Field(validation_alias="pictogram")
    gesture: Gesture
