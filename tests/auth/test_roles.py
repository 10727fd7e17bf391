"""Roles: an admin runs accounts, pairing and erasure and sees every child; a therapist sees
the children they added and those shared with them, on REST and on the dashboard's socket,
and may still pause and stop any session (a stop only makes things safer)."""

from __future__ import annotations

from typing import Any

import pytest
from fastapi.testclient import TestClient

from tests.api.helpers import create_session, receive_until, wait_state
from tests.conftest import api_token, services_of

PASSWORD = "a long enough password"


def _therapist(client: TestClient, username: str) -> dict[str, str]:
    """The headers of a new therapist account's API token."""
    accounts = services_of(client).accounts
    assert accounts is not None
    made = accounts.create(username, PASSWORD)
    assert made.role == "therapist"
    return {"Authorization": f"Bearer {accounts.create_token(made.therapist_id, 'tests')[1]}"}


@pytest.fixture
def team(anonymous: TestClient) -> dict[str, dict[str, str]]:
    """Headers of three accounts: the admin, and two therapists, ana and ben."""
    return {
        "admin": {"Authorization": f"Bearer {api_token(anonymous)}"},
        "ana": _therapist(anonymous, "ana"),
        "ben": _therapist(anonymous, "ben"),
    }


def _child(client: TestClient, who: dict[str, str], name: str = "Lina") -> dict[str, Any]:
    made = client.post("/api/children", json={"display_name": name}, headers=who)
    assert made.status_code == 201, made.text
    child: dict[str, Any] = made.json()
    return child


def _session_of_anas(client: TestClient, ana: dict[str, str]) -> tuple[dict[str, Any], str]:
    """Ana's child Lina, and a session with her (not started); the session's id."""
    lina = _child(client, ana)
    made = client.post(
        "/api/sessions", json={"child_id": lina["id"], "rhyme_id": "mains-en-lair"}, headers=ana
    )
    assert made.status_code == 201, made.text
    return lina, str(made.json()["session_id"])


def _anas_session_playing(client: TestClient, ana: dict[str, str]) -> None:
    """A session with Ana's child Lina, started by Ana."""
    _, sid = _session_of_anas(client, ana)
    client.post(f"/api/sessions/{sid}/start", headers=ana)


def test_a_therapist_sees_only_their_own_children_until_one_is_shared(
    anonymous: TestClient, team: dict[str, dict[str, str]]
) -> None:
    ana, ben, admin = team["ana"], team["ben"], team["admin"]
    lina = _child(anonymous, ana)
    _child(anonymous, ben, "Tom")
    path = f"/api/children/{lina['id']}"
    names = [c["display_name"] for c in anonymous.get("/api/children", headers=ben).json()]
    assert names == ["Tom"]
    assert sorted(c["display_name"] for c in anonymous.get("/api/children", headers=admin).json())
    for url in (
        path,
        f"{path}/report",
        f"{path}/export.json",
        f"{path}/trials.csv",
        f"{path}/samples",
        f"/reports/children/{lina['id']}",
    ):
        # Not even told that the child exists: the answer of an unknown child.
        answer = anonymous.get(url, headers=ben)
        assert answer.status_code == 404, (url, answer.text)
        assert anonymous.get(url, headers=ana).status_code == 200, url
        assert anonymous.get(url, headers=admin).status_code == 200, url
    assert anonymous.patch(path, json={"notes": "x"}, headers=ben).status_code == 404
    refused = anonymous.post(
        "/api/sessions",
        json={"child_id": lina["id"], "rhyme_id": "mains-en-lair"},
        headers=ben,
    )
    assert refused.status_code == 422 and "no child" in refused.json()["detail"]
    # Shared by its therapist: ben sees Lina, her reports, and runs sessions with her.
    shared = anonymous.put(f"{path}/shared-with/ben", headers=ana)
    assert shared.status_code == 200 and shared.json()["username"] == "ben"
    assert anonymous.get(path, headers=ben).status_code == 200
    assert anonymous.get(f"{path}/report", headers=ben).status_code == 200
    listed = anonymous.get(f"{path}/shared-with", headers=ben).json()
    assert [g["username"] for g in listed] == ["ben"]
    # Ben may not share further what is not his; ana stops sharing, and Lina is gone again.
    assert anonymous.put(f"{path}/shared-with/ben", headers=ben).status_code == 403
    assert anonymous.delete(f"{path}/shared-with/ben", headers=ana).status_code == 204
    assert anonymous.get(path, headers=ben).status_code == 404
    assert anonymous.put(f"{path}/shared-with/nobody", headers=ana).status_code == 404


def test_only_an_admin_erases_a_child_or_makes_a_new_pairing(
    anonymous: TestClient, team: dict[str, dict[str, str]]
) -> None:
    ana, admin = team["ana"], team["admin"]
    lina = _child(anonymous, ana)
    erase = f"/api/children/{lina['id']}?confirm={lina['code']}"
    refused = anonymous.delete(erase, headers=ana)
    assert refused.status_code == 403 and "admin" in refused.json()["detail"]
    assert anonymous.get(f"/api/children/{lina['id']}", headers=ana).status_code == 200
    pairing = services_of(anonymous).pairing_token
    assert anonymous.post("/api/auth/pairing", headers=ana).status_code == 403
    assert services_of(anonymous).pairing_token == pairing
    # Reading the tablet's address is everyone's: a therapist pairs the tablet for a session.
    assert anonymous.get("/api/auth/pairing", headers=ana).status_code == 200
    assert anonymous.get("/api/auth/me", headers=ana).json()["role"] == "therapist"
    assert anonymous.delete(erase, headers=admin).status_code == 204
    assert anonymous.post("/api/auth/pairing", headers=admin).status_code == 200


