"""Connections that never finish their request are closed.

uvicorn times out an idle keep-alive connection, but not one that is still sending its
request head: a client trickling one header line every few seconds held its connection for
ever, and a thousand of them were all kept open. This HTTP protocol (uvicorn's own, picked as
``auto`` picks it) gives every request head a deadline from the moment the connection opens
or its last answer went out; past it, the connection is closed. The body has its own
deadline (server/api/body_limit.py), and ``max_connections`` caps how many are served at once.
"""

from __future__ import annotations

import asyncio
import logging
from typing import Any

from uvicorn.protocols.http.auto import AutoHTTPProtocol

logger = logging.getLogger(__name__)


def guarded_protocol(head_timeout_s: float) -> type[asyncio.Protocol]:
    """uvicorn's HTTP protocol with a deadline on each request head."""

    class HeadDeadline(AutoHTTPProtocol):  # type: ignore[misc,valid-type]
        """Closes a connection whose request head is not complete in time."""

        _head_timer: asyncio.TimerHandle | None = None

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
