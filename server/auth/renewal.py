"""A renewed login's cookie goes out with whatever the request is answered.

The guard renews a login in use (server/auth/accounts.py) and leaves the new cookie in the
request's state; a page that returns its own response (a template, a file) would drop the
cookie FastAPI gathers from dependencies, so this middleware adds it to the answer itself.
"""

from __future__ import annotations

from starlette.datastructures import MutableHeaders
from starlette.types import Message, Receive, Scope, Send

from server.asgi import ScopeMiddleware

# The key, in the request's state, of the Set-Cookie value to send with the answer.
RENEWED_COOKIE = "renewed_login_cookie"


class LoginRenewal(ScopeMiddleware):
    """Sends the cookie of a login the request renewed (pages and API alike)."""

    async def handle(self, scope: Scope, receive: Receive, send: Send) -> None:
        """Answer the request, with the renewed login's cookie if there is one."""
        state = scope.setdefault("state", {})

        async def send_with_cookie(message: Message) -> None:
            cookie = state.get(RENEWED_COOKIE) if message["type"] == "http.response.start" else None
            if cookie:
                MutableHeaders(scope=message).append("set-cookie", cookie)
            await send(message)

        await self.app(scope, receive, send_with_cookie)
