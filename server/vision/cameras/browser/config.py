"""The page's own camera (``browser``): frames a dashboard sends over its WebSocket."""

from __future__ import annotations

from typing import TYPE_CHECKING, ClassVar, Literal

from server.vision.cameras.spec import BareSpec

if TYPE_CHECKING:
    from server.vision.cameras.base import CameraWiring
    from server.vision.cameras.browser.source import BrowserCamera


class BrowserCameraConfig(BareSpec):
    """Frames pushed by a page (the dashboard's camera, JPEG over its WebSocket)."""

    kind: Literal["browser"] = "browser"

    gives_skeletons: ClassVar[bool] = False

    def open(self, wiring: CameraWiring) -> BrowserCamera:
        """A source the web side pushes frames into."""
        del wiring
        from server.vision.cameras.browser.source import BrowserCamera

        return BrowserCamera()
