"""The tablet: paired by a token, it sees the picture and praise, and can drive nothing."""

from __future__ import annotations

import pytest
from fastapi.testclient import TestClient
from starlette.websockets import WebSocketDisconnect

from tests.api.helpers import create_session, receive_until
from tests.conftest import services_of


def _pairing_url(client: TestClient) -> str:
    url: str = client.get("/api/auth/pairing").json()["tablet_url"]
    return url


def test_an_unpaired_screen_is_told_so(anonymous: TestClient) -> None:
    page = anonymous.get("/tablet")
    assert page.status_code == 403
    # In the clinic's language, with what to do: the pairing address on the Account page.
    language = services_of(anonymous).manager.default_language()
    said = {"fr": "pas encore reliée", "en": "not paired"}[language]
    where = {"fr": "« compte »", "en": "Account"}[language]
    assert said in page.text and where in page.text
    assert anonymous.get("/tablet?pair=guess").status_code == 403


def test_the_pairing_address_pairs_the_tablet_for_its_page_and_socket(
    client: TestClient, anonymous: TestClient
) -> None:
    del anonymous  # the same app: build the stranger from the client's app instead
    url = _pairing_url(client)
    assert "/tablet?pair=" in url
    tablet = TestClient(client.app)  # a device with no therapist credential
    query = url.split("/tablet", 1)[1]
    paired = tablet.get(f"/tablet{query}", follow_redirects=False)
    assert paired.status_code == 303 and paired.headers["location"] == "/tablet"
    assert "comptine_tablet" in paired.headers["set-cookie"]
    assert tablet.get("/tablet").status_code == 200
    # Paired is not logged in: no data, no control.
    assert tablet.get("/api/sessions").status_code == 401
    assert tablet.get("/dashboard", follow_redirects=False).status_code == 303

    sid = create_session(client, child_name="Noé")["session_id"]
    with tablet.websocket_connect("/ws/tablet") as ws:
        state = receive_until(ws, "state", lambda p: p.get("session_id") == sid)
        # What the child's screen needs, nothing about the child or the session's settings.
        assert "child_name" not in state and "alert" not in state
        assert set(state) <= {
            "session_id",
            "status",
            "phase",
            "line",
            "highlight",
            "language",
            "ending",
        }
        ws.send_json({"topic": "command", "payload": {"action": "start", "session_id": sid}})
        assert "may not send" in receive_until(ws, "error")["reason"]
    assert client.get(f"/api/sessions/{sid}").json()["status"] == "ready"
    tablet.close()


def test_a_new_pairing_address_unpairs_the_old_tablet(client: TestClient) -> None:
    old = _pairing_url(client).split("pair=", 1)[1]
    new = client.post("/api/auth/pairing").json()["tablet_url"].split("pair=", 1)[1]
    assert new != old and services_of(client).pairing_token == new
    tablet = TestClient(client.app, cookies={"comptine_tablet": old})
    assert tablet.get("/tablet").status_code == 403
    with pytest.raises(WebSocketDisconnect), tablet.websocket_connect("/ws/tablet"):
        pass
    tablet.cookies.set("comptine_tablet", new)
    assert tablet.get("/tablet").status_code == 200
    tablet.close()


def test_the_dashboard_socket_refuses_another_sites_page(client: TestClient) -> None:
    evil = {"Origin": "http://evil.example"}
    with (
        pytest.raises(WebSocketDisconnect) as refused,
        client.websocket_connect("/ws/dashboard", headers=evil),
    ):
        pass
    assert refused.value.code == 1008
    with client.websocket_connect("/ws/dashboard", headers={"Origin": "http://testserver"}) as ws:
        assert ws.receive_json()["topic"] == "state"
