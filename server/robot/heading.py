"""The robot's heading: how far its base has turned from where it was set down.

The base turns only a little, toward a child who left the picture (server/game/getters.py),
and the bound on it belongs to the robot, not to a session: counted per session, three
sessions in a row turned the robot 45°, 90° and 135° away from where the therapist placed
it. Here the heading is one figure for the robot, kept in the data folder so that a server
restarted mid-way knows how far the robot stands turned, bounded by
:data:`MAX_TOTAL_TURN_RAD` either way, and brought back to zero at the end of each session
(:meth:`server.robot.worker.RobotWorker.turn_home`).

A turn counts once the worker hands it to the robot: a turn the stop refuses never counts,
and one the stop cuts counts in full (the way back then errs by the part not made, at most
one turn). A file that cannot be read leaves the heading unknown: no turn at all, none home,
until the file is removed (the therapist has put the robot back facing its place).
"""

from __future__ import annotations

import json
import logging
import math
from pathlib import Path

from server.robot.base import MAX_TURN_RAD

logger = logging.getLogger(__name__)

HEADING_FILE = "robot-heading.json"
MAX_TOTAL_TURN_RAD = math.radians(45.0)  # from where the robot was set down, either way
# Smaller than this is no turn at all (rounding in the file, the way home's last step).
EPSILON_RAD = math.radians(0.5)


class Heading:
    """The base's heading in radians (positive: turned to the robot's left).

    Not thread-safe by itself: the robot worker reads and changes it under its own lock.
    """

    def __init__(self, path: Path | None = None) -> None:
        """Args:
        path: where the heading is kept across restarts (None: in memory only).
        """
        self.path = path
        self.rad: float | None = 0.0  # None: unknown (a damaged file)
        if path is not None:
            self._load(path)

    def allows(self, angle_rad: float) -> bool:
        """Whether turning by ``angle_rad`` keeps the robot within the bound."""
        if self.rad is None:
            return False
        return abs(self.rad + angle_rad) <= MAX_TOTAL_TURN_RAD + EPSILON_RAD

    def turned(self, angle_rad: float) -> None:
        """Count a turn handed to the robot, in memory (:meth:`save` writes it)."""
        if self.rad is not None:
            self.rad += angle_rad

    def steps_home(self) -> list[float]:
        """The turns back to zero, each within one turn's bound (none when already there or
        unknown)."""
        left = -(self.rad or 0.0)
        steps: list[float] = []
        while abs(left) > EPSILON_RAD:
            step = max(-MAX_TURN_RAD, min(MAX_TURN_RAD, left))
            steps.append(step)
            left -= step
        return steps

    def save(self) -> None:
        """Keep the heading on disk (a file that cannot be written is logged)."""
        if self.path is None or self.rad is None:
            return
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            tmp = self.path.with_suffix(".tmp")
            tmp.write_text(json.dumps({"heading_rad": round(self.rad, 6)}), encoding="utf-8")
            tmp.replace(self.path)
        except OSError as exc:
            logger.error("the robot's heading is not kept on disk (%s): %s", self.path, exc)

    def _load(self, path: Path) -> None:
        try:
            data = json.loads(path.read_text(encoding="utf-8"))
        except FileNotFoundError:
            return
        except (OSError, ValueError) as exc:
            self._unknown(f"{path} unreadable: {exc}")
            return
        value = data.get("heading_rad") if isinstance(data, dict) else None
        if not isinstance(value, int | float) or not math.isfinite(value):
            self._unknown(f"{path} says no heading")
            return
        self.rad = float(value)
        if abs(self.rad) > EPSILON_RAD:
            logger.info("the robot stands turned %.0f° from its place", math.degrees(self.rad))

    def _unknown(self, why: str) -> None:
        self.rad = None
        logger.error("the robot's heading is unknown (%s): no base turns until it is removed", why)
