"""Children's records over REST with the real app, and sessions filed under a child."""

from __future__ import annotations

import re
from datetime import date
from typing import Any

from fastapi.testclient import TestClient
from sqlalchemy import select

from server.services import Services
from server.store.models import SessionRow
from tests.api.helpers import create_session


def _add(client: TestClient, **fields: Any) -> dict[str, Any]:
    response = client.post("/api/children", json={"display_name": "Léo", **fields})
    assert response.status_code == 201, response.text
    child: dict[str, Any] = response.json()
    return child


def _row(client: TestClient, session_id: str) -> SessionRow:
    services: Services = client.app.state.services  # type: ignore[attr-defined]
    assert services.store is not None
    with services.store.sessions() as db:
        row = db.scalar(select(SessionRow).where(SessionRow.id == session_id))
        assert row is not None
        return row


def test_a_child_is_added_listed_read_and_changed(client: TestClient) -> None:
    child = _add(client, birth_year=2019, preferred_language="en", hold_s=1.5, notes="likes red")
    assert re.fullmatch(r"C-[2-9A-HJ-NP-Z]{4}", child["code"]), child["code"]
    assert child["display_name"] == "Léo" and child["birth_year"] == 2019
    assert child["response_window_s"] is None and child["hold_s"] == 1.5
    assert child["session_count"] == 0
    other = _add(client, display_name="Ana", code="P-017")
    assert other["code"] == "P-017"
    listed = client.get("/api/children").json()
    assert [c["display_name"] for c in listed] == ["Ana", "Léo"]  # by name
    assert client.get(f"/api/children/{child['id']}").json() == child
    changed = client.patch(
        f"/api/children/{child['id']}", json={"response_window_s": 6, "hold_s": None}
    )
    assert changed.status_code == 200, changed.text
    body = changed.json()
    assert body["response_window_s"] == 6 and body["hold_s"] is None
    assert body["notes"] == "likes red" and body["code"] == child["code"]  # kept
    assert client.get(f"/api/children/{child['id']}").json()["response_window_s"] == 6


def test_generated_codes_differ(client: TestClient) -> None:
    codes = {_add(client, display_name=f"Child {i}")["code"] for i in range(5)}
    assert len(codes) == 5


def test_a_duplicate_code_is_409_with_a_reason(client: TestClient) -> None:
    first = _add(client, code="C-AAAA")
    again = client.post("/api/children", json={"display_name": "Ana", "code": "C-AAAA"})
    assert again.status_code == 409
    assert "C-AAAA" in again.json()["detail"]
    other = _add(client, display_name="Ana")
    taken = client.patch(f"/api/children/{other['id']}", json={"code": "C-AAAA"})
    assert taken.status_code == 409 and "C-AAAA" in taken.json()["detail"]
    same = client.patch(f"/api/children/{first['id']}", json={"code": "C-AAAA"})
    assert same.status_code == 200  # its own code is not a duplicate


def test_bad_bodies_are_422_with_a_reason(client: TestClient) -> None:
    this_year = date.today().year
    bad = [
        {},
        {"display_name": ""},
        {"display_name": "x" * 61},
        {"display_name": "Léo", "colour": "blue"},
        {"display_name": "Léo", "response_window_s": 0},
        {"display_name": "Léo", "response_window_s": 121},
        {"display_name": "Léo", "hold_s": -1},
        {"display_name": "Léo", "hold_s": 11},
        {"display_name": "Léo", "preferred_language": "FR"},
        {"display_name": "Léo", "preferred_language": "fra"},
        {"display_name": "Léo", "birth_year": 1850},
        {"display_name": "Léo", "birth_year": this_year + 1},
        {"display_name": "Léo", "code": "has space"},
    ]
    for body in bad:
        response = client.post("/api/children", json=body)
        assert response.status_code == 422, body
        assert response.json()["detail"]
    child = _add(client)
    for body in ({"hold_s": 20}, {"nickname": "L"}, {"display_name": ""}):
        response = client.patch(f"/api/children/{child['id']}", json=body)
        assert response.status_code == 422, body
    assert client.get("/api/children").json() == [child]  # nothing half-stored


def test_an_unknown_child_is_404(client: TestClient) -> None:
    assert client.get("/api/children/999").status_code == 404
    response = client.patch("/api/children/999", json={"hold_s": 1})
    assert response.status_code == 404
    assert "999" in response.json()["detail"]


def test_a_session_for_a_child_takes_its_name_and_timings(client: TestClient) -> None:
    child = _add(client, display_name="Mila", response_window_s=5, hold_s=1.0)
    state = create_session(client, child_name=None, child_id=child["id"])
    assert state["child_name"] == "Mila"
    assert state["response_window_s"] == 5
    row = _row(client, state["session_id"])
    assert row.child_id == child["id"] and row.settings["hold_s"] == 1.0
    assert client.get(f"/api/children/{child['id']}").json()["session_count"] == 1


def test_explicit_request_values_win_over_the_childs(client: TestClient) -> None:
    child = _add(client, display_name="Mila", response_window_s=5, preferred_language="en")
    state = create_session(
        client, child_name="Mimi", child_id=child["id"], response_window_s=3, language="fr"
    )
    assert state["child_name"] == "Mimi"
    assert state["response_window_s"] == 3 and state["language"] == "fr"
    plain = create_session(client, child_name=None, child_id=child["id"])
    assert plain["language"] == "en"  # the child's preferred language
    assert plain["response_window_s"] == 5


def test_the_servers_defaults_fill_what_the_child_leaves_open(client: TestClient) -> None:
    child = _add(client, display_name="Mila")
    state = create_session(client, child_name=None, child_id=child["id"])
    assert state["response_window_s"] == 2.0  # the test server's default
    assert _row(client, state["session_id"]).settings["hold_s"] == 0.2


def test_a_session_for_an_unknown_child_is_refused(client: TestClient) -> None:
    body = {"child_id": 999, "rhyme_id": "mains-en-lair"}
    response = client.post("/api/sessions", json=body)
    assert response.status_code == 422
    assert "999" in response.json()["detail"]
    nobody = client.post("/api/sessions", json={"rhyme_id": "mains-en-lair"})
    assert nobody.status_code == 422
    assert "child_name" in str(nobody.json()["detail"])
    assert client.get("/api/sessions").json() == []


def test_the_children_page_and_the_dashboards_child_picker_are_served(
    client: TestClient,
) -> None:
    page = client.get("/children")
    assert page.status_code == 200
    assert "/static/children.js" in page.text and 'id="child-form"' in page.text
    script = client.get("/static/children.js").text
    assert "/reports/children/" in script and "/personalise" in script
    dashboard = client.get("/dashboard").text
    assert 'href="/children"' in dashboard and 'id="child-select"' in dashboard
    assert 'id="interrupted-list"' in dashboard
