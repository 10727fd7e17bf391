"""The embedded demo: the first page to open starts a session with the simulated child."""

from __future__ import annotations

from pathlib import Path

from tests.api.helpers import receive_until
from tests.conftest import fast_settings, open_client


def test_the_first_page_starts_the_demo_once(tmp_path: Path) -> None:
    with open_client(fast_settings(tmp_path, demo=True)) as client:
        assert client.get("/api/sessions").json() == []
        with client.websocket_connect("/ws/dashboard") as ws:
            state = receive_until(ws, "state", lambda s: s["status"] == "running")
            assert (state["child_name"], state["rhyme_id"]) == ("Alex", "mains-en-lair")
        sid = state["session_id"]
        client.post(f"/api/sessions/{sid}/stop")
        with client.websocket_connect("/ws/tablet") as ws:
            assert receive_until(ws, "state")["status"] == "ended"
        assert len(client.get("/api/sessions").json()) == 1
