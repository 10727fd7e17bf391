"""The camera kinds the settings can choose, a ``--camera`` spec parsed into one, and how its
source is opened.

Each kind is a folder of ``server/vision/cameras/`` holding its config class (a pydantic
model whose ``kind`` field names it, with :class:`~server.vision.cameras.base.SourceConfig`'s
facts, ``from_arg`` and ``open``) beside its source, imported only when opened. This module
joins the config classes into :data:`CameraConfig`, the discriminated union the settings'
``camera`` field is validated with, once; a spec string (``webcam:0``) is its shorthand,
parsed here and only here. Light on purpose (pydantic, no OpenCV): the settings, the health
route and the command line read it.
"""

from __future__ import annotations

from typing import Annotated, Any, get_args

from pydantic import Discriminator, Tag, ValidationError

from server.vision.cameras.base import CameraWiring, FrameSource, SkeletonSource, SourceConfig
from server.vision.cameras.browser.config import BrowserCameraConfig
from server.vision.cameras.naoqi.config import NaoqiCameraConfig
from server.vision.cameras.opencv.config import StreamConfig, VideoFileConfig, WebcamConfig
from server.vision.cameras.replay.config import ReplayConfig
from server.vision.cameras.sim_child.config import SimChildCameraConfig


def _camera_kind(value: Any) -> str:
    """The union's tag (the config's ``kind``)."""
    if isinstance(value, dict):
        return str(value.get("kind", ""))
    return str(getattr(value, "kind", ""))


CameraConfig = Annotated[
    Annotated[SimChildCameraConfig, Tag("sim-child")]
    | Annotated[WebcamConfig, Tag("webcam")]
    | Annotated[VideoFileConfig, Tag("file")]
    | Annotated[StreamConfig, Tag("url")]
    | Annotated[BrowserCameraConfig, Tag("browser")]
    | Annotated[NaoqiCameraConfig, Tag("naoqi")]
    | Annotated[ReplayConfig, Tag("replay")],
    Discriminator(_camera_kind),
]
"""The settings' ``camera``: one config class per kind, told apart by ``kind``."""

CONFIG_CLASSES: dict[str, type[SourceConfig]] = {
    get_args(member)[0].model_fields["kind"].default: get_args(member)[0]
    for member in get_args(get_args(CameraConfig)[0])
}
"""Each kind's config class by its ``kind``, in the help's order."""

CAMERA_KINDS: tuple[str, ...] = tuple(CONFIG_CLASSES)
"""The kinds' names (the spec's first word)."""

_usages = [cls.usage for cls in CONFIG_CLASSES.values()]
SPEC_HELP = ", ".join(_usages[:-1]) + " or " + _usages[-1]
"""The specs as the help shows them: ``sim-child[:SEED], webcam:N, ... or replay:PATH``."""


def parse_camera_spec(spec: str) -> SourceConfig:
    """The config a ``--camera`` spec stands for.

    Raises:
        ValueError: with a sentence saying what is wrong and what is accepted.
    """
    text = spec.strip()
    kind, _, arg = text.partition(":")
    cls = CONFIG_CLASSES.get(kind)
    if cls is None:
        raise ValueError(f"unknown camera {spec!r}: use {SPEC_HELP}")
    try:
        config = cls.from_arg(arg)
    except ValidationError as exc:
        reason = "; ".join(str(e["msg"]).removeprefix("Value error, ") for e in exc.errors())
        raise ValueError(f"camera {spec!r}: {reason}") from None
    except ValueError as exc:
        raise ValueError(f"camera {spec!r}: {exc}") from None
    if config is None:  # a kind that takes nothing after its name
        raise ValueError(f"unknown camera {spec!r}: use {SPEC_HELP}")
    return config


def camera_from_setting(value: Any) -> Any:
    """The settings' ``camera`` before validation: a spec string parsed into its config
    (``COMPTINE_CAMERA=webcam:0``); a dict or a config is left to the union."""
    return parse_camera_spec(value) if isinstance(value, str) else value


def open_camera(
    config: SourceConfig, wiring: CameraWiring | None = None
) -> FrameSource | SkeletonSource:
    """The source of a camera config, not started.

    Raises:
        ValueError: the source cannot be opened here (a replay folder without readable
            frames; ``naoqi`` without a NAOqi robot to take the camera of, or without ``qi``).
    """
    return config.open(wiring or CameraWiring())
