"""GET /api/health with the real app."""

from __future__ import annotations

from fastapi.testclient import TestClient

from tests.api.helpers import create_session


def test_health_reports_the_simulated_robot_and_child(client: TestClient) -> None:
    health = client.get("/api/health").json()
    assert health["status"] == "ok"
    assert health["version"]
    assert (health["robot"], health["robot_connected"]) == ("sim", True)
    assert (health["camera"], health["camera_connected"]) == ("sim-child", True)
    assert health["rhymes"] >= 2 and health["refused_rhymes"] == 0
    assert health["active_session"] is None


def test_health_names_the_active_session(client: TestClient) -> None:
    sid = create_session(client)["session_id"]
    client.post(f"/api/sessions/{sid}/start")
    assert client.get("/api/health").json()["active_session"] == sid
