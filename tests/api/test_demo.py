"""The embedded demo: the first page to open prepares a session with the simulated child,
which plays only once the therapist presses Start."""

from __future__ import annotations

from pathlib import Path

from tests.api.helpers import receive_until
from tests.conftest import fast_settings, open_client


def test_the_first_page_prepares_the_demo_once_and_it_waits_for_start(tmp_path: Path) -> None:
    with open_client(fast_settings(tmp_path, demo=True)) as client:
        assert client.get("/api/sessions").json() == []
        with client.websocket_connect("/ws/dashboard") as ws:
            state = receive_until(ws, "state", lambda s: s["session_id"] is not None)
            assert (state["child_name"], state["rhyme_id"]) == ("Alex", "mains-en-lair")
            assert (state["status"], state["phase"]) == ("ready", "idle")  # nothing plays yet
        sid = state["session_id"]
        with client.websocket_connect("/ws/dashboard") as ws:  # a second page: no second demo
            assert receive_until(ws, "state")["session_id"] == sid
        assert client.post(f"/api/sessions/{sid}/start").json()["status"] == "running"
        client.post(f"/api/sessions/{sid}/stop")
        with client.websocket_connect("/ws/tablet") as ws:
            assert receive_until(ws, "state")["status"] == "ended"
        assert len(client.get("/api/sessions").json()) == 1


def test_no_demo_is_set_up_while_an_interrupted_session_waits(tmp_path: Path) -> None:
    """Issue 28, point 2: after a crash the demo would wait for Start over the session to
    resume, and a Start would play it instead."""
    settings = fast_settings(tmp_path, demo=True)
    with open_client(settings) as client:
        with client.websocket_connect("/ws/dashboard") as ws:  # the demo, prepared
            demo = receive_until(ws, "state", lambda s: s["session_id"] is not None)
        assert client.post(f"/api/sessions/{demo['session_id']}/start").status_code == 200
    # The server stopped mid-play: the session is interrupted.
    with open_client(settings) as client:
        waiting = client.get("/api/history", params={"status": "interrupted"}).json()
        assert [s["session_id"] for s in waiting] == [demo["session_id"]]
        with client.websocket_connect("/ws/dashboard") as ws:
            assert receive_until(ws, "state")["session_id"] is None
        assert client.get("/api/sessions").json() == []
