"""The pose-estimator interface and its configuration models (the factory that builds one
is server/vision/estimation/estimators.py).

An estimator turns one BGR camera frame into COCO-18 skeletons in source-image pixels. The
backend is chosen by configuration (a pydantic discriminated union on ``type``), so another
ONNX model can be dropped in without code changes:

- ``blazepose`` (default): BlazePose full from the mediapipe 0.10.14 wheel, converted to ONNX
  (models/blazepose/PROVENANCE.md); person detector + landmark model, following every person
  in view with a stable id (:mod:`server.vision.estimation.tracking`).
- ``onnx-topdown``: any top-down ONNX keypoint model (e.g. a COCO-17 heatmap or SimCC model),
  fed person boxes by the BlazePose detector.

Model files are opened and checked at load time: a missing, unreadable or wrong-shaped file
raises :class:`ModelLoadError` at start-up, never at the first frame.
"""

from __future__ import annotations

import logging
from pathlib import Path
from typing import Annotated, Any, Literal, Protocol, runtime_checkable

import numpy as np
from numpy.typing import NDArray
from pydantic import BaseModel, ConfigDict, Field

from server.paths import MODELS_DIR
from server.vision.estimation.one_euro import BETA, MIN_CUTOFF_HZ
from server.vision.estimation.tracking import MAX_PEOPLE, REDETECT_EVERY
from server.vision.observation import Person
from server.vision.skeleton import Skeleton

logger = logging.getLogger(__name__)

BLAZEPOSE_DIR = MODELS_DIR / "blazepose"

# Keypoint layouts a top-down model may use, as COCO-18 index -> model keypoint index
# (-1: the model has no such joint; the neck is derived from the shoulders).
COCO17_TO_COCO18: tuple[int, ...] = (0, -1, 6, 8, 10, 5, 7, 9, 12, 14, 16, 11, 13, 15, 2, 1, 4, 3)


class ModelLoadError(RuntimeError):
    """A pose model file is missing, unreadable, or not the model its configuration says.

    The message names the file and what is wrong with it.
    """


class _Config(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)

    threads: int = Field(
        default=2,
        ge=1,
        le=64,
        title="Inference threads",
        description="onnxruntime intra-op threads per model (2 suits a 2-core laptop).",
    )
    max_people: int = Field(
        default=MAX_PEOPLE,
        ge=1,
        le=16,
        title="People followed",
        description="Most people followed at once (each costs one landmark crop per frame).",
    )
    redetect_every: int = Field(
        default=REDETECT_EVERY,
        ge=1,
        title="Detector period",
        description=(
            "Frames between person-detector runs while people are followed, to find "
            "newcomers (it also runs whenever someone is lost)."
        ),
    )
    smoothing: bool = Field(
        default=True,
        title="Landmark smoothing",
        description="One Euro filter on each person's landmarks, as mediapipe does.",
    )
    min_cutoff: float = Field(
        default=MIN_CUTOFF_HZ,
        gt=0.0,
        title="Smoothing cutoff at rest (Hz)",
        description="One Euro min_cutoff: lower is steadier when still (mediapipe: 0.05).",
    )
    beta: float = Field(
        default=BETA,
        ge=0.0,
        title="Smoothing speed coefficient",
        description="One Euro beta, per person size per second: higher lags less (mediapipe: 80).",
    )
    # Both estimators find people with BlazePose's detector, then follow them.
    detector_path: Path = Field(
        default=BLAZEPOSE_DIR / "pose_detection.onnx",
        title="Detector model",
        description="BlazePose person detector ONNX file (input 1x224x224x3): the person box.",
    )
    min_detection_score: float = Field(
        default=0.5,
        ge=0.0,
        le=1.0,
        title="Minimum detection score",
        description="Person detections scoring under this are ignored (mediapipe: 0.5).",
    )


class BlazePoseConfig(_Config):
    """BlazePose full (33 landmarks), two ONNX models, following everyone in view."""

    type: Literal["blazepose"] = Field(
        default="blazepose", title="Estimator type", description="Selects this backend."
    )
    landmark_path: Path = Field(
        default=BLAZEPOSE_DIR / "pose_landmark_full.onnx",
        title="Landmark model",
        description="BlazePose full landmark ONNX file (input 1x256x256x3).",
    )
    min_presence: float = Field(
        default=0.5,
        ge=0.0,
        le=1.0,
        title="Minimum pose presence",
        description="Under this pose-presence score the person is lost and the detector runs again.",
    )
    refine_with_heatmap: bool = Field(
        default=True,
        title="Heatmap refinement",
        description="Refine landmarks from the model's 64x64 heatmaps, as mediapipe does.",
    )


