"""Records name the therapist who acted, not whatever a request claims."""

from __future__ import annotations

from fastapi.testclient import TestClient

from server.store.models import SessionRow
from tests.api.helpers import create_session, receive_until, wait_state
from tests.conftest import services_of


def test_sessions_and_overrides_are_filed_under_the_logged_in_therapist(
    client: TestClient,
) -> None:
    sid = create_session(client)["session_id"]
    client.post(f"/api/sessions/{sid}/start")
    wait_state(client, sid, lambda s: s["phase"] in ("demonstrate", "wait"))
    body = {"outcome": "prompted_correct", "by": "someone else"}
    assert client.post(f"/api/sessions/{sid}/override", json=body).status_code == 200
    trial = client.get(f"/api/sessions/{sid}/trials").json()[0]
    assert trial["overridden_by"] == "Administrator"

    with client.websocket_connect("/ws/dashboard") as ws:
        command = {"action": "override", "session_id": sid, "outcome": "incorrect", "by": "x"}
        ws.send_json({"topic": "command", "payload": command})
        replaced = receive_until(ws, "trial", lambda t: t["outcome"] == "incorrect")
        assert replaced["overridden_by"] == "Administrator"
    client.post(f"/api/sessions/{sid}/stop")

    store = services_of(client).store
    assert store is not None
    with store.sessions() as db:
        row = db.get(SessionRow, sid)
        assert row is not None and row.therapist_id is not None
