"""A child's report charts are drawn when their session ends (issue 21, point 6): the report
opened next finds them drawn. The real app, a temporary database, a session played out."""

from __future__ import annotations

import time

from fastapi.testclient import TestClient

from server.reports.charts import CHART_NAMES, forget_charts, is_drawn
from server.reports.stats import child_report
from tests.api.helpers import create_session, wait_state
from tests.conftest import services_of


def test_the_charts_are_drawn_when_the_session_ends(client: TestClient) -> None:
    forget_charts()
    child = client.post("/api/children", json={"display_name": "Mila"}).json()
    sid = create_session(client, child_name=None, child_id=child["id"])["session_id"]
    assert client.post(f"/api/sessions/{sid}/start").status_code == 200
    assert client.post(f"/api/sessions/{sid}/skip").status_code == 200
    wait_state(client, sid, lambda s: s["trial_count"] >= 1)
    assert client.post(f"/api/sessions/{sid}/stop").status_code == 200

    services = services_of(client)
    assert services.store is not None
    labels = {pose: spec.label("en") for pose, spec in services.library.poses.items()}
    deadline = time.monotonic() + 30
    while True:
        with services.store.sessions() as db:
            report = child_report(db, child["id"])
        drawn = [name for name in CHART_NAMES if is_drawn(name, report, labels, "en")]
        if drawn == list(CHART_NAMES):
            break
        assert time.monotonic() < deadline, f"drawn ahead: {drawn}"
        time.sleep(0.2)
    # The report's request is for those very charts (same figures, same language).
    svg = client.get(f"/api/children/{child['id']}/charts/outcomes.svg")
    assert svg.status_code == 200 and svg.content.startswith(b"<?xml")
