"""The task that plays a session's script, and the one lock every state change takes.

Every change of position (a therapist command, a lost device, a long absence) takes the
lock, cancels the runner, moves, and starts a new runner when the session runs, so it takes
effect at once whatever the robot is doing. A runner that fails pauses the session with an
``error`` alert rather than leaving it silently stuck.
"""

from __future__ import annotations

import asyncio
import logging
from collections.abc import Awaitable
from contextlib import suppress

from server.game.context import SessionContext
from server.game.script import LineScript
from server.game.settings import InvalidAction
from server.game.state import Status

logger = logging.getLogger(__name__)


class Runner:
    """Starts, cancels and watches the script task; pauses and resumes the session."""

    def __init__(self, ctx: SessionContext, script: LineScript) -> None:
        self._ctx = ctx
        self._script = script
        self.lock = asyncio.Lock()
        self._task: asyncio.Task[None] | None = None
        self._background: set[asyncio.Task[None]] = set()

    def require(self, *statuses: Status, verb: str) -> None:
        """Refuse a command unless the session is in one of ``statuses``.

        Raises:
            InvalidAction: it is not.
        """
        status = self._ctx.state.status
        if status not in statuses:
            raise InvalidAction(f"cannot {verb}: the session is {status}")

    def start(self) -> None:
        """Play the script from the current position (on the running loop)."""
        self._task = asyncio.create_task(self._run(), name=f"session-{self._ctx.session_id}")
        self._task.add_done_callback(self._done)

    async def _run(self) -> None:
        await self._script.play()
        # Forget the task before ending, so nothing that hears "ended" cancels it.
        self._task = None
        self._ctx.end()

    def _done(self, task: asyncio.Task[None]) -> None:
        if task.cancelled() or task.exception() is None:
            return
        ctx = self._ctx
        logger.error("session %s runner failed", ctx.session_id, exc_info=task.exception())
        ctx.state.status, ctx.state.phase = "paused", "paused"
        ctx.state.reasons.add("error")
        ctx.set_alert("error", f"The game stopped on an internal error: {task.exception()}")

    async def stop(self) -> None:
        """Cancel the script (if it plays) and wait until it has stopped."""
        task, self._task = self._task, None
        self._script.interrupt()
        if task is not None and not task.done():
            task.cancel()
            with suppress(asyncio.CancelledError):
                await task

    def spawn(self, coro: Awaitable[None]) -> None:
        """Run ``coro`` in the background (from code that must not block), keeping a reference."""

        async def wrap() -> None:
            await coro

        task = asyncio.create_task(wrap())
        self._background.add(task)
        task.add_done_callback(self._background.discard)

    async def enter_pause(self, reason: str) -> None:
        """Pause for ``reason``: stop the script, the response clock and the robot (lock held)."""
        ctx = self._ctx
        await self.stop()
        ctx.state.paused_for(reason)
        ctx.trial_clock.pause(ctx.clock.now())
        await ctx.hush()
        ctx.publish_state()

    def leave_pause(self) -> None:
        """Run again from the current position (lock held; the reasons are cleared)."""
        self._ctx.state.status = "running"
        self._ctx.attention.reset()
        self.start()
        self._ctx.publish_state()
