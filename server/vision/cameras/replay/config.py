"""Recorded skeletons played back (``replay:PATH``): OpenPose JSON frames, a folder of them or
one file, or one take."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, ClassVar, Literal

from pydantic import BaseModel, Field, field_validator

if TYPE_CHECKING:
    from server.vision.cameras.base import CameraWiring
    from server.vision.cameras.replay.source import ReplaySource


class ReplayConfig(BaseModel):
    """Skeletons from files, played at the wiring's rate and looped."""

    kind: Literal["replay"] = "replay"
    path: Path = Field(description="A folder of OpenPose JSON files, or one file.")

    gives_skeletons: ClassVar[bool] = True
    usage: ClassVar[str] = "replay:PATH"

    @field_validator("path")
    @classmethod
    def _exists(cls, path: Path) -> Path:
        path = path.expanduser()
        if not path.exists():
            raise ValueError(f"there is no file or folder at {path}")
        return path

    @classmethod
    def from_arg(cls, arg: str) -> ReplayConfig:
        """``replay:PATH``."""
        if not arg:
            raise ValueError("replay needs a path, e.g. replay:/path/to/it")
        return cls(path=Path(arg))

    @property
    def spec(self) -> str:
        """``replay:PATH``."""
        return f"replay:{self.path}"

    def open(self, wiring: CameraWiring) -> ReplaySource:
        """The frames, read now (a file that cannot be read is named in the error).

        Raises:
            ValueError: no readable OpenPose JSON file there.
        """
        from server.vision.cameras.replay.source import ReplaySource

        return ReplaySource(self.path, fps=wiring.fps)
