"""GET /api/children/{id}/programme: the child's targets from their stored trials."""

from __future__ import annotations

from datetime import timedelta

from fastapi.testclient import TestClient

from tests.conftest import services_of
from tests.reports.helpers import DAY_A, add_session

# Four independent hands up and one prompted hands on head, a session.
GOOD: list[tuple[str, int, str, float | None]] = [
    *[("hands_up", 0, "independent_correct", 1.0) for _ in range(4)],
    ("hands_on_head", 2, "prompted_correct", 2.0),
]


def test_the_programme_lists_each_gesture_scored_with_its_status_and_why(
    client: TestClient,
) -> None:
    made = client.post("/api/children", json={"display_name": "Noé"})
    assert made.status_code == 201, made.text
    child_id = made.json()["id"]
    store = services_of(client).store
    assert store is not None
    with store.sessions.begin() as db:
        for week in range(3):
            add_session(db, f"w{week}", child_id, DAY_A + timedelta(weeks=week), GOOD, name="Noé")
    answer = client.get(f"/api/children/{child_id}/programme")
    assert answer.status_code == 200, answer.text
    body = answer.json()
    assert body["criterion"] == {"version": "90%-4-3", "share": 0.9, "min_trials": 4, "sessions": 3}
    by_gesture = {t["gesture"]: t for t in body["targets"]}
    assert by_gesture["hands_up"]["status"] == "mastered"
    assert by_gesture["hands_up"]["since"].startswith(
        (DAY_A + timedelta(weeks=2)).date().isoformat()
    )
    assert by_gesture["hands_on_head"]["status"] == "acquisition"
    assert by_gesture["hands_on_head"]["why_not_yet"] == (
        "0 of 3 sessions; last session had 1 trial, 4 needed"
    )
    assert client.get(f"/api/children/{child_id}/programme?criterion=80%25-5-2").status_code == 200
    refused = client.get(f"/api/children/{child_id}/programme?criterion=always")
    assert refused.status_code == 422 and "80%-5-2" in refused.json()["detail"]
    assert client.get("/api/children/999/programme").status_code == 404
