"""Which dashboards see the session playing (the roles of server/roles.py, on sockets).

An admin's dashboard sees every session. A therapist's dashboard is *private* while the
session the pages follow is not one its account sees: it is told that a session plays and
where it stands, so its Pause and Stop work, and nothing of the child (see
:func:`server.pages.hub.private_view`). It goes private at once when the session changes,
and is judged again off the loop; a judgement the database cannot give leaves it private.
"""

from __future__ import annotations

import asyncio
import logging
from typing import Any

from server.api.guards.access import sees_settings
from server.auth.accounts import Principal
from server.pages.hub import HubClient
from server.services import Services

logger = logging.getLogger(__name__)

# Commands a private dashboard may still send: a stop only makes things safer.
PRIVATE_COMMANDS = frozenset({"pause", "stop", "release", "emergency-stop", "emergency_stop"})


def principal_on(client: HubClient) -> Principal | None:
    """The account a page's socket was opened with (None: a tablet)."""
    principal: Any = getattr(client.websocket.state, "principal", None)
    return principal if isinstance(principal, Principal) else None


def install(services: Services) -> None:
    """Let the hub ask which untrusted dashboards see the session they follow."""
    services.hub.judge_with(lambda clients: services.spawn(judge(services, clients)))


async def judge(services: Services, clients: list[HubClient]) -> None:
    """Decide, for each page, whether its account sees the session the pages follow."""
    session = services.manager.current()
    for client in clients:
        principal = principal_on(client)
        if principal is None or client.dropped:
            continue
        if session is None:
            services.hub.set_private(client, False)
            continue
        try:
            sees = await asyncio.to_thread(
                sees_settings, services.store, principal, session.settings
            )
        except Exception as exc:  # the database cannot say: the page stays private
            logger.warning("page %s not judged: %s", client.id, exc)
            continue
        if services.manager.current() is session:  # else the change judges again
            services.hub.set_private(client, not sees)


def refresh(services: Services, principal_of_client: dict[int, Principal]) -> None:
    """After the sockets' credentials were read again: an account whose role changed
    trusts or distrusts its pages, and every untrusted page is judged again (a child shared
    or no longer shared, from this server or another)."""
    untrusted = []
    for client in services.hub.clients:
        if client.role != "dashboard":
            continue
        principal = principal_of_client.get(client.id)
        if principal is not None:
            client.websocket.state.principal = principal
            was_trusted, client.trusted = client.trusted, principal.is_admin
            if was_trusted and not client.trusted:
                client.private = True  # an admin no more: nothing more until judged
            elif client.trusted:
                services.hub.set_private(client, False)
        if not client.trusted:
            untrusted.append(client)
    if untrusted:
        services.spawn(judge(services, untrusted))
