"""GET /api/health with the real app."""

from __future__ import annotations

import time
from pathlib import Path

from fastapi.testclient import TestClient

from tests.api.helpers import create_session, wait_state
from tests.conftest import fast_settings, open_client, used_data_folder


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
    stranger = TestClient(client.app)  # a probe with no credential
    assert stranger.get("/api/health").json()["active_session"] is None
    stranger.close()


def test_a_stranger_never_sees_the_camera_s_address_or_credentials(tmp_path: Path) -> None:
    spec = "url:rtsp://user:password@10.0.0.9:554/stream"
    settings = fast_settings(tmp_path, camera=spec)
    with open_client(settings, authenticated=False) as stranger:
        answer = stranger.get("/api/health")
        assert answer.status_code == 200
        assert answer.json()["camera"] == "url"
        assert "password" not in answer.text and "10.0.0.9" not in answer.text


def test_a_heading_lost_with_its_record_allows_no_turn_until_a_therapist_sets_the_robot_down(
    tmp_path: Path,
) -> None:
    from server.safety.heading import HEADING_FILE

    data = used_data_folder(tmp_path)
    settings = fast_settings(tmp_path)
    with open_client(settings) as client:
        health = client.get("/api/health").json()
        assert (health["heading_known"], health["heading_deg"]) == (False, None)
        sid = create_session(client)["session_id"]
        client.post(f"/api/sessions/{sid}/start")
        # Playing, not paused for a camera still connecting (a loaded machine is slower).
        wait_state(client, sid, lambda state: state["status"] == "running", timeout=30.0)
        refused = client.post("/api/robot/set-down")
        assert refused.status_code == 409 and "pause or end it" in refused.json()["detail"]
        client.post(f"/api/sessions/{sid}/stop")
        end = time.monotonic() + 10.0
        while (done := client.post("/api/robot/set-down")).status_code == 409:
            assert "moving" in done.json()["detail"] and time.monotonic() < end, done.text
            time.sleep(0.1)  # the session's end puts the robot at rest first
        assert done.status_code == 200, done.text
        assert done.json() == {"heading_deg": 0.0, "was_deg": None}
        health = client.get("/api/health").json()
        assert (health["heading_known"], health["heading_deg"]) == (True, 0.0)
    assert (data / HEADING_FILE).exists(), "kept for the next server"
    stranger = TestClient(client.app)
    assert stranger.post("/api/robot/set-down").status_code == 401
