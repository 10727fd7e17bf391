"""What Pepper's head camera sends (resolution, colour space, rate) and ALVideoDevice's codes.

Read by the settings (server/config.py, ``COMPTINE_NAOQI_CAMERA__*``) and by the camera source
(server/vision/cameras/naoqi/source.py). A plain pydantic model and constants, nothing that reaches a
robot: the settings import it without qi, OpenCV or numpy.
"""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, ConfigDict, Field

# ALVideoDevice's resolution and colour space codes (alvisiondefinitions.h).
K_QQVGA = 0  # 160x120
K_QVGA = 1  # 320x240
K_VGA = 2  # 640x480
K_YUV422 = 9  # Y0 U Y1 V: 2 bytes a pixel, the camera's native format
K_RGB = 11
K_BGR = 13

RESOLUTIONS: dict[str, tuple[int, tuple[int, int]]] = {
    "qqvga": (K_QQVGA, (160, 120)),
    "qvga": (K_QVGA, (320, 240)),
    "vga": (K_VGA, (640, 480)),
}
"""Each resolution's ALVideoDevice code and its width and height."""
COLOR_SPACES: dict[str, tuple[int, int]] = {"yuv422": (K_YUV422, 2), "bgr": (K_BGR, 3)}
"""Each colour space's ALVideoDevice code and its bytes a pixel."""


class HeadCameraFormat(BaseModel):
    """What ``--camera naoqi`` asks of Pepper's head camera (raw frames over the Wi-Fi).

    The default, 320x240 YUV422 at 15 fps, is about 18 Mbit/s; 640x480 BGR at 15 fps would
    be 110 (docs/pepper.md).
    """

    # Hashable and compared by value: the default format is one shared constant.
    model_config = ConfigDict(frozen=True)

    resolution: Literal["qqvga", "qvga", "vga"] = Field(
        default="qvga",
        title="Resolution",
        description="qqvga (160x120), qvga (320x240) or vga (640x480).",
    )
    color_space: Literal["yuv422", "bgr"] = Field(
        default="yuv422",
        title="Colour space",
        description="yuv422 (2 bytes a pixel, the camera's own) or bgr (3 bytes).",
    )
    fps: float = Field(
        default=15.0,
        gt=0.0,
        le=30.0,
        title="Frames per second",
        description="Frames per second asked of the robot (up to 30).",
    )

    @property
    def size(self) -> tuple[int, int]:
        """Width and height in pixels."""
        return RESOLUTIONS[self.resolution][1]

    @property
    def resolution_code(self) -> int:
        """ALVideoDevice's code for the resolution."""
        return RESOLUTIONS[self.resolution][0]

    @property
    def color_space_code(self) -> int:
        """ALVideoDevice's code for the colour space."""
        return COLOR_SPACES[self.color_space][0]

    @property
    def frame_bytes(self) -> int:
        """Bytes of one raw frame."""
        width, height = self.size
        return width * height * COLOR_SPACES[self.color_space][1]

    @property
    def mbit_per_s(self) -> float:
        """The stream's load on the network, pixels only (qi adds a little)."""
        return self.frame_bytes * self.fps * 8 / 1e6


DEFAULT_FORMAT = HeadCameraFormat()
"""QVGA in YUV422 at 15 fps: 153.6 kB a frame, about 18 Mbit/s."""
