"""What the server's ASGI middlewares share.

Takes nothing; gives :class:`ScopeMiddleware`, the base of a middleware that works on one
type of scope (HTTP requests, or WebSockets) and passes every other (lifespan, the other
type) to the app untouched.
"""

from __future__ import annotations

from starlette.types import ASGIApp, Receive, Scope, Send


class ScopeMiddleware:
    """An ASGI middleware for the scopes of type :attr:`scope_type`; the others pass
    straight through. A subclass implements :meth:`handle`."""

    scope_type = "http"

    def __init__(self, app: ASGIApp) -> None:
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != self.scope_type:
            await self.app(scope, receive, send)
            return
        await self.handle(scope, receive, send)

    async def handle(self, scope: Scope, receive: Receive, send: Send) -> None:
        """Serve one scope of type :attr:`scope_type`."""
        raise NotImplementedError
