"""A size limit on request bodies, enforced while they are read: before parsing, before the
credential is checked, before anything else costs the server memory or time.

FastAPI reads and parses a JSON body before it runs the route's dependencies (the login
check among them), so without a limit anyone could make the server hold and parse 500 MB
before answering 401. A body announced larger than its route's limit is refused at once,
unread; one that grows past it as it arrives (chunked, or a lying Content-Length) is cut
there. Either way the answer is a 413 that says the limit.
"""

from __future__ import annotations

import json
import re

from starlette.datastructures import Headers
from starlette.exceptions import HTTPException
from starlette.types import ASGIApp, Message, Receive, Scope, Send

# Every form and JSON body of the API is a few KB; the notes field is the longest text.
DEFAULT_LIMIT = 1024 * 1024
# A classifier trained offline and uploaded for a child (server/api/personalise.py).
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


class BodyLimit:
    """Answers 413 to a body over its route's limit, reading at most the limit."""

    def __init__(self, app: ASGIApp) -> None:
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        limit = limit_for(scope["method"], scope["path"])
        announced = Headers(scope=scope).get("content-length", "")
        if announced.isdigit() and int(announced) > limit:
            await _refuse(send, limit)  # unread: the client may stop sending
            return
        received = 0
        started = False

        async def counted() -> Message:
            nonlocal received
            message = await receive()
            if message["type"] == "http.request":
                received += len(message.get("body", b""))
                if received > limit:
                    raise HTTPException(413, _too_large(limit))
            return message

        async def watched(message: Message) -> None:
            nonlocal started
            started = started or message["type"] == "http.response.start"
            await send(message)

        try:
            await self.app(scope, counted, watched)
        except HTTPException as exc:  # raised while reading, outside FastAPI's handlers
            if exc.status_code != 413 or started:
                raise
            await _refuse(send, limit)


async def _refuse(send: Send, limit: int) -> None:
    body = json.dumps({"detail": _too_large(limit)}).encode()
    await send(
        {
            "type": "http.response.start",
            "status": 413,
            "headers": [
                (b"content-type", b"application/json"),
                (b"content-length", str(len(body)).encode()),
                (b"connection", b"close"),
            ],
        }
    )
    await send({"type": "http.response.body", "body": body})
