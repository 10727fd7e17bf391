"""Build the chosen robot backend, importing it only when it is chosen."""

from __future__ import annotations

import logging
from typing import Any

from server.game.events import Publish
from server.robot.base import Robot

logger = logging.getLogger(__name__)


class BackendUnavailable(RuntimeError):
    """A backend that this version cannot run yet; the message tells the user what to do."""


NAOQI_NOT_YET = (
    "The NAOqi backend for a real Pepper arrives with issue 4; for now start the server with "
    "the simulated robot (--robot sim), which the dashboard and tablet draw on screen."
)


def make_robot(config: Any, publish: Publish) -> Robot:
    """The robot for a robot config (anything with a ``type`` of "sim" or "naoqi").

    Args:
        config: e.g. ``server.config.SimRobotConfig`` (its ``time_scale``, when set, scales
            the simulated robot's speech waits); a bare string "sim"/"naoqi" works too.
        publish: where the simulated robot publishes its "robot" events.

    Raises:
        BackendUnavailable: the NAOqi backend (not in this version).
        ValueError: an unknown robot type.
    """
    kind = config if isinstance(config, str) else getattr(config, "type", None)
    if kind == "sim":
        from server.robot.sim import SimulatedRobot

        return SimulatedRobot(publish, time_scale=float(getattr(config, "time_scale", 1.0)))
    if kind == "naoqi":
        raise BackendUnavailable(NAOQI_NOT_YET)
    raise ValueError(f"unknown robot type {kind!r}: choose sim or naoqi")
