"""A Pepper reached over NAOqi: its settings (``COMPTINE_ROBOT__TYPE=naoqi``) and how they
build the backend. Light: the backend and qi are imported only when one is built."""

from __future__ import annotations

from typing import TYPE_CHECKING, ClassVar, Literal

from pydantic import BaseModel, Field, SecretStr

if TYPE_CHECKING:
    from server.devices.pepper.net import NaoqiTarget
    from server.robot.backends.base import Robot, RobotWiring


class NaoqiRobotConfig(BaseModel):
    """A real Pepper reached over NAOqi (2.5 on tcp://IP:9559, 2.9 on tcps://IP:9503 with a login)."""

    type: Literal["naoqi"] = Field(
        default="naoqi", title="Backend", description="A Pepper robot over NAOqi."
    )
    url: str = Field(
        default="tcp://127.0.0.1:9559",
        title="NAOqi URL",
        description="Where the robot's NAOqi session listens, e.g. tcp://192.168.1.10:9559.",
    )
    user: str | None = Field(
        default=None, title="User", description="NAOqi 2.9 login, when the robot asks for one."
    )
    password: SecretStr | None = Field(
        default=None, title="Password", description="NAOqi 2.9 password, never logged."
    )
    tablet_base_url: str | None = Field(
        default=None,
        title="Tablet base URL",
        description="The server address as the robot's tablet reaches it, e.g. "
        "http://192.168.1.20:8000; guessed from the host and port when unset.",
    )
    robot_audio_dir: str | None = Field(
        default=None,
        title="Audio folder on the robot",
        description="Where copies of the rhymes' audio files sit on the robot's disk; lines "
        "that start mid-song need them (a stream cannot seek). Unset: audio is streamed.",
    )
    restore_life: bool = Field(
        default=False,
        title="Give Pepper its own life back on exit",
        description="When the server lets the robot go, switch its autonomous movements and "
        "life back on. Off by default: in its 'solitary' state a Pepper turns its head, body "
        "and base by itself, with nobody watching.",
    )

    pages_speak: ClassVar[bool] = False
    guarded: ClassVar[bool] = True

    def target(self) -> NaoqiTarget:
        """The robot this config names (its URL checked, the password unwrapped).

        Raises:
            ValueError: a robot URL that is not a NAOqi address.
        """
        from server.devices.pepper.net import NaoqiTarget, check_naoqi_url

        url = check_naoqi_url(self.url)
        password = None if self.password is None else self.password.get_secret_value()
        return NaoqiTarget(url, self.user, password)  # the password is never logged

    def build(self, wiring: RobotWiring) -> Robot:
        """The NAOqi backend (not connected).

        Raises:
            BackendUnavailable: the ``qi`` package is not installed (the message says how).
            ValueError: a robot URL that is not a NAOqi address.
        """
        target = self.target()
        # qi is imported here, not before: without it this raises BackendUnavailable.
        from server.robot.backends.naoqi.robot import NaoqiRobot

        return NaoqiRobot(
            target,
            tablet_base_url=self.tablet_base_url,
            server_port=wiring.server_port,
            robot_audio_dir=self.robot_audio_dir,
            tablet_token=wiring.tablet_token,
            restore_life=self.restore_life,
        )
