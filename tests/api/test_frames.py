"""Socket frames too large or nested too deep: refused unread, with a reply; the socket stays."""

from __future__ import annotations

import json
import time

import pytest
from fastapi.testclient import TestClient

from server.api.frames import (
    MAX_DEPTH,
    MAX_FRAME_CHARS,
    SMALL_FRAME_CHARS,
    frame_limit,
    nesting_depth,
    refusal,
)
from tests.api.helpers import receive_until

DEEP = "[" * 100_000 + "]" * 100_000


@pytest.mark.parametrize("path", ["/ws/tablet", "/ws/dashboard"])
def test_a_deeply_nested_frame_is_refused_and_the_socket_stays(
    client: TestClient, path: str
) -> None:
    with client.websocket_connect(path) as ws:
        receive_until(ws, "state")
        ws.send_text(DEEP)
        assert "refused unread" in receive_until(ws, "error")["reason"]
        nested = {"topic": "hello", "payload": {"x": json.loads("[" * 40 + "]" * 40)}}
        ws.send_text(json.dumps(nested))
        assert f"over {MAX_DEPTH} levels" in receive_until(ws, "error")["reason"]
        # No browser camera here: nothing larger than a command is read.
        ws.send_text("x" * (SMALL_FRAME_CHARS + 1))
        assert "over 64 KiB: refused unread" in receive_until(ws, "error")["reason"]
        ws.send_json({"topic": "hello", "payload": {}})
        assert receive_until(ws, "state")["status"] == "idle"  # still connected


def test_depth_ignores_brackets_in_strings() -> None:
    assert nesting_depth('{"topic": "[[[[[[", "payload": {"a": [1, [2]]}}') == 4
    assert nesting_depth('"\\"[[[["') == 0
    assert nesting_depth(DEEP) == 100_000


def test_the_check_is_linear_on_strings_full_of_escaped_quotes() -> None:
    """A 32 KB frame of this once froze the loop for 7 s (the check backtracked)."""
    quotes = '{"topic":"hello","payload":{"x":"' + '\\"' * 16_000
    biggest = '{"topic":"hello","payload":{"x":"' + '\\"[' * (MAX_FRAME_CHARS // 3 - 20)
    for text in (quotes, biggest, biggest + '"}}'):
        started = time.perf_counter()
        assert refusal(text) is None or "refused unread" in str(refusal(text))
        # Generous for a loaded machine; quadratic took seconds at 32 KB, hours at 2.8 MB.
        assert time.perf_counter() - started < 1.0
    assert nesting_depth('["a\\\\", ["b"]]') == 2, "an escaped backslash ends no string"
    assert nesting_depth('["\\"]", [[1]]]') == 3


def test_only_a_server_with_the_browser_camera_reads_camera_sized_frames() -> None:
    assert frame_limit("browser") == MAX_FRAME_CHARS
    for camera in ("sim-child", "sim-child:3", "webcam:0", "naoqi", "file:clip.mp4"):
        assert frame_limit(camera) == SMALL_FRAME_CHARS, camera
    frame = '{"topic":"camera_frame","payload":{"jpeg":"' + "A" * 100_000 + '"}}'
    assert refusal(frame, frame_limit("browser")) is None
    assert "refused unread" in str(refusal(frame, frame_limit("sim-child")))
