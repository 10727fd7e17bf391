"""The robot backends the settings can choose, and how one is built.

Each backend is a folder of ``server/robot/backends/`` holding its config class (a pydantic
model whose ``type`` field names it, with :class:`~server.robot.backends.base.BackendConfig`'s
facts and ``build``) beside its implementation, imported only when built. This module joins
the config classes into :data:`RobotConfig`, the discriminated union the settings' ``robot``
field is validated with, once. docs/backends.md says how to add one.
"""

from __future__ import annotations

from typing import Annotated, Any, get_args

from pydantic import Discriminator, Field, Tag
from pydantic_settings import BaseSettings, SettingsConfigDict

from server.events import Publish
from server.robot.backends.base import BackendConfig, Robot, RobotWiring
from server.robot.backends.naoqi.config import NaoqiRobotConfig
from server.robot.backends.sim.config import SimRobotConfig


def _robot_type(value: Any) -> str:
    """The union's tag; a robot given without a type is the simulated one, so
    ``COMPTINE_ROBOT__TIME_SCALE=0`` alone works."""
    if isinstance(value, dict):
        return str(value.get("type", "sim"))
    return str(getattr(value, "type", "sim"))


RobotConfig = Annotated[
    Annotated[SimRobotConfig, Tag("sim")] | Annotated[NaoqiRobotConfig, Tag("naoqi")],
    Discriminator(_robot_type),
]
"""The settings' ``robot``: one config class per backend, told apart by ``type``."""

CONFIG_CLASSES: dict[str, type[BackendConfig]] = {
    get_args(member)[0].model_fields["type"].default: get_args(member)[0]
    for member in get_args(get_args(RobotConfig)[0])
}
"""Each backend's config class by its ``type``."""

ROBOT_TYPES: tuple[str, ...] = tuple(CONFIG_CLASSES)
"""The backends' names, for the command line's choices and its help."""


class RobotSettings(BaseSettings):
    """The robot's settings alone (``COMPTINE_ROBOT__*``), as the server reads them: for the
    stop guard's process, which reaches the robot and nothing else."""

    model_config = SettingsConfigDict(
        env_prefix="COMPTINE_", env_nested_delimiter="__", extra="ignore"
    )

    robot: RobotConfig = Field(default_factory=SimRobotConfig)


def robot_config(value: BackendConfig | str) -> BackendConfig:
    """A backend's config; a bare name ("sim", "naoqi") stands for its defaults.

    Raises:
        ValueError: a name no backend has.
    """
    if not isinstance(value, str):
        return value
    try:
        return CONFIG_CLASSES[value]()
    except KeyError:
        raise ValueError(
            f"unknown robot type {value!r}: choose {' or '.join(ROBOT_TYPES)}"
        ) from None


def make_robot(
    config: BackendConfig | str,
    publish: Publish,
    *,
    server_port: int = 8000,
    tablet_token: str = "",
) -> Robot:
    """The robot for a robot config (the settings' ``robot``).

    Building one never connects (the robot worker does, on its thread).

    Args:
        config: a backend's config (e.g. :class:`SimRobotConfig`, whose ``time_scale``
            scales the simulated robot's speech waits, or :class:`NaoqiRobotConfig`); a
            bare name stands for its kind's defaults.
        publish: where the simulated robot publishes its "robot" events.
        server_port: the server's port, to guess the address the robot's tablet uses.
        tablet_token: the pairing token the robot's tablet opens the page with.

    Raises:
        BackendUnavailable: NAOqi without the ``qi`` package (the message says how to
            install it).
        ValueError: an unknown robot type, or a robot URL that is not a NAOqi address.
    """
    wiring = RobotWiring(publish, server_port=server_port, tablet_token=tablet_token)
    return robot_config(config).build(wiring)
