"""A robot worker started on a backend for a test, and a wait for what it should come to."""

from __future__ import annotations

import asyncio
import time
from collections.abc import AsyncIterator, Callable
from contextlib import asynccontextmanager
from typing import Any

from server.robot.backends.base import Robot
from server.robot.worker import RobotWorker


async def until(condition: Callable[[], bool], within: float = 20.0, what: str = "") -> None:
    """Wait until ``condition()`` holds; fail after ``within`` s (saying ``what`` it was)."""
    end = time.monotonic() + within
    while not condition():
        if time.monotonic() > end:
            raise AssertionError(f"timed out{': ' + what if what else ''}")
        await asyncio.sleep(0.02)


@asynccontextmanager
async def running_worker(robot: Robot, **options: Any) -> AsyncIterator[RobotWorker]:
    """A worker on ``robot`` (``options`` as :class:`RobotWorker`'s; a 0.1 s poll unless
    given), connected before the test goes on, stopped at the end."""
    worker = RobotWorker(robot, **{"poll_s": 0.1, **options})
    worker.start()
    try:
        await until(lambda: worker.is_connected)
        yield worker
    finally:
        await asyncio.to_thread(worker.stop, 30.0)
