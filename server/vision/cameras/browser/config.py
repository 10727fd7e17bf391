"""The page's own camera (``browser``): frames a dashboard sends over its WebSocket."""

from __future__ import annotations

from typing import TYPE_CHECKING, ClassVar, Literal

from pydantic import BaseModel

from server.vision.cameras.spec import bare

if TYPE_CHECKING:
    from server.vision.cameras.base import CameraWiring
    from server.vision.cameras.browser.source import BrowserCamera


class BrowserCameraConfig(BaseModel):
    """Frames pushed by a page (the dashboard's camera, JPEG over its WebSocket)."""

    kind: Literal["browser"] = "browser"

    gives_skeletons: ClassVar[bool] = False
    usage: ClassVar[str] = "browser"

    @classmethod
    def from_arg(cls, arg: str) -> BrowserCameraConfig | None:
        """``browser`` (nothing after it)."""
        return bare(cls, arg)

    @property
    def spec(self) -> str:
        """``browser``."""
        return "browser"

    def open(self, wiring: CameraWiring) -> BrowserCamera:
        """A source the web side pushes frames into."""
        del wiring
        from server.vision.cameras.browser.source import BrowserCamera

        return BrowserCamera()
