"""The engine's time source, injectable so tests run on virtual time."""

from __future__ import annotations

import asyncio
import logging
from datetime import UTC, datetime
from typing import Protocol

logger = logging.getLogger(__name__)


class Clock(Protocol):
    """Monotonic seconds, an awaitable sleep, and the wall-clock time for records."""

    def now(self) -> float:
        """Monotonic seconds."""
        ...

    async def sleep(self, seconds: float) -> None:
        """Wait ``seconds``."""

    def wall(self) -> datetime:
        """The current date and time (UTC)."""
        ...


class LoopClock:
    """The running event loop's clock (``time.monotonic`` by default) and ``asyncio.sleep``.

    Under a test loop whose ``time()`` is virtual, the engine runs on virtual time too.
    """

    def now(self) -> float:
        """The running loop's time."""
        return asyncio.get_running_loop().time()

    async def sleep(self, seconds: float) -> None:
        """``asyncio.sleep``."""
        await asyncio.sleep(max(0.0, seconds))

    def wall(self) -> datetime:
        """``datetime.now(UTC)``."""
        return datetime.now(UTC)
