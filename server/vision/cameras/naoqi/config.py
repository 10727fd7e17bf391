"""Pepper's head camera (``naoqi``): of the robot the NAOqi backend drives, or of another one at
a URL. What it asks of the camera (resolution, colour space, rate) is the settings'
``naoqi_camera`` (server/devices/pepper/head_camera.py)."""

from __future__ import annotations

from typing import TYPE_CHECKING, ClassVar, Literal

from pydantic import Field

from server.vision.cameras.spec import BareSpec

if TYPE_CHECKING:
    from server.vision.cameras.base import CameraWiring
    from server.vision.cameras.naoqi.source import NaoqiCamera


class NaoqiCameraConfig(BareSpec):
    """The robot's own camera, over NAOqi's ALVideoDevice."""

    kind: Literal["naoqi"] = "naoqi"
    url: str | None = Field(
        default=None,
        description="Another robot's NAOqi URL; unset: the robot the server drives.",
    )

    gives_skeletons: ClassVar[bool] = False

    def open(self, wiring: CameraWiring) -> NaoqiCamera:
        """The head camera, reached over its own qi session.

        Raises:
            ValueError: no robot to take the camera of, a bad URL, or ``qi`` not installed.
        """
        from server.devices.pepper.head_camera import DEFAULT_FORMAT
        from server.vision.cameras.naoqi.source import open_robot_camera

        return open_robot_camera(
            self.url,
            robot_target=wiring.robot_target,
            image_format=wiring.robot_format or DEFAULT_FORMAT,
        )