def test_a_session_of_another_therapist_is_hidden_but_pause_and_stop_work(
    anonymous: TestClient, team: dict[str, dict[str, str]]
) -> None:
    ana, ben = team["ana"], team["ben"]
    lina = _child(anonymous, ana)
    anonymous.headers.update(ana)
    session = create_session(anonymous, child_id=lina["id"], child_name=None)
    sid = session["session_id"]
    assert session["child_name"] == "Lina"
    assert anonymous.post(f"/api/sessions/{sid}/start").status_code == 200
    anonymous.headers.pop("Authorization")
    assert anonymous.get("/api/sessions", headers=ben).json() == []
    assert anonymous.get(f"/api/sessions/{sid}", headers=ben).status_code == 404
    assert anonymous.get(f"/api/sessions/{sid}/trials", headers=ben).status_code == 404
    assert anonymous.post(f"/api/sessions/{sid}/skip", headers=ben).status_code == 404
    paused = anonymous.post(f"/api/sessions/{sid}/pause", headers=ben)
    assert paused.status_code == 200, paused.text
    assert paused.json()["private"] is True and "Lina" not in paused.text
    anonymous.headers.update(ana)
    wait_state(anonymous, sid, lambda s: s["status"] == "paused")
    anonymous.headers.pop("Authorization")
    assert anonymous.post(f"/api/sessions/{sid}/stop", headers=ben).status_code == 200
    stored = anonymous.get("/api/history", headers=ben).json()
    assert stored == []
    assert [s["session_id"] for s in anonymous.get("/api/history", headers=ana).json()] == [sid]
    assert anonymous.get(f"/api/history/{sid}", headers=ben).status_code == 404
    assert anonymous.get(f"/reports/sessions/{sid}", headers=ben).status_code == 404


def test_a_dashboard_shows_nothing_of_a_child_it_does_not_see_and_follows_a_share(
    anonymous: TestClient, team: dict[str, dict[str, str]]
) -> None:
    ana, ben = team["ana"], team["ben"]
    lina, sid = _session_of_anas(anonymous, ana)
    with anonymous.websocket_connect("/ws/dashboard", headers=ben) as ws:
        state = receive_until(ws, "state", lambda p: p.get("session_id") == sid)
        assert state["private"] is True and state["child_name"] is None
        assert state["line"] is None and "rhyme_title" not in state
        ws.send_json({"topic": "command", "payload": {"action": "start"}})
        refused = receive_until(ws, "error")
        assert "not one of yours" in refused["reason"]
        assert anonymous.get(f"/api/sessions/{sid}", headers=ana).json()["status"] == "ready"
        # Shared now: the same open page is sent the whole state, the child's name with it.
        anonymous.put(f"/api/children/{lina['id']}/shared-with/ben", headers=ana)
        whole = receive_until(ws, "state", lambda p: not p.get("private"))
        assert whole["child_name"] == "Lina" and whole["line"] is not None
        ws.send_json({"topic": "command", "payload": {"action": "start"}})
        receive_until(ws, "state", lambda p: p["status"] == "running")


def test_a_private_dashboard_still_pauses_the_session_playing(
    anonymous: TestClient, team: dict[str, dict[str, str]]
) -> None:
    ben = team["ben"]
    _anas_session_playing(anonymous, team["ana"])
    with anonymous.websocket_connect("/ws/dashboard", headers=ben) as ws:
        first = receive_until(ws, "state")
        assert first["private"] is True and first["status"] == "running"
        ws.send_json({"topic": "command", "payload": {"action": "pause"}})
        paused = receive_until(ws, "state", lambda p: p["status"] == "paused")
        assert paused["private"] is True and "trial_count" not in paused


def test_the_last_admin_cannot_be_made_a_therapist_or_disabled(anonymous: TestClient) -> None:
    from server.auth.accounts import AccountError

    accounts = services_of(anonymous).accounts
    assert accounts is not None
    with pytest.raises(AccountError, match="last admin"):
        accounts.set_role("admin", "therapist")
    with pytest.raises(AccountError, match="last admin"):
        accounts.set_active("admin", False)
    accounts.create("chloe", PASSWORD, role="admin")
    accounts.set_role("admin", "therapist")
    found = accounts.find("admin")
    assert found is not None and found.role == "therapist"


def test_anyone_stops_a_session_but_only_who_sees_it_releases_the_stop(
    anonymous: TestClient, team: dict[str, dict[str, str]]
) -> None:
    ana, ben = team["ana"], team["ben"]
    _anas_session_playing(anonymous, ana)
    stopped = anonymous.post("/api/robot/emergency-stop", headers=ben)
    assert stopped.status_code == 200 and stopped.json()["latched"] is True
    stop_id = stopped.json()["stop_id"]
    refused = anonymous.post("/api/robot/release", headers=ben, json={"stop_id": stop_id})
    assert refused.status_code == 403 and "not one of yours" in refused.json()["detail"]
    with anonymous.websocket_connect("/ws/dashboard", headers=ben) as ws:
        ws.send_json({"topic": "command", "payload": {"action": "release", "stop_id": stop_id}})
        assert "not one of yours" in receive_until(ws, "error")["reason"]
    assert services_of(anonymous).robot.stop_latched
    released = anonymous.post("/api/robot/release", headers=ana, json={"stop_id": stop_id})
    assert released.status_code == 200 and released.json()["latched"] is False
