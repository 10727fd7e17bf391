"""Bodies of a child's personalisation: samples captured, classifiers trained, poses asked for."""

from __future__ import annotations

from datetime import datetime
from typing import Any

from pydantic import BaseModel, ConfigDict, Field

from server.personal.training import (
    DEFAULT_FOLDS,
    DEFAULT_MIN_SAMPLES,
    MIN_SAMPLES_FLOOR,
)


class PoseRequest(BaseModel):
    """A pose to capture or to ask the child for."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)

    pose_id: str = Field(min_length=1, max_length=40)


class SampleCreate(BaseModel):
    """A capture the therapist keeps."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)

    pose_id: str = Field(min_length=1, max_length=40)
    skeleton: dict[str, Any] = Field(description="OpenPose JSON, one person (what capture gave)")
    confirmed_by: str | None = Field(
        default=None,
        max_length=120,
        description="ignored: the sample names the logged-in therapist who kept it",
    )


class Capture(BaseModel):
    """What the camera sees now, not stored: POST it to .../samples to keep it."""

    pose_id: str
    skeleton: dict[str, Any] = Field(description="OpenPose JSON (COCO-18), one person")
    joints: dict[str, list[float] | None] = Field(description="joint name -> [x, y, confidence]")


class SampleView(BaseModel):
    """One stored sample."""

    id: int
    pose_id: str
    confirmed_by: str | None
    captured_at: datetime
    joints: dict[str, list[float] | None]


class SampleList(BaseModel):
    """A child's samples and how many each pose has."""

    target: int = Field(description="samples per pose the capture aims for (the study's 20)")
    min_samples: int = Field(description="samples a pose needs to be trained on the child")
    counts: dict[str, int]
    samples: list[SampleView]


class TrainRequest(BaseModel):
    """How to train (everything optional)."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)

    name: str | None = Field(default=None, min_length=1, max_length=80)
    min_samples: int = Field(default=DEFAULT_MIN_SAMPLES, ge=MIN_SAMPLES_FLOOR, le=1000)
    folds: int = Field(default=DEFAULT_FOLDS, ge=2, le=10)
    seed: int = Field(
        default=0, ge=0, le=2**32 - 1, description="seeds the folds (numpy takes 32 bits)"
    )


class ModelView(BaseModel):
    """A stored classifier of the child."""

    id: int
    name: str
    active: bool
    in_use: bool = Field(description="the camera recognises with it right now")
    pose_ids: list[str]
    created_at: datetime
    evaluation: dict[str, Any]


class ModelList(BaseModel):
    """The child's classifiers, and the shipped one they start from."""

    shipped: str
    active_id: int | None
    models: list[ModelView]


class Asked(BaseModel):
    """What the robot did."""

    pose_id: str
    label: str = Field(description="the pose's name in the language the robot spoke")
    said: str
    language: str = Field(description="the child's language (else the clinic's)")
