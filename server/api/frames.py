"""Size and nesting limits on the sockets' incoming frames, checked before any parsing.

Python's JSON parser recurses once per nested array or object: a frame of 100,000 ``[``
raises ``RecursionError`` in the hub, which is not a parse error it expects, and the socket
dropped. This ASGI middleware sits in front of every WebSocket: a text frame that is too
large or nested too deep never reaches the app; the page gets an ``error`` reply, as for
any refused message, and its socket stays open.
"""

from __future__ import annotations

import logging
import re

from starlette.types import ASGIApp, Message, Receive, Scope, Send

from server.asgi import ScopeMiddleware
from server.pages.hub import encode
from server.vision.cameras.browser.limits import MAX_JPEG_BYTES

logger = logging.getLogger(__name__)

# The largest message is a camera frame: its JPEG in base64 (4 characters per 3 bytes),
# plus the envelope. The camera_frame handler gives its own, clearer reason up to there.
MAX_FRAME_CHARS = 4 * (MAX_JPEG_BYTES // 3 + 1) + 64 * 1024
# Without the browser's camera no page sends more than a command: a frame over this is
# refused by the socket's own reader from its header, never read (four pages flooding
# camera-sized frames at a server with no use for them held its loop for 400 ms at a time).
SMALL_FRAME_CHARS = 64 * 1024
# The pages' messages nest three or four levels; 32 is far above and far below recursion.
MAX_DEPTH = 32
# No message has this many arrays and objects: refused without measuring its depth.
MAX_CONTAINERS = 4096
# Linear by construction: escapes go first (each match eats two characters), then a string
# is a quote to the next quote. One pattern for both ('"(?:[^"\\]|\\.)*"') backtracks on
# unterminated strings full of escaped quotes: 32 KB of them froze the loop for 7 s.
_ESCAPE = re.compile(r"\\.", re.DOTALL)
_STRING = re.compile(r'"[^"]*"')
_NOT_BRACKET = re.compile(r"[^\[\]{}]+")


def nesting_depth(text: str) -> int:
    """How deep arrays and objects nest in a JSON text (brackets in strings do not count).

    Linear, without recursion; it does not validate the JSON (the parser does that next:
    an escape outside a string, dropped here, is an error there).
    """
    if text.count("[") + text.count("{") == 0:
        return 0
    brackets = _NOT_BRACKET.sub("", _STRING.sub("", _ESCAPE.sub("", text)))
    depth = deepest = 0
    for char in brackets:
        if char in "[{":
            depth += 1
            deepest = max(deepest, depth)
        else:
            depth -= 1
    return deepest


def frame_limit(camera_kind: str) -> int:
    """The largest socket frame a server with this kind of camera reads, in characters."""
    return MAX_FRAME_CHARS if camera_kind == "browser" else SMALL_FRAME_CHARS


def refusal(text: str, limit: int = MAX_FRAME_CHARS) -> str | None:
    """Why a text frame is refused before parsing, or None when it may be parsed."""
    if len(text) > limit:
        return f"message over {limit // 1024} KiB: refused unread"
    opened = text.count("[") + text.count("{")
    if opened > MAX_CONTAINERS:
        return f"message with over {MAX_CONTAINERS} arrays and objects: refused unread"
    # No deeper than the brackets opened: most messages (a camera frame) need no measuring.
    if opened > MAX_DEPTH and nesting_depth(text) > MAX_DEPTH:
        return f"message nested over {MAX_DEPTH} levels deep: refused unread"
    return None


class FrameLimits(ScopeMiddleware):
    """Refuses over-large or over-nested WebSocket text frames with an ``error`` reply."""

    scope_type = "websocket"

    def __init__(self, app: ASGIApp, *, limit: int = MAX_FRAME_CHARS) -> None:
        """Args:
        app: the app behind.
        limit: the largest frame, in characters (:func:`frame_limit`).
        """
        super().__init__(app)
        self.limit = limit

    async def handle(self, scope: Scope, receive: Receive, send: Send) -> None:
        """Serve the socket, refusing each frame over the limits."""

        async def checked_receive() -> Message:
            while True:
                message = await receive()
                text = message.get("text") if message["type"] == "websocket.receive" else None
                reason = refusal(text, self.limit) if isinstance(text, str) else None
                if reason is None:
                    return message
                logger.info("socket %s: %s", scope.get("path"), reason)
                await send({"type": "websocket.send", "text": encode("error", {"reason": reason})})

        await self.app(scope, checked_receive, send)
