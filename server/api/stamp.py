"""Every request stamped on arrival with the emergency stop's generation.

A command may wait on its way (a locked database behind its login check, a busy loop, a
slow client's body) while the stop is pressed and released. Stamped here, before any of
that, it is refused when it is finally handled if a stop or release came since
(server/game/session/commands.py): nobody pressed it after the release.
"""

from __future__ import annotations

import logging
from typing import Annotated

from fastapi import Depends
from starlette.requests import HTTPConnection
from starlette.types import ASGIApp, Receive, Scope, Send

logger = logging.getLogger(__name__)

STAMP_KEY = "stop_generation"


class StopStamp:
    """ASGI middleware: ``scope["state"]["stop_generation"]`` as the request arrives.

    Added last, so it runs first: nothing the server does for a request comes before it.
    """

    def __init__(self, app: ASGIApp) -> None:
        """Args:
        app: the application it wraps.
        """
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        """Stamp an HTTP or WebSocket request, then pass it on."""
        if scope["type"] in ("http", "websocket"):
            services = getattr(scope["app"].state, "services", None)
            robot = getattr(services, "robot", None)
            if robot is not None:
                scope.setdefault("state", {})[STAMP_KEY] = robot.stop_generation
        await self.app(scope, receive, send)


def arrival_stamp(conn: HTTPConnection) -> int | None:
    """The stop's generation when this request arrived (None: it came in unstamped)."""
    stamp = conn.scope.get("state", {}).get(STAMP_KEY)
    return stamp if isinstance(stamp, int) else None


StampDep = Annotated[int | None, Depends(arrival_stamp)]
