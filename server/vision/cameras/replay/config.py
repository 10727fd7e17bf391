"""Recorded skeletons played back (``replay:PATH``): OpenPose JSON frames, a folder of them or
one file, or one take."""

from __future__ import annotations

from typing import TYPE_CHECKING, ClassVar, Literal

from pydantic import Field

from server.vision.cameras.spec import ExistingPath, PathSpec

if TYPE_CHECKING:
    from server.vision.cameras.base import CameraWiring
    from server.vision.cameras.replay.source import ReplaySource


class ReplayConfig(PathSpec):
    """Skeletons from files, played at the wiring's rate (a take at its own) and looped."""

    kind: Literal["replay"] = "replay"
    path: ExistingPath = Field(
        description="A folder of OpenPose JSON files, one such file, or one take."
    )

    gives_skeletons: ClassVar[bool] = True

    def open(self, wiring: CameraWiring) -> ReplaySource:
        """The frames, read now (a file that cannot be read is named in the error).

        Raises:
            ValueError: no readable OpenPose JSON file or take there.
        """
        from server.vision.cameras.replay.source import ReplaySource

        return ReplaySource.open_path(self.path, fps=wiring.fps)
