"""Connections that never finish their request are closed.

uvicorn times out an idle keep-alive connection, but not one that is still sending its
request head: a client trickling one header line every few seconds held its connection for
ever, and a thousand of them were all kept open. This HTTP protocol (uvicorn's own, picked as
``auto`` picks it) gives every request head a deadline from the moment the connection opens
or its last answer went out; past it, the connection is closed. The body has its own
deadline (server/api/body_limit.py), and ``max_connections`` caps how many are served at once,
except the emergency stop's requests: a flood of connections at the cap (a 503 for everyone
else) must not refuse the stop (600 trickling connections once had 27 stops in 30 refused).
"""

from __future__ import annotations

import asyncio
import logging
import re
from typing import Any

from uvicorn.protocols.http.auto import AutoHTTPProtocol

logger = logging.getLogger(__name__)

# The stop's routes (server/api/routes/stop.py, and a session's own stop): never over the cap.
STOP_PATH = re.compile(rb"/api/(robot|sessions/[^/?]+)/emergency-stop")


def guarded_protocol(head_timeout_s: float) -> type[asyncio.Protocol]:
    """uvicorn's HTTP protocol with a deadline on each request head."""

    class HeadDeadline(AutoHTTPProtocol):  # type: ignore[misc,valid-type]
        """Closes a connection whose request head is not complete in time."""

        _head_timer: asyncio.TimerHandle | None = None
        limit_concurrency: int | None  # uvicorn's, set from the config per connection
        url: bytes  # httptools' protocol: the request's target, as it arrives

        def connection_made(self, transport: Any) -> None:
            super().connection_made(transport)
            self._arm()

        def data_received(self, data: bytes) -> None:
            super().data_received(data)
            if self._waiting_for_a_head():
                return
            self._disarm()  # the head is in: the body's deadline takes over

        def on_response_complete(self) -> None:
            super().on_response_complete()
            self._arm()  # a keep-alive connection's next request gets its own deadline

        def connection_lost(self, exc: Exception | None) -> None:
            self._disarm()
            super().connection_lost(exc)

        def on_headers_complete(self) -> None:
            # httptools' protocol (the one `auto` picks when installed, as the lock does)
            # checks the cap here: the stop is let past it.
            path = self.url.split(b"?", 1)[0]
            if not STOP_PATH.fullmatch(path):
                super().on_headers_complete()
                return
            cap: int | None = self.limit_concurrency
            self.limit_concurrency = None
            try:
                super().on_headers_complete()
            finally:
                self.limit_concurrency = cap

        def _waiting_for_a_head(self) -> bool:
            cycle = self.cycle
            return cycle is None or cycle.response_complete

        def _arm(self) -> None:
            self._disarm()
            self._head_timer = self.loop.call_later(head_timeout_s, self._too_slow)

        def _disarm(self) -> None:
            if self._head_timer is not None:
                self._head_timer.cancel()
                self._head_timer = None

        def _too_slow(self) -> None:
            self._head_timer = None
            transport = self.transport
            # Upgraded to a WebSocket: the socket's own protocol owns the transport now.
            if transport.is_closing() or transport.get_protocol() is not self:
                return
            if self._waiting_for_a_head():
                logger.info(
                    "closed a connection that sent no whole request in %.0f s", head_timeout_s
                )
                transport.close()

    return HeadDeadline