class OnnxTopDownConfig(_Config):
    """A generic top-down ONNX keypoint model on person boxes from the BlazePose detector."""

    type: Literal["onnx-topdown"] = Field(
        default="onnx-topdown", title="Estimator type", description="Selects this backend."
    )
    model_path: Path = Field(
        title="Keypoint model", description="ONNX file: input 1x3xHxW, heatmaps or SimCC out."
    )
    input_size: tuple[int, int] | None = Field(
        default=None,
        title="Input size",
        description="Model input (width, height); read from the model when it is fixed.",
    )
    keypoint_layout: Literal["coco17"] | list[int] = Field(
        default="coco17",
        title="Keypoint layout",
        description=(
            "How model keypoints map to COCO-18: 'coco17', or 18 model indices in COCO-18 "
            "order with -1 for a joint the model lacks."
        ),
    )
    mean: tuple[float, float, float] = Field(
        default=(123.675, 116.28, 103.53),
        title="Input mean",
        description="Per-channel RGB mean subtracted from 0-255 pixels (ImageNet by default).",
    )
    std: tuple[float, float, float] = Field(
        default=(58.395, 57.12, 57.375),
        title="Input std",
        description="Per-channel RGB divisor applied after the mean.",
    )
    box_padding: float = Field(
        default=1.25,
        gt=0.0,
        title="Box padding",
        description="Person box enlarged by this factor before cropping (mmpose: 1.25).",
    )
    simcc_split_ratio: float = Field(
        default=2.0,
        gt=0.0,
        title="SimCC split ratio",
        description="Bins per input pixel of a SimCC model's x/y outputs (RTMPose: 2.0).",
    )
    min_keypoints: int = Field(
        default=4,
        ge=1,
        title="Keypoints to keep tracking",
        description="Fewer confident keypoints than this and the detector runs again.",
    )

    def mapping(self) -> tuple[int, ...]:
        """COCO-18 index -> model keypoint index (-1 when absent)."""
        if self.keypoint_layout == "coco17":
            return COCO17_TO_COCO18
        layout = tuple(int(i) for i in self.keypoint_layout)
        if len(layout) != 18:
            raise ValueError(f"keypoint_layout needs 18 indices, got {len(layout)}")
        return layout


EstimatorConfig = Annotated[BlazePoseConfig | OnnxTopDownConfig, Field(discriminator="type")]


@runtime_checkable
class PoseEstimator(Protocol):
    """Frame in, skeletons out.

    Attributes:
        name: short backend name for logs and benchmarks.
        last_timings: milliseconds spent in the last :meth:`estimate` call, per stage:
            ``"detector"`` (0.0 when the tracked person needed no detection),
            ``"landmarks"`` (crop and keypoint model), ``"postprocess"`` (decoding and the
            skeleton). Their sum is close to the call's wall time.
        detector_runs: how many times the person detector has run since load (a property).
    """

    name: str
    last_timings: dict[str, float]

    @property
    def detector_runs(self) -> int:
        """Detector inferences since load (warm-up excluded)."""
        ...

    def estimate(self, frame_bgr: NDArray[np.uint8]) -> list[Skeleton]:
        """Skeletons found in one frame.

        Args:
            frame_bgr: H x W x 3 uint8 image in OpenCV's BGR order.

        Returns:
            COCO-18 skeletons in ``frame_bgr`` pixels, one per person in view (at most
            ``max_people``), by person id; ``[]`` when nobody is found.

        Raises:
            ValueError: the frame is not H x W x 3.
        """
        ...

    def track(self, frame_bgr: NDArray[np.uint8], t: float | None = None) -> list[Person]:
        """Everyone in view with a stable id (:mod:`server.vision.estimation.tracking`), lowest id first.

        Args:
            frame_bgr: H x W x 3 uint8 image in OpenCV's BGR order.
            t: the frame's capture time, seconds (smoothing); now by default.
        """
        ...

    def reset(self) -> None:
        """Forget everyone followed: the next frame runs the detector (ids are not reused)."""
        ...


def config_from_spec(spec: str | None) -> BlazePoseConfig | OnnxTopDownConfig:
    """The estimator config for a CLI ``--model`` value.

    Args:
        spec: None or ``"blazepose"`` for the default, or a path to a top-down ONNX model
            (COCO-17 layout).

    Raises:
        ModelLoadError: ``spec`` is neither a known name nor an existing file.
    """
    if spec is None or spec == "blazepose":
        return BlazePoseConfig()
    path = Path(spec)
    if path.suffix.lower() != ".onnx" and not path.exists():
        raise ModelLoadError(f"unknown pose model {spec!r}: use 'blazepose' or an ONNX file path")
    return OnnxTopDownConfig(model_path=path)


def estimator_from_setting(value: Any) -> Any:
    """The settings' ``estimator`` before validation: a name or path (``COMPTINE_ESTIMATOR``)
    read by :func:`config_from_spec`; a dict or a config is left to the union."""
    if not isinstance(value, str):
        return value
    try:
        return config_from_spec(value)
    except ModelLoadError as exc:
        raise ValueError(str(exc)) from None
