"""ASGI middleware at the door: the origin check on cookie-authenticated writes, and the
security headers on every response.

Both are plain ASGI (no ``BaseHTTPMiddleware``): they touch only the start of a response,
never buffer a body, and let WebSockets through untouched (sockets check their own origin).
"""

from __future__ import annotations

import logging

from starlette.datastructures import Headers, MutableHeaders
from starlette.responses import JSONResponse
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from server.api.guards.credentials import SESSION_COOKIE
from server.asgi import ScopeMiddleware
from server.auth.origin import from_own_page

logger = logging.getLogger(__name__)

UNSAFE_METHODS = frozenset({"POST", "PUT", "PATCH", "DELETE"})
# The login form takes no cookie but is a write all the same (a forged login signs the
# therapist's browser into another account).
LOGIN_PATH = "/login"

# The pages load scripts, styles, pictures and sounds from this server only, with no inline
# code (the templates have none; keep it so). /docs too: server/api/routes/docs.py serves Swagger UI. Sockets are this server's: 'self' covers ws:
# and wss: in CSP 3, older WebViews (Pepper's tablet) need them named (see _policy).
PAGE_POLICY = (
    "default-src 'self'; script-src 'self'; style-src 'self'; img-src 'self' data: blob:; "
    "media-src 'self' blob:; connect-src 'self'{sockets}; object-src 'none'; base-uri 'none'; "
    "form-action 'self'; frame-ancestors 'none'"
)
# Pages and answers that show a secret (the pairing token, a new API token): never cached.
NO_STORE_PREFIXES = ("/account", "/api/auth/", "/tablet", "/login")
HSTS = "max-age=31536000"


class OriginCheck:
    """Refuses (403) a write the login cookie authenticates when it comes from another origin.

    A request with ``Authorization: Bearer`` is exempt: the token is not sent by the browser
    on its own, so a page on another site cannot make a request carry it.
    """

    def __init__(self, app: ASGIApp, *, public_base_url: str | None) -> None:
        """Args:
        app: the app behind.
        public_base_url: ``COMPTINE_PUBLIC_BASE_URL``, an origin of this server too.
        """
        self.app = app
        self.public_base_url = public_base_url

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http" or scope["method"] not in UNSAFE_METHODS:
            await self.app(scope, receive, send)
            return
        headers = Headers(scope=scope)
        if _needs_check(scope, headers) and not from_own_page(
            scope["scheme"], headers, self.public_base_url
        ):
            logger.warning(
                "refused %s %s from another origin (%s)",
                scope["method"],
                scope["path"],
                headers.get("origin") or headers.get("referer"),
            )
            detail = "refused: this request comes from another site's page"
            await JSONResponse({"detail": detail}, status_code=403)(scope, receive, send)
            return
        await self.app(scope, receive, send)


def _needs_check(scope: Scope, headers: Headers) -> bool:
    """Whether an ambient credential could carry the request: the login cookie, the form."""
    scheme, _, token = headers.get("authorization", "").partition(" ")
    if scheme.lower() == "bearer" and token.strip():
        return False
    if scope["path"] == LOGIN_PATH:
        return True
    return f"{SESSION_COOKIE}=" in headers.get("cookie", "")


class SecurityHeaders(ScopeMiddleware):
    """Adds the security headers to every HTTP response (pages, API, static files)."""

    async def handle(self, scope: Scope, receive: Receive, send: Send) -> None:
        """Answer the request, its response's head carrying the headers."""
        path: str = scope["path"]
        request_headers = Headers(scope=scope)

        async def send_with_headers(message: Message) -> None:
            if message["type"] == "http.response.start":
                headers = MutableHeaders(scope=message)
                headers.setdefault("Content-Security-Policy", _policy(request_headers))
                headers.setdefault("X-Frame-Options", "DENY")
                headers.setdefault("X-Content-Type-Options", "nosniff")
                headers.setdefault("Referrer-Policy", "same-origin")
                headers.setdefault("Cross-Origin-Opener-Policy", "same-origin")
                if scope["scheme"] == "https":
                    headers.setdefault("Strict-Transport-Security", HSTS)
                if path.startswith(NO_STORE_PREFIXES):
                    headers["Cache-Control"] = "no-store"
            await send(message)

        await self.app(scope, receive, send_with_headers)


def _policy(headers: Headers) -> str:
    host = headers.get("host", "")
    # Only a plain host[:port] goes into the header (a Host header is the client's to write).
    safe = host and all(c.isalnum() or c in ".-:[]" for c in host)
    sockets = f" ws://{host} wss://{host}" if safe else ""
    return PAGE_POLICY.format(sockets=sockets)
