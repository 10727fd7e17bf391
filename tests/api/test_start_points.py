"""A new session of a child on record starts each gesture where their history says
(prompts faded across sessions, any rhyme counting); a therapist may set it instead."""

from __future__ import annotations

from typing import Any

from fastapi.testclient import TestClient

from server.store.models import SessionRow
from tests.conftest import services_of
from tests.reports.helpers import DAY_A, DAY_B, add_session


def _child(client: TestClient) -> int:
    made = client.post("/api/children", json={"display_name": "Amy", "preferred_language": "en"})
    assert made.status_code == 201, made.text
    return int(made.json()["id"])


def _stored_start_points(client: TestClient, session_id: str) -> dict[str, Any]:
    store = services_of(client).store
    assert store is not None
    with store.sessions() as db:
        row = db.get(SessionRow, session_id)
        assert row is not None
        return dict(row.settings.get("start_points", {}))


def _new_session(client: TestClient, **body: Any) -> str:
    made = client.post("/api/sessions", json={"rhyme_id": "mains-en-lair", **body})
    assert made.status_code == 201, made.text
    session_id = str(made.json()["session_id"])
    assert client.post(f"/api/sessions/{session_id}/stop").status_code == 200
    return session_id


def test_a_childs_next_session_starts_each_gesture_where_their_history_says(
    client: TestClient,
) -> None:
    child_id = _child(client)
    store = services_of(client).store
    assert store is not None
    with store.sessions() as db:
        # Hands up: its successes came at the gestural rung; hands on head: independent.
        add_session(
            db,
            "s-1",
            child_id,
            DAY_A,
            [
                ("hands_up", 2, "prompted_correct", 2.0),
                ("hands_on_head", 0, "independent_correct", 1.0),
                ("hands_up", 3, "no_response", None),
                ("hands_up", 2, "prompted_correct", 2.5),
            ],
        )
        db.commit()
    first = _new_session(client, child_id=child_id)
    assert _stored_start_points(client, first) == {"hands_up": {"rung": 2, "delay_s": 0.0}}
    # A session at that rung with a success: the next one waits 2 s before the prompt.
    with store.sessions() as db:
        add_session(
            db,
            "s-2",
            child_id,
            DAY_B,
            [("hands_up", 2, "prompted_correct", 1.0), ("hands_up", 3, "no_response", None)],
            details=[{"start_rung": 2}, {"start_rung": 2}],
        )
        db.commit()
    second = _new_session(client, child_id=child_id)
    assert _stored_start_points(client, second) == {"hands_up": {"rung": 2, "delay_s": 2.0}}
    # The therapist's own start points replace the history's; {} starts all independent.
    mine = _new_session(
        client, child_id=child_id, start_points={"hands_on_head": {"rung": 1, "delay_s": 4}}
    )
    assert _stored_start_points(client, mine) == {"hands_on_head": {"rung": 1, "delay_s": 4.0}}
    assert (
        _stored_start_points(client, _new_session(client, child_id=child_id, start_points={})) == {}
    )


def test_a_child_without_history_or_a_name_alone_starts_independent(client: TestClient) -> None:
    assert _stored_start_points(client, _new_session(client, child_id=_child(client))) == {}
    assert _stored_start_points(client, _new_session(client, child_name="Lou")) == {}


def test_a_start_point_out_of_range_is_a_422_naming_the_field(client: TestClient) -> None:
    for bad in ({"rung": 7}, {"delay_s": 60}, {"rung": "high"}, {"wait": 1}):
        answer = client.post(
            "/api/sessions",
            json={
                "rhyme_id": "mains-en-lair",
                "child_name": "Lou",
                "start_points": {"hands_up": bad},
            },
        )
        assert answer.status_code == 422, (bad, answer.text)
        assert "start_points" in answer.text, answer.text
