"""What a trial's analysis looks like over REST (the live session's records, the stored
history, the OpenAPI schema), and a session's paused time as the reports count it."""

from __future__ import annotations

import re
import time

from fastapi.testclient import TestClient

from server.reports.stats import session_summary
from server.store.models import SessionRow
from tests.api.helpers import create_session, wait_state
from tests.conftest import services_of
from tests.reports.helpers import seed_analysed

ANALYSIS = {
    "cause": "attempted",
    "similarity": 0.72,
    "fix": "left_arm_higher",
    "attention": ["name", "wave"],
}


def _stored_row(client: TestClient, sid: str) -> SessionRow:
    store = services_of(client).store
    assert store is not None
    with store.sessions() as db:
        row = db.get(SessionRow, sid)
        assert row is not None
        db.expunge(row)
        return row


def test_trial_records_carry_cause_similarity_fix_and_attention(client: TestClient) -> None:
    sid = create_session(client)["session_id"]
    client.post(f"/api/sessions/{sid}/start")
    client.post(f"/api/sessions/{sid}/skip")
    wait_state(client, sid, lambda s: s["trial_count"] == 1)
    trials = services_of(client).trials
    # What the engine records once it analyses a window (another part of the game fills it).
    trials.replace(trials.list(sid)[0].model_copy(update=ANALYSIS))
    live = client.get(f"/api/sessions/{sid}/trials").json()
    assert {key: live[0][key] for key in ANALYSIS} == ANALYSIS
    stored = client.get(f"/api/history/{sid}").json()["trials"]
    assert {key: stored[0][key] for key in ANALYSIS} == ANALYSIS


def test_the_openapi_schema_describes_the_new_trial_fields(client: TestClient) -> None:
    schema = client.get("/openapi.json").json()
    record = schema["components"]["schemas"]["TrialRecord"]["properties"]
    for name in ("cause", "similarity", "fix", "attention"):
        assert record[name].get("description"), name
    assert "inattentive" in str(record["cause"]) and "no_movement" in str(record["cause"])
    paths = schema["paths"]
    listed = paths["/api/sessions/{session_id}/trials"]["get"]["responses"]["200"]
    assert "TrialRecord" in str(listed)


def test_paused_time_is_stored_and_left_out_of_the_duration(client: TestClient) -> None:
    sid = create_session(client)["session_id"]
    client.post(f"/api/sessions/{sid}/start")
    wait_state(client, sid, lambda s: s["status"] == "running")
    assert client.post(f"/api/sessions/{sid}/pause").json()["status"] == "paused"
    time.sleep(0.8)
    assert client.post(f"/api/sessions/{sid}/resume").json()["status"] == "running"
    client.post(f"/api/sessions/{sid}/stop")
    end = time.monotonic() + 10
    while (row := _stored_row(client, sid)).ended_at is None:
        assert time.monotonic() < end, "the session row never ended"
        time.sleep(0.05)
    assert row.started_at is not None and row.paused_at is None
    assert 0.7 <= row.paused_s < 5
    wall = (row.ended_at - row.started_at).total_seconds()
    store = services_of(client).store
    assert store is not None
    with store.sessions() as db:
        summary = session_summary(db, sid)
    assert summary.paused_s == row.paused_s
    assert summary.duration_s is not None
    assert abs(summary.duration_s - (wall - row.paused_s)) < 1e-6
    assert client.get(f"/api/history/{sid}").json()["paused_s"] == row.paused_s
    page = client.get(f"/reports/sessions/{sid}?lang=en").text
    assert re.search(r"\(paused 0 min [1-5] s\)", page), "the summary shows the paused time"


def test_the_report_pages_say_it_in_french_too(client: TestClient) -> None:
    store = services_of(client).store
    assert store is not None
    child_id = seed_analysed(store.sessions)
    page = client.get(f"/reports/children/{child_id}?lang=fr").text.replace("&#39;", "'")
    assert "9, dont 1 passé" in page
    assert "hors du champ (1), a essayé une autre posture (1)" in page
    assert "50 % (1 sur 2)" in page
    summary = client.get("/reports/sessions/ana-a?lang=fr").text.replace("&#39;", "'")
    assert "3 min 30 s <small>(en pause 1 min 30 s)</small>" in summary
    # The fix in the pose library's own words, in the page's language.
    assert "proche à 40 % — Lève le bras gauche plus haut !" in summary
    assert "a appelé par le prénom, a fait coucou, a joué un son" in summary
    assert "(passage 2)" in summary
