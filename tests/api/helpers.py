"""Small helpers for API and WebSocket tests."""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any, Protocol

from fastapi.testclient import TestClient


class Socket(Protocol):
    def receive_json(self) -> Any: ...


def receive_until(
    ws: Socket, topic: str, match: Callable[[dict[str, Any]], bool] | None = None, limit: int = 500
) -> dict[str, Any]:
    """The payload of the next ``topic`` message (that ``match`` accepts), skipping others."""
    for _ in range(limit):
        message = ws.receive_json()
        if message["topic"] == topic and (match is None or match(message["payload"])):
            payload: dict[str, Any] = message["payload"]
            return payload
    raise AssertionError(f"no {topic!r} message in {limit}")


def create_session(client: TestClient, **fields: Any) -> dict[str, Any]:
    """POST /api/sessions with defaults; returns the new session's state."""
    body = {"child_name": "Léo", "rhyme_id": "mains-en-lair", **fields}
    response = client.post("/api/sessions", json=body)
    assert response.status_code == 201, response.text
    state: dict[str, Any] = response.json()
    return state


def wait_state(
    client: TestClient, session_id: str, ok: Callable[[dict[str, Any]], bool], timeout: float = 10.0
) -> dict[str, Any]:
    """Poll GET /api/sessions/{id} until ``ok(state)``."""
    end = time.monotonic() + timeout
    while True:
        state: dict[str, Any] = client.get(f"/api/sessions/{session_id}").json()
        if ok(state):
            return state
        if time.monotonic() > end:
            raise AssertionError(f"timed out; state: {state}")
        time.sleep(0.05)
