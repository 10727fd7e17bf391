"""OpenCV's cameras: a webcam (``webcam:N``), a video file played in a loop (``file:PATH``),
a stream (``url:URL``, RTSP or HTTP). One reader (source.py) serves the three."""

from __future__ import annotations

from typing import TYPE_CHECKING, ClassVar, Literal

from pydantic import BaseModel, Field, field_validator

from server.vision.cameras.spec import ExistingPath, PathSpec

if TYPE_CHECKING:
    from server.vision.cameras.base import CameraWiring
    from server.vision.cameras.opencv.source import CaptureCamera


class WebcamConfig(BaseModel):
    """A camera plugged into the laptop, by its device number."""

    kind: Literal["webcam"] = "webcam"
    index: int = Field(default=0, ge=0, description="The device number: 0 for the first one.")

    gives_skeletons: ClassVar[bool] = False
    usage: ClassVar[str] = "webcam:N"

    @classmethod
    def from_arg(cls, arg: str) -> WebcamConfig:
        """``webcam`` or ``webcam:N``."""
        arg = arg or "0"
        if not arg.isdigit():
            raise ValueError("webcam needs a device number, e.g. webcam:0")
        return cls(index=int(arg))

    @property
    def spec(self) -> str:
        """``webcam:N``."""
        return f"webcam:{self.index}"

    def open(self, wiring: CameraWiring) -> CaptureCamera:
        """The webcam, read on its own thread (reopened when it stops giving frames)."""
        del wiring
        from server.vision.cameras.opencv.source import capture

        return capture(self.index, name=self.spec)


class VideoFileConfig(PathSpec):
    """A video file, played at its own rate and looped (a recording standing in for a camera)."""

    kind: Literal["file"] = "file"
    path: ExistingPath = Field(description="The video file.")

    gives_skeletons: ClassVar[bool] = False

    def open(self, wiring: CameraWiring) -> CaptureCamera:
        """The file, paced at its frame rate, starting over at its end."""
        del wiring
        from server.vision.cameras.opencv.source import capture

        return capture(str(self.path), name=str(self.path), loop_file=True)


class StreamConfig(BaseModel):
    """A network camera's stream (RTSP or HTTP)."""

    kind: Literal["url"] = "url"
    url: str = Field(description="The stream's address, e.g. rtsp://camera.local/stream.")

    gives_skeletons: ClassVar[bool] = False
    usage: ClassVar[str] = "url:URL"

    @field_validator("url")
    @classmethod
    def _address(cls, url: str) -> str:
        if "://" not in url:
            raise ValueError("url needs a stream address, e.g. url:rtsp://host/s")
        return url

    @classmethod
    def from_arg(cls, arg: str) -> StreamConfig:
        """``url:URL``."""
        return cls(url=arg)

    @property
    def spec(self) -> str:
        """``url:URL``."""
        return f"url:{self.url}"

    def open(self, wiring: CameraWiring) -> CaptureCamera:
        """The stream, reopened with a growing delay when it drops."""
        del wiring
        from server.vision.cameras.opencv.source import capture

        shown = self.url.split("@")[-1]  # keep a user:password out of the logs
        return capture(self.url, name=shown)
