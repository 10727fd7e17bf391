"""The robot's heading: how far its base has turned from where it was set down.

The base turns only a little, toward a child who left the picture (server/game/session/getters.py),
and the bound on it belongs to the robot, not to a session: counted per session, three
sessions in a row turned the robot 45°, 90° and 135° away from where the therapist placed
it. Here the heading is one figure for the robot, bounded by :data:`MAX_TOTAL_TURN_RAD`
either way and brought back to zero at the end of each session
(:meth:`server.robot.worker.RobotWorker.turn_home`).

It counts what the base did, never what was asked: the worker reads the robot's own
measure of where its base faces (its odometry) before and after each turn, so a turn cut by
a pause or the stop counts the part made, and a turn that failed counts nothing
(:meth:`Heading.add`). It is kept in one file of the data folder, changed under an exclusive
lock (read, add, write), so that two servers on one data folder count into the same figure
and a restart knows how far the robot stands turned.

Unknown means no turn at all, and none home, until a therapist has put the robot back facing
its place and says so (:meth:`Heading.set_down`): a file that cannot be read, a record that
is missing (deleted, or never written on a data folder that was in use before), or a turn
whose outcome the robot could not measure. A data folder used for the first time starts set
down where the robot stands.
"""

from __future__ import annotations

import contextlib
import fcntl
import json
import logging
import math
import os
import threading
from collections.abc import Iterator
from pathlib import Path
from typing import IO

from server.safety.envelope import MAX_TURN_RAD

logger = logging.getLogger(__name__)

HEADING_FILE = "robot-heading.json"
MAX_TOTAL_TURN_RAD = math.radians(45.0)  # from where the robot was set down, either way
# Smaller than this is no turn at all (rounding in the file, the way home's last step).
EPSILON_RAD = math.radians(0.5)
SET_DOWN = "set the robot down facing its place, then say so (comptine robot set-down)"


def within_bound(heading_rad: float, angle_rad: float) -> float:
    """The part of a turn by ``angle_rad`` from ``heading_rad`` that keeps the robot within
    :data:`MAX_TOTAL_TURN_RAD` of where it was set down (the bound's one definition: the
    game plans its turns with it, the worker refuses any turn that needs more)."""
    target = max(-MAX_TOTAL_TURN_RAD, min(MAX_TOTAL_TURN_RAD, heading_rad + angle_rad))
    return target - heading_rad


class Heading:
    """The base's heading in radians (positive: turned to the robot's left), None unknown.

    Thread-safe; its file is read and written under a lock shared with other processes.
    """

    def __init__(self, path: Path | None = None, *, first_use: bool = False) -> None:
        """Args:
        path: where the heading is kept (None: in memory only, starting set down).
        first_use: the data folder is new: a missing record means set down where it stands
            (on a folder used before, a missing record means unknown).
        """
        self.path = path
        self._lock = threading.Lock()
        self.rad: float | None = 0.0
        self.why_unknown = ""
        if path is not None:
            if first_use and not path.exists():
                self.set_down()
            self.refresh()

    def refresh(self) -> float | None:
        """Read the heading from its file again (another server may have turned the robot)."""
        if self.path is None:
            return self.rad
        with self._lock, self._file(exclusive=False) as handle:
            self._read(handle)
        return self.rad

    def allows(self, angle_rad: float) -> bool:
        """Whether turning by ``angle_rad`` keeps the robot within the bound (as last read)."""
        rad = self.rad
        if rad is None:
            return False
        return abs(within_bound(rad, angle_rad) - angle_rad) <= EPSILON_RAD

    def add(self, turned_rad: float | None, why: str = "") -> None:
        """Count what the base turned (None: it could not be measured, ``why``; the heading
        is unknown from now on), read, added and written under the file's lock."""
        with self._lock, self._file(exclusive=True) as handle:
            self._read(handle)
            if self.rad is None:
                return
            if turned_rad is None:
                self._unknown(why or "a turn the robot could not measure")
            else:
                self.rad += turned_rad
            self._write(handle)

    def set_down(self) -> None:
        """The therapist has put the robot facing its place: zero, and known again."""
        with self._lock, self._file(exclusive=True) as handle:
            self.rad, self.why_unknown = 0.0, ""
            self._write(handle)
        logger.info("the robot is set down facing its place")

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

    @contextlib.contextmanager
    def _file(self, *, exclusive: bool) -> Iterator[IO[str] | None]:
        """The record, open and locked (shared to read, exclusive to change); None in memory
        only, or when it cannot be opened (the heading is then unknown)."""
        if self.path is None:
            yield None
            return
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
        except OSError as exc:
            self._unknown(f"{self.path} cannot be opened: {exc}")
            yield None
            return
        with os.fdopen(fd, "r+", encoding="utf-8") as handle:
            fcntl.flock(handle, fcntl.LOCK_EX if exclusive else fcntl.LOCK_SH)
            yield handle  # the lock goes with the file's closing

    def _read(self, handle: IO[str] | None) -> None:
        if handle is None:
            return
        handle.seek(0)
        text = handle.read()
        if not text.strip():  # created just now by the open: there was no record
            self._unknown(f"no record of where the robot stands ({self.path} missing)")
            return
        try:
            data = json.loads(text)
        except ValueError as exc:
            self._unknown(f"{self.path} unreadable: {exc}")
            return
        value = data.get("heading_rad") if isinstance(data, dict) else None
        if value is None and isinstance(data, dict) and isinstance(data.get("unknown"), str):
            self._unknown(data["unknown"])
            return
        if (
            not isinstance(value, int | float)
            or isinstance(value, bool)
            or not math.isfinite(value)
        ):
            self._unknown(f"{self.path} says no heading")
            return
        self.rad, self.why_unknown = float(value), ""

    def _write(self, handle: IO[str] | None) -> None:
        if handle is None:
            return
        record: dict[str, object] = (
            {"heading_rad": round(self.rad, 6)}
            if self.rad is not None
            else {"heading_rad": None, "unknown": self.why_unknown}
        )
        try:
            handle.seek(0)
            handle.truncate()
            handle.write(json.dumps(record))
            handle.flush()
            os.fsync(handle.fileno())
        except OSError as exc:
            logger.error("the robot's heading is not kept on disk (%s): %s", self.path, exc)

    def _unknown(self, why: str) -> None:
        if self.rad is not None:
            logger.error("the robot's heading is unknown (%s): no base turns; %s", why, SET_DOWN)
        self.rad, self.why_unknown = None, why
