"""A socket ends with the credential that opened it: a logout, an expired login, a revoked
token, a new tablet pairing close it (code 4401), and nothing more reaches the page."""

from __future__ import annotations

import pytest
from fastapi.testclient import TestClient
from sqlalchemy import update
from starlette.websockets import WebSocketDisconnect

from server.api.guards.socket_logins import LOGIN_ENDED, end_ended
from server.store.models import LoginSession, utcnow
from tests.api.helpers import receive_until
from tests.auth.test_stop_door import log_in
from tests.conftest import api_token, services_of


def _closed_code(ws: object) -> int:
    """Read until the server closes the socket; its close code."""
    with pytest.raises(WebSocketDisconnect) as closed:
        for _ in range(500):
            ws.receive_json()  # type: ignore[attr-defined]
    return closed.value.code


def _sweep(client: TestClient) -> int:
    """The periodic check, now (it runs every 30 s on its own)."""
    services = services_of(client)
    portal = client.portal
    assert portal is not None
    ended: int = portal.call(end_ended, services)
    return ended


def test_a_logout_closes_the_dashboard_socket_opened_with_that_login(
    anonymous: TestClient,
) -> None:
    log_in(anonymous)
    with anonymous.websocket_connect("/ws/dashboard") as ws:
        receive_until(ws, "state")
        anonymous.post("/logout", follow_redirects=False)
        assert _closed_code(ws) == LOGIN_ENDED
    # The stop still works from that page (its own door); nothing else does.
    assert anonymous.post("/api/robot/emergency-stop").status_code == 200
    assert anonymous.get("/api/sessions").status_code == 401


def test_an_expired_login_is_closed_at_the_next_check_and_a_live_one_is_kept(
    anonymous: TestClient,
) -> None:
    log_in(anonymous)
    with anonymous.websocket_connect("/ws/dashboard") as ws:
        receive_until(ws, "state")
        assert _sweep(anonymous) == 0, "a login still valid keeps its socket"
        store = services_of(anonymous).store
        assert store is not None
        with store.sessions.begin() as db:
            db.execute(update(LoginSession).values(expires_at=utcnow()))
        assert _sweep(anonymous) == 1
        assert _closed_code(ws) == LOGIN_ENDED


def test_a_revoked_token_closes_its_socket(anonymous: TestClient) -> None:
    accounts = services_of(anonymous).accounts
    assert accounts is not None
    admin = accounts.find("admin")
    assert admin is not None
    token_id, token = accounts.create_token(admin.therapist_id, "script")
    other = {"Authorization": f"Bearer {api_token(anonymous)}"}
    with anonymous.websocket_connect(
        "/ws/dashboard", headers={"Authorization": f"Bearer {token}"}
    ) as ws:
        receive_until(ws, "state")
        assert anonymous.delete(f"/api/auth/tokens/{token_id}", headers=other).status_code == 204
        assert _closed_code(ws) == LOGIN_ENDED


def test_a_new_pairing_closes_the_tablets_paired_with_the_old_one(anonymous: TestClient) -> None:
    old = services_of(anonymous).pairing_token
    admin = {"Authorization": f"Bearer {api_token(anonymous)}"}
    with anonymous.websocket_connect(f"/ws/tablet?pair={old}") as ws:
        receive_until(ws, "state")
        assert anonymous.post("/api/auth/pairing", headers=admin).status_code == 200
        assert _closed_code(ws) == LOGIN_ENDED
