"""Build the chosen robot backend, importing it only when it is chosen."""

from __future__ import annotations

import logging
from typing import TYPE_CHECKING

from server.config import NaoqiRobotConfig, SimRobotConfig
from server.events import Publish
from server.robot.base import Robot

if TYPE_CHECKING:
    from server.robot.naoqi_net import NaoqiTarget

logger = logging.getLogger(__name__)


def make_robot(
    config: SimRobotConfig | NaoqiRobotConfig | str,
    publish: Publish,
    *,
    server_port: int = 8000,
    tablet_token: str = "",
) -> Robot:
    """The robot for a robot config (the settings' ``robot``).

    Building one never connects (the robot worker does, on its thread).

    Args:
        config: a :class:`~server.config.SimRobotConfig` (its ``time_scale`` scales the
            simulated robot's speech waits) or :class:`~server.config.NaoqiRobotConfig`; the
            bare string "sim" or "naoqi" stands for its kind's defaults.
        publish: where the simulated robot publishes its "robot" events.
        server_port: the server's port, to guess the address the robot's tablet uses.
        tablet_token: the pairing token the robot's tablet opens the page with.

    Raises:
        BackendUnavailable: NAOqi without the ``qi`` package (the message says how to
            install it).
        ValueError: an unknown robot type, or a robot URL that is not a NAOqi address.
    """
    if config == "sim":
        config = SimRobotConfig()
    elif config == "naoqi":
        config = NaoqiRobotConfig()
    if isinstance(config, SimRobotConfig):
        from server.robot.sim import SimulatedRobot

        return SimulatedRobot(publish, time_scale=config.time_scale)
    if isinstance(config, NaoqiRobotConfig):
        return _make_naoqi(config, server_port, tablet_token)
    raise ValueError(f"unknown robot type {config!r}: choose sim or naoqi")


def naoqi_target(config: NaoqiRobotConfig) -> NaoqiTarget:
    """The NAOqi robot a config names (its URL checked, the password unwrapped).

    Raises:
        ValueError: a robot URL that is not a NAOqi address.
    """
    from server.robot.naoqi_net import NaoqiTarget, check_naoqi_url

    url = check_naoqi_url(config.url)
    password = None if config.password is None else config.password.get_secret_value()
    return NaoqiTarget(url, config.user, password)  # the password is never logged


def _make_naoqi(config: NaoqiRobotConfig, server_port: int, tablet_token: str) -> Robot:
    target = naoqi_target(config)
    # qi is imported here, not before: without it this raises BackendUnavailable.
    from server.robot.naoqi import NaoqiRobot

    return NaoqiRobot(
        target,
        tablet_base_url=config.tablet_base_url,
        server_port=server_port,
        robot_audio_dir=config.robot_audio_dir,
        tablet_token=tablet_token,
        restore_life=config.restore_life,
    )
