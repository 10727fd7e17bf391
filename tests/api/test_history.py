"""Stored sessions over REST: listing, one with its trials, and resuming an interrupted one
after the server stopped (a real app closed, then a new one on the same data folder)."""

from __future__ import annotations

from datetime import UTC, datetime, timedelta
from typing import Any

from fastapi.testclient import TestClient

from server.config import Settings
from server.store.models import SessionRow, TrialRow
from tests.api.helpers import create_session, wait_state
from tests.conftest import open_client, services_of


def _child(client: TestClient, name: str = "Mila", **fields: Any) -> dict[str, Any]:
    response = client.post("/api/children", json={"display_name": name, **fields})
    assert response.status_code == 201, response.text
    child: dict[str, Any] = response.json()
    return child


def _skip_to(client: TestClient, sid: str, line: int) -> None:
    """Skip lines until the session stands on ``line`` (one skipped trial per line)."""
    for current in range(client.get(f"/api/sessions/{sid}").json()["line_index"], line):
        assert client.post(f"/api/sessions/{sid}/skip").status_code == 200

        def moved_on(state: dict[str, Any], n: int = current) -> bool:
            return bool(state["line_index"] > n)

        wait_state(client, sid, moved_on)


def _interrupted_session(settings: Settings, lines_done: int = 2) -> tuple[str, dict[str, Any]]:
    """A session for a child that played ``lines_done`` lines when its server stopped."""
    with open_client(settings) as client:
        child = _child(client, hold_s=1.0)
        sid = create_session(client, child_name=None, child_id=child["id"])["session_id"]
        assert client.post(f"/api/sessions/{sid}/start").status_code == 200
        _skip_to(client, sid, lines_done)
        assert len(client.get(f"/api/sessions/{sid}/trials").json()) == lines_done
    return sid, child


def test_an_interrupted_session_resumes_at_its_next_line_as_the_same_session(
    settings: Settings,
) -> None:
    """Issue 21 point 1: the card's "2 trial(s)" stay in the trial log, the history and the
    child's report, which list one session, not two."""
    old, child = _interrupted_session(settings)
    with open_client(settings) as client:
        listed = client.get("/api/history", params={"status": "interrupted"}).json()
        assert [s["session_id"] for s in listed] == [old]
        stored = listed[0]
        assert stored["child_code"] == child["code"] and stored["child_name"] == "Mila"
        assert stored["trial_count"] == 2 and stored["outcomes"]["skipped"] == 2
        assert stored["resumed_by"] is None

        response = client.post(f"/api/history/{old}/resume")
        assert response.status_code == 201, response.text
        state = response.json()
        assert state["status"] == "ready"  # the therapist starts it
        assert state["line_index"] == 2 and state["line"]["pose_id"] == "hands_on_shoulders"
        assert state["resumed_from"] == old and state["child_name"] == "Mila"
        assert state["session_id"] == old and state["trial_count"] == 2
        # Its score counts the trials it had, as its report does (issue 28, point 6).
        assert state["score"]["counts"]["skipped"] == 2
        assert client.post(f"/api/sessions/{old}/start").status_code == 200
        client.post(f"/api/sessions/{old}/skip")
        wait_state(client, old, lambda s: s["trial_count"] >= 3)
        trials = client.get(f"/api/sessions/{old}/trials").json()
        assert [(t["index"], t["line_index"]) for t in trials] == [(0, 0), (1, 1), (2, 2)]

        row = client.get(f"/api/history/{old}").json()
        assert row["status"] == "running" and row["start_line"] == 0 and row["trial_count"] == 3
        assert row["child_id"] == child["id"] and row["settings"]["hold_s"] == 1.0
        assert [s["session_id"] for s in client.get("/api/history").json()] == [old]
        report = client.get(f"/api/children/{child['id']}/report").json()
        assert [s["total"] for s in report["sessions"]] == [3]

        again = client.post(f"/api/history/{old}/resume")
        assert again.status_code == 409 and "running" in again.json()["detail"]


def test_a_resumed_session_can_itself_be_resumed_after_another_stop(settings: Settings) -> None:
    old, _ = _interrupted_session(settings, lines_done=1)
    with open_client(settings) as client:
        assert client.post(f"/api/history/{old}/resume").json()["session_id"] == old
        client.post(f"/api/sessions/{old}/start")
        _skip_to(client, old, 3)
    with open_client(settings) as client:
        state = client.post(f"/api/history/{old}/resume").json()
        assert state["line_index"] == 3 and state["session_id"] == old
        assert state["trial_count"] == 3


def test_only_an_interrupted_session_resumes(settings: Settings) -> None:
    with open_client(settings) as client:
        ended = create_session(client)["session_id"]
        client.post(f"/api/sessions/{ended}/start")
        client.post(f"/api/sessions/{ended}/stop")
        never_started = create_session(client)["session_id"]
        for sid, status in ((ended, "ended"), (never_started, "ready")):
            response = client.post(f"/api/history/{sid}/resume")
            assert response.status_code == 409, sid
            assert status in response.json()["detail"]
        unknown = client.post("/api/history/nope/resume")
        assert unknown.status_code == 404 and "nope" in unknown.json()["detail"]
        assert client.get("/api/history/nope").status_code == 404
        assert len(client.get("/api/sessions").json()) == 2  # nothing created


