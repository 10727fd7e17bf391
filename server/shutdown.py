"""Shutting down with the emergency stop still answering.

uvicorn, told to stop (SIGTERM, Ctrl-C), closes its listening sockets first and only then
runs the app's shutdown, which puts the robot at rest: a therapist pressing the stop while
the robot moved to rest got "connection refused". Here the first signal only starts the
app's :meth:`~server.services.Services.quiesce` (sessions end, motion is cut, the robot is
put at rest and let go) while everything still answers; uvicorn is told to stop once it is
done, or after :data:`QUIESCE_LIMIT_S`. A second signal stops at once, as uvicorn does.
"""

from __future__ import annotations

import asyncio
import logging
from types import FrameType
from typing import Any

import uvicorn

logger = logging.getLogger(__name__)

# The longest the robot may take to be put at rest before the server stops anyway (a real
# Pepper's rest may take 20 s; server/robot/worker.py waits up to 25 s for it).
QUIESCE_LIMIT_S = 30.0


class QuiescingServer(uvicorn.Server):
    """uvicorn's server, whose first stop signal puts the robot at rest before closing."""

    def __init__(self, config: uvicorn.Config) -> None:
        """Args:
        config: uvicorn's configuration (its ``app`` is the FastAPI app).
        """
        super().__init__(config)
        self._quiescing: asyncio.Future[None] | None = None
        self._loop: asyncio.AbstractEventLoop | None = None

    async def serve(self, sockets: Any = None) -> None:
        """Serve (uvicorn's), knowing the loop a signal is to hand the quiescing to."""
        self._loop = asyncio.get_running_loop()
        await super().serve(sockets)

    def handle_exit(self, sig: int, frame: FrameType | None) -> None:
        """The first signal quiesces the app, the next ones are uvicorn's (stop now)."""
        loop = self._loop
        if self._quiescing is not None or loop is None or self.should_exit:
            super().handle_exit(sig, frame)
            return
        logger.info("stop signal %s: the robot is put at rest before the server closes", sig)
        # A signal handler may run in the middle of the loop's own code: the task is made
        # on the loop's next turn (which this also wakes).
        self._quiescing = asyncio.Future(loop=loop)  # taken: a second signal is uvicorn's
        loop.call_soon_threadsafe(self._start)

    def _start(self) -> None:
        self._quiescing = asyncio.get_running_loop().create_task(self._quiesce())

    async def _quiesce(self) -> None:
        services = getattr(_fastapi_app(self.config.loaded_app), "state", None)
        quiesce = getattr(getattr(services, "services", None), "quiesce", None)
        try:
            if quiesce is not None:
                await asyncio.wait_for(quiesce(), QUIESCE_LIMIT_S)
        except TimeoutError:
            logger.error("the robot was not at rest %.0f s after the stop signal", QUIESCE_LIMIT_S)
        except Exception:
            logger.exception("putting the robot at rest failed")
        finally:
            self.should_exit = True


def _fastapi_app(app: Any) -> Any:
    """The app under uvicorn's and Starlette's middleware wrappers (each keeps ``app``)."""
    for _ in range(32):
        if hasattr(app, "state") and hasattr(app, "router"):
            return app
        app = getattr(app, "app", None)
        if app is None:
            return None
    return None
