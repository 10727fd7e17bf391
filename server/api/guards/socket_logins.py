"""Sockets end with the credential that opened them.

A page's socket is let in once, at its handshake, with a login cookie, an API token or the
tablet's pairing token. It used to stay open after a logout, a login's expiry or a new
pairing, still streaming the child's name and skeleton. :func:`end_ended` checks every
open socket's credential again and closes, with :data:`LOGIN_ENDED` and a reason, each one
that would not be let in now; it runs every :data:`SWEEP_S` and at once after a logout or
a new pairing. The page then asks the therapist to log in again; its emergency stop still
works (the stop's own door, server/auth/stop_pass.py, takes an ended login).
"""

from __future__ import annotations

import asyncio
import logging
from typing import Annotated

import anyio.from_thread
from fastapi import Depends

from server.api.guards import socket_access
from server.api.guards.credentials import principal_of, tablet_paired
from server.auth.accounts import Principal
from server.deps import ServicesDep
from server.pages.hub import HubClient
from server.services import Services

logger = logging.getLogger(__name__)

SWEEP_S = 30.0
LOGIN_ENDED = 4401  # an application close code: the credential no longer lets this page in
ENDED_REASON = "your login has ended: log in again"


def still_let_in(client: HubClient, services: Services) -> tuple[bool, Principal | None]:
    """Whether the page's handshake credential would open its socket now, and the account
    it acts for now (a database read: call it from a thread)."""
    if client.role == "tablet" and tablet_paired(client.websocket, services.pairing_token):
        return True, None
    principal = principal_of(client.websocket, services.accounts, services.stop_passes)
    return principal is not None and not principal.must_change_password, principal


async def end_ended(services: Services) -> int:
    """Close each open socket whose credential has ended; how many were closed.

    A check the database cannot answer (locked, failing) leaves the socket open: it is
    checked again at the next sweep.
    """
    ended = 0
    now: dict[int, Principal] = {}
    for client in services.hub.clients:
        try:
            allowed, principal = await asyncio.to_thread(still_let_in, client, services)
        except Exception as exc:
            logger.warning("socket of %s page %s not checked: %s", client.role, client.id, exc)
            continue
        if not allowed:
            services.hub.end(client, LOGIN_ENDED, ENDED_REASON)
            ended += 1
        elif principal is not None:
            now[client.id] = principal
    # A role changed, a child shared or no longer: what each dashboard sees follows.
    socket_access.refresh(services, now)
    return ended


async def sweep(services: Services) -> None:
    """Check the open sockets every :data:`SWEEP_S`, until cancelled."""
    while True:
        await asyncio.sleep(SWEEP_S)
        await end_ended(services)


class SocketRecheck:
    """What a route calls after changing who may see what (a share, a logout, a revoked
    token, a new pairing): every open socket is judged again (:func:`end_ended`)."""

    def __init__(self, services: ServicesDep) -> None:
        self._services = services

    async def now(self) -> int:
        """Judge them now, on the loop; how many were closed."""
        return await end_ended(self._services)

    def soon(self) -> None:
        """From a route's worker thread: start the judging on the loop, without waiting."""
        anyio.from_thread.run_sync(self._services.spawn, end_ended(self._services))


SocketRecheckDep = Annotated[SocketRecheck, Depends()]
