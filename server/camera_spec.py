"""What a camera spec says (``--camera``, ``COMPTINE_CAMERA``): parsed here, and only here.

Specs (docs/design.md, "Contracts"): ``sim-child`` (``sim-child:SEED`` for another child),
``webcam:N``, ``file:PATH`` (a video, looped), ``url:URL`` (RTSP/HTTP), ``browser`` (the
page's own camera), ``naoqi`` (the robot's) and ``replay:PATH`` (OpenPose JSON frames). Light
on purpose (no OpenCV): the settings, the health route and the command line read it; the
sources themselves are opened by server/vision/cameras.py.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Literal, get_args

CameraKind = Literal["sim-child", "webcam", "file", "url", "browser", "naoqi", "replay"]
SPEC_HELP = "sim-child[:SEED], webcam:N, file:PATH, url:URL, browser, naoqi or replay:PATH"


@dataclass(frozen=True)
class CameraConfig:
    """A parsed camera spec.

    Attributes:
        kind: which source.
        index: webcam number.
        path: video file, or replay folder/file.
        url: stream address.
        spec: the original spec string.
        seed: the simulated child's random seed (``sim-child:SEED``), when given.
    """

    kind: CameraKind
    index: int | None = None
    path: Path | None = None
    url: str | None = None
    spec: str = ""
    seed: int | None = None

    @property
    def gives_skeletons(self) -> bool:
        """The source gives skeletons directly (no pose estimator needed)."""
        return self.kind in ("sim-child", "replay")


def parse_camera_spec(spec: str) -> CameraConfig:
    """Parse a camera spec string.

    Raises:
        ValueError: with a sentence saying what is wrong and what is accepted.
    """
    text = spec.strip()
    kind, _, arg = text.partition(":")
    if kind in ("sim-child", "browser", "naoqi") and not arg:
        return CameraConfig(kind, spec=text)  # type: ignore[arg-type]  # literal checked
    if kind == "sim-child":
        if not arg.isdigit():
            raise ValueError(f"camera {spec!r}: sim-child takes a seed number, e.g. sim-child:3")
        return CameraConfig("sim-child", seed=int(arg), spec=text)
    if kind == "webcam":
        arg = arg or "0"
        if not arg.isdigit():
            raise ValueError(f"camera {spec!r}: webcam needs a device number, e.g. webcam:0")
        return CameraConfig("webcam", index=int(arg), spec=text)
    if kind in ("file", "replay"):
        if not arg:
            raise ValueError(f"camera {spec!r}: {kind} needs a path, e.g. {kind}:/path/to/it")
        path = Path(arg).expanduser()
        if not path.exists():
            raise ValueError(f"camera {spec!r}: there is no file or folder at {path}")
        return CameraConfig(kind, path=path, spec=text)  # type: ignore[arg-type]
    if kind == "url":
        if "://" not in arg:
            raise ValueError(f"camera {spec!r}: url needs a stream address, e.g. url:rtsp://host/s")
        return CameraConfig("url", url=arg, spec=text)
    raise ValueError(f"unknown camera {spec!r}: use {SPEC_HELP}")


def camera_kind(spec: str) -> CameraKind | None:
    """A spec's kind, without checking the rest of it (``url:rtsp://user:pw@host/`` is
    ``url``: safe to show); None when it names no kind."""
    kind = spec.strip().partition(":")[0].lower()
    return next((k for k in get_args(CameraKind) if k == kind), None)
