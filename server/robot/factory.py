"""Build the chosen robot backend, importing it only when it is chosen."""

from __future__ import annotations

import logging
from typing import Any

from server.events import Publish
from server.robot.base import Robot

logger = logging.getLogger(__name__)


def make_robot(
    config: Any, publish: Publish, *, server_port: int = 8000, tablet_token: str = ""
) -> Robot:
    """The robot for a robot config (anything with a ``type`` of "sim" or "naoqi").

    Building one never connects (the robot worker does, on its thread).

    Args:
        config: e.g. ``server.config.SimRobotConfig`` (its ``time_scale``, when set, scales
            the simulated robot's speech waits) or ``NaoqiRobotConfig`` (``url``, ``user``,
            ``password``, ``tablet_base_url``, and ``robot_audio_dir`` when it has one); a
            bare string "sim"/"naoqi" works too (NAOqi on the loopback address).
        publish: where the simulated robot publishes its "robot" events.
        server_port: the server's port, to guess the address the robot's tablet uses.
        tablet_token: the pairing token the robot's tablet opens the page with.

    Raises:
        BackendUnavailable: NAOqi without the ``qi`` package (the message says how to
            install it).
        ValueError: an unknown robot type, or a robot URL that is not a NAOqi address.
    """
    kind = config if isinstance(config, str) else getattr(config, "type", None)
    if kind == "sim":
        from server.robot.sim import SimulatedRobot

        return SimulatedRobot(publish, time_scale=float(getattr(config, "time_scale", 1.0)))
    if kind == "naoqi":
        return _make_naoqi(config, server_port, tablet_token)
    raise ValueError(f"unknown robot type {kind!r}: choose sim or naoqi")


def naoqi_target(config: Any) -> Any:
    """The NAOqi robot a config names (its URL checked, the password unwrapped).

    Raises:
        ValueError: a robot URL that is not a NAOqi address.
    """
    from server.robot.naoqi_net import NaoqiTarget, check_naoqi_url

    url = check_naoqi_url(str(getattr(config, "url", None) or "tcp://127.0.0.1:9559"))
    password = getattr(config, "password", None)
    if password is not None and hasattr(password, "get_secret_value"):
        password = password.get_secret_value()  # pydantic SecretStr: never logged
    return NaoqiTarget(url, getattr(config, "user", None), password)


def _make_naoqi(config: Any, server_port: int, tablet_token: str) -> Robot:
    target = naoqi_target(config)
    # qi is imported here, not before: without it this raises BackendUnavailable.
    from server.robot.naoqi import NaoqiRobot

    return NaoqiRobot(
        target,
        tablet_base_url=getattr(config, "tablet_base_url", None),
        server_port=server_port,
        robot_audio_dir=getattr(config, "robot_audio_dir", None),
        tablet_token=tablet_token,
        restore_life=bool(getattr(config, "restore_life", False)),
    )