def test_a_session_still_live_here_or_with_every_line_done_does_not_resume(
    client: TestClient,
) -> None:
    store = services_of(client).store
    assert store is not None
    live = create_session(client)["session_id"]
    now = datetime.now(UTC)
    with store.sessions.begin() as db:
        # As another server sharing the database would see it after marking it.
        db.get_one(SessionRow, live).status = "interrupted"
        db.add(
            SessionRow(
                id="done1",
                child_name="Léo",
                rhyme_id="mains-en-lair",
                language="fr",
                settings={"child_name": "Léo", "rhyme_id": "mains-en-lair"},
                status="interrupted",
                line_index=7,
                line_count=8,
            )
        )
        db.flush()
        db.add(
            TrialRow(
                session_id="done1",
                index=0,
                line_index=7,
                pose_id="finger_on_lips",
                prompt_level=0,
                outcome="independent_correct",
                started_at=now,
                ended_at=now,
            )
        )
    response = client.post(f"/api/history/{live}/resume")
    assert response.status_code == 409 and "live" in response.json()["detail"]
    done = client.post("/api/history/done1/resume")
    assert done.status_code == 409 and "every line" in done.json()["detail"]


def test_history_lists_newest_first_with_filters_and_pages(client: TestClient) -> None:
    mila, ana = _child(client, "Mila"), _child(client, "Ana")
    first = create_session(client, child_name=None, child_id=mila["id"])["session_id"]
    second = create_session(client, child_name=None, child_id=ana["id"])["session_id"]
    third = create_session(client, child_name="Léo")["session_id"]
    everything = client.get("/api/history")
    assert everything.headers["X-Total-Count"] == "3"
    assert [s["session_id"] for s in everything.json()] == [third, second, first]
    assert everything.json()[0]["child_code"] is None  # not filed under a child
    only_mila = client.get("/api/history", params={"child_id": mila["id"]}).json()
    assert [s["session_id"] for s in only_mila] == [first]
    assert only_mila[0]["outcomes"] == {
        "independent_correct": 0,
        "prompted_correct": 0,
        "incorrect": 0,
        "no_response": 0,
        "skipped": 0,
    }
    page = client.get("/api/history", params={"limit": 1, "offset": 1})
    assert [s["session_id"] for s in page.json()] == [second]
    assert page.headers["X-Total-Count"] == "3"
    assert client.get("/api/history", params={"status": "ended"}).json() == []
    for bad in ({"status": "lost"}, {"limit": 0}, {"limit": 500}, {"offset": -1}):
        assert client.get("/api/history", params=bad).status_code == 422, bad


def test_one_stored_session_has_its_trials(client: TestClient) -> None:
    sid = create_session(client)["session_id"]
    client.post(f"/api/sessions/{sid}/start")
    client.post(f"/api/sessions/{sid}/skip")
    wait_state(client, sid, lambda s: s["trial_count"] == 1)
    stored = client.get(f"/api/history/{sid}").json()
    assert stored["status"] == "running" and stored["started_at"] is not None
    assert [t["outcome"] for t in stored["trials"]] == ["skipped"]
    assert stored["trials"] == client.get(f"/api/sessions/{sid}/trials").json()
    assert stored["settings"]["child_name"] == "Léo"


def test_the_report_says_how_a_session_ended_and_keeps_its_interruption_apart(
    settings: Settings,
) -> None:
    """Issue 28, point 7: a session stopped at line 3 of 8 does not read "ended", and one
    resumed after a crash says so, its wait counted apart from its pauses."""
    old, child = _interrupted_session(settings)
    with open_client(settings) as client:
        services = services_of(client)
        assert services.store is not None
        with services.store.sessions.begin() as db:  # the crash, a minute ago
            row = db.get_one(SessionRow, old)
            row.ended_at = datetime.now(UTC) - timedelta(seconds=60)
            paused_before = row.paused_s
        assert client.post(f"/api/history/{old}/resume").status_code == 201
        client.post(f"/api/sessions/{old}/start")
        state = client.post(f"/api/sessions/{old}/stop").json()
        assert state["status"] == "ended" and state["ending"] == "stopped"
        [stored] = client.get(f"/api/children/{child['id']}/report").json()["sessions"]
        assert stored["how_it_ended"] == "stopped at line 3 of 8", stored
        assert stored["interruptions"] == 1 and stored["interrupted_s"] >= 59
        assert stored["paused_s"] - paused_before < 30  # the minute's wait is not a pause
        page = client.get(f"/reports/sessions/{old}").text
        assert "stopped at line 3 of 8" in page and "resumed after 1 interruption" in page
        french = client.get(f"/reports/children/{child['id']}?lang=fr").text
        assert "arrêtée à la ligne 3 sur 8" in french and "↻" in french
