"""A size limit on request bodies, enforced while they are read: before parsing, before the
credential is checked, before anything else costs the server memory or time.

FastAPI reads and parses a JSON body before it runs the route's dependencies (the login
check among them), so without a limit anyone could make the server hold and parse 500 MB
before answering 401. A body announced larger than its route's limit is refused at once,
unread; one that grows past it as it arrives (chunked, or a lying Content-Length) is cut
there. Either way the answer is a 413 that says the limit. A body that is not all there
``timeout_s`` after its request began (a client trickling it byte by byte) gets a 408: its
connection is not held for ever.
"""

from __future__ import annotations

import asyncio
import json
import re

from starlette.datastructures import Headers
from starlette.exceptions import HTTPException
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from server.asgi import ScopeMiddleware

# Every form and JSON body of the API is a few KB; the notes field is the longest text.
DEFAULT_LIMIT = 1024 * 1024
# A classifier trained offline and uploaded for a child (server/api/routes/personalise.py).
LARGER_LIMITS: tuple[tuple[str, re.Pattern[str], int], ...] = (
    ("POST", re.compile(r"/api/children/[^/]+/classifiers"), 32 * 1024 * 1024),
)


def limit_for(method: str, path: str) -> int:
    """The largest body, in bytes, that ``method path`` accepts."""
    for verb, pattern, limit in LARGER_LIMITS:
        if method == verb and pattern.fullmatch(path):
            return limit
    return DEFAULT_LIMIT


def _too_large(limit: int) -> str:
    return f"request body over {limit // 1024} KiB: refused"


class BodyLimit(ScopeMiddleware):
    """Answers 413 to a body over its route's limit, reading at most the limit."""

    def __init__(self, app: ASGIApp, *, timeout_s: float = 60.0) -> None:
        """Args:
        app: the application.
        timeout_s: the whole body is in at the latest this long after the head.
        """
        super().__init__(app)
        self.timeout_s = timeout_s

    async def handle(self, scope: Scope, receive: Receive, send: Send) -> None:
        """Answer the request, its body counted against its route's limit as it arrives."""
        limit = limit_for(scope["method"], scope["path"])
        announced = Headers(scope=scope).get("content-length", "")
        if announced.isdigit() and int(announced) > limit:
            await _refuse(send, 413, _too_large(limit))  # unread: the client may stop sending
            return
        received = 0
        started = body_done = False
        deadline = asyncio.get_running_loop().time() + self.timeout_s

        async def counted() -> Message:
            nonlocal received, body_done
            if body_done:  # afterwards the app only listens for the client leaving
                return await receive()
            left = deadline - asyncio.get_running_loop().time()
            try:
                message = await asyncio.wait_for(receive(), max(left, 0.0))
            except TimeoutError:
                raise HTTPException(408, _too_slow(self.timeout_s)) from None
            if message["type"] == "http.request":
                received += len(message.get("body", b""))
                if received > limit:
                    raise HTTPException(413, _too_large(limit))
                body_done = not message.get("more_body", False)
            return message

        async def watched(message: Message) -> None:
            nonlocal started
            started = started or message["type"] == "http.response.start"
            await send(message)

        try:
            await self.app(scope, counted, watched)
        except HTTPException as exc:  # raised while reading, outside FastAPI's handlers
            if exc.status_code not in (408, 413) or started:
                raise
            await _refuse(send, exc.status_code, str(exc.detail))


def _too_slow(timeout_s: float) -> str:
    return f"request body not all sent within {timeout_s:g} s: refused"


async def _refuse(send: Send, status: int, detail: str) -> None:
    body = json.dumps({"detail": detail}).encode()
    await send(
        {
            "type": "http.response.start",
            "status": status,
            "headers": [
                (b"content-type", b"application/json"),
                (b"content-length", str(len(body)).encode()),
                (b"connection", b"close"),
            ],
        }
    )
    await send({"type": "http.response.body", "body": body})
