"""Sessions over REST with the real app: create, commands, trials, and the errors."""

from __future__ import annotations

from fastapi.testclient import TestClient

from tests.api.helpers import create_session, wait_state
from tests.conftest import services_of


def test_a_new_session_is_ready_and_listed(client: TestClient) -> None:
    state = create_session(client, response_window_s=5)
    assert state["status"] == "ready"
    assert state["child_name"] == "Léo"
    assert state["language"] == "fr"
    assert state["response_window_s"] == 5
    assert state["line"]["pose_id"] == "hands_up"
    listed = client.get("/api/sessions").json()
    assert [s["session_id"] for s in listed] == [state["session_id"]]
    one = client.get(f"/api/sessions/{state['session_id']}").json()
    assert one["session_id"] == state["session_id"]


def test_server_defaults_fill_the_timings_left_out(client: TestClient) -> None:
    state = create_session(client)
    assert state["response_window_s"] == 2.0  # the test settings' default, not the engine's 8


def test_unknown_session_is_404(client: TestClient) -> None:
    for method, path in [
        ("GET", "/api/sessions/nope"),
        ("GET", "/api/sessions/nope/trials"),
        ("POST", "/api/sessions/nope/start"),
        ("POST", "/api/sessions/nope/emergency-stop"),
    ]:
        response = client.request(method, path)
        assert response.status_code == 404, path
        assert "nope" in response.json()["detail"]


def test_skip_before_start_is_409_with_a_reason(client: TestClient) -> None:
    sid = create_session(client)["session_id"]
    for action in ("skip", "pause", "resume", "repeat", "previous"):
        response = client.post(f"/api/sessions/{sid}/{action}")
        assert response.status_code == 409, action
        assert "ready" in response.json()["detail"]


def test_bad_bodies_are_422_with_a_reason(client: TestClient) -> None:
    bad = [
        {"child_name": "", "rhyme_id": "mains-en-lair"},
        {"rhyme_id": "mains-en-lair"},
        {"child_name": "Léo", "rhyme_id": "mains-en-lair", "response_window_s": -1},
        {"child_name": "Léo", "rhyme_id": "mains-en-lair", "colour": "blue"},
    ]
    for body in bad:
        response = client.post("/api/sessions", json=body)
        assert response.status_code == 422, body
        assert response.json()["detail"]
    unknown = client.post("/api/sessions", json={"child_name": "Léo", "rhyme_id": "nope"})
    assert unknown.status_code == 422
    assert "nope" in unknown.json()["detail"] and "mains-en-lair" in unknown.json()["detail"]
    sid = create_session(client)["session_id"]
    override = client.post(f"/api/sessions/{sid}/override", json={"outcome": "great"})
    assert override.status_code == 422


def test_the_therapist_commands_drive_the_session(client: TestClient) -> None:
    sid = create_session(client)["session_id"]
    assert client.post(f"/api/sessions/{sid}/start").json()["status"] == "running"
    assert client.post(f"/api/sessions/{sid}/start").status_code == 409
    assert client.post(f"/api/sessions/{sid}/pause").json()["status"] == "paused"
    assert client.post(f"/api/sessions/{sid}/pause").status_code == 409
    assert client.post(f"/api/sessions/{sid}/resume").json()["status"] == "running"
    assert client.post(f"/api/sessions/{sid}/previous").status_code == 409  # first line
    client.post(f"/api/sessions/{sid}/skip")
    state = wait_state(client, sid, lambda s: s["line_index"] == 1)
    assert state["line"]["pose_id"] == "hands_on_head"
    assert client.post(f"/api/sessions/{sid}/previous").json()["line_index"] == 0
    assert client.post(f"/api/sessions/{sid}/repeat").json()["line_index"] == 0
    assert client.post(f"/api/sessions/{sid}/stop").json()["status"] == "ended"
    assert client.post(f"/api/sessions/{sid}/stop").status_code == 409


def test_a_skip_is_a_trial_and_an_override_changes_it(client: TestClient) -> None:
    sid = create_session(client)["session_id"]
    assert (
        client.post(f"/api/sessions/{sid}/override", json={"outcome": "skipped"}).status_code == 409
    )
    client.post(f"/api/sessions/{sid}/start")
    client.post(f"/api/sessions/{sid}/skip")
    trials = client.get(f"/api/sessions/{sid}/trials").json()
    assert [(t["line_index"], t["pose_id"], t["outcome"]) for t in trials] == [
        (0, "hands_up", "skipped")
    ]
    client.post(f"/api/sessions/{sid}/stop")  # no trial in progress: the last one changes
    response = client.post(f"/api/sessions/{sid}/override", json={"outcome": "prompted_correct"})
    assert response.status_code == 200
    first = client.get(f"/api/sessions/{sid}/trials").json()[0]
    assert first["outcome"] == "prompted_correct"
    assert first["overridden_by"] == "Administrator"  # the therapist whose token it was
    assert first["override_from"] == "skipped"


def test_emergency_stop_is_never_refused_and_holds_until_released(client: TestClient) -> None:
    sid = create_session(client)["session_id"]
    stopped = client.post(f"/api/sessions/{sid}/emergency-stop")
    assert stopped.status_code == 200
    assert stopped.json()["stop_latched"] is True
    assert stopped.json()["robot_stop"]["acknowledged"] is True
    refused = client.post(f"/api/sessions/{sid}/start")
    assert refused.status_code == 409 and "latched" in refused.json()["detail"]
    first = stopped.json()["stop_id"]
    assert client.post("/api/robot/release", json={"stop_id": first}).json()["latched"] is False
    client.post(f"/api/sessions/{sid}/start")
    state = client.post(f"/api/sessions/{sid}/emergency-stop").json()
    assert state["status"] == "paused" and state["paused_reasons"] == ["emergency"]
    assert state["alert"]["kind"] == "emergency_stop"
    robot = client.post("/api/robot/emergency-stop").json()
    assert robot == {
        "stopped": True,
        "acknowledged": True,
        "message": robot["message"],
        "latched": True,
        "stop_id": robot["stop_id"],
    }
    assert robot["stop_id"] > state["stop_id"]  # pressed again: a stop of its own
    assert client.post(f"/api/sessions/{sid}/resume").status_code == 409
    assert client.get(f"/api/sessions/{sid}").json()["stop_latched"] is True  # after a reload
    health = client.get("/api/health").json()
    assert (health["stop_latched"], health["stop_id"], health["stop_kept"]) == (
        True,
        robot["stop_id"],
        True,
    )
    # A release must say which stop it releases: none named, or one that no longer holds
    # (the therapist saw the first press, not the second), releases nothing.
    unnamed = client.post("/api/robot/release")
    assert unnamed.status_code == 422 and "stop_id" in unnamed.text
    older = client.post("/api/robot/release", json={"stop_id": state["stop_id"]})
    assert older.status_code == 409 and "pressed again" in older.json()["detail"]
    assert client.get(f"/api/sessions/{sid}").json()["stop_latched"] is True
    released = client.post("/api/robot/release", json={"stop_id": robot["stop_id"]})
    assert released.status_code == 200
    state = client.get(f"/api/sessions/{sid}").json()
    assert (state["status"], state["paused_reasons"]) == ("paused", ["therapist"])
    assert state["stop_id"] is None and client.get("/api/health").json()["stop_id"] is None
    again = client.post("/api/robot/release", json={"stop_id": robot["stop_id"]})
    assert again.status_code == 409 and "not latched" in again.json()["detail"]
    assert client.post(f"/api/sessions/{sid}/resume").json()["status"] == "running"


def test_only_one_session_plays_at_a_time(client: TestClient) -> None:
    first = create_session(client)["session_id"]
    second = create_session(client, child_name="Zoé")["session_id"]
    client.post(f"/api/sessions/{first}/start")
    response = client.post(f"/api/sessions/{second}/start")
    assert response.status_code == 409
    assert first in response.json()["detail"]
    client.post(f"/api/sessions/{first}/stop")
    assert client.post(f"/api/sessions/{second}/start").json()["status"] == "running"


def test_an_unconfirmed_stop_says_so_and_asks_to_stop_the_robot_by_hand(
    client: TestClient,
) -> None:
    sid = create_session(client)["session_id"]
    client.post(f"/api/sessions/{sid}/start")
    services_of(client).robot.robot.set_reachable(False)  # type: ignore[attr-defined]
    state = client.post(f"/api/sessions/{sid}/emergency-stop").json()
    assert state["robot_stop"]["acknowledged"] is False
    assert state["robot_stop"]["stopped"] is False
    assert state["stop_latched"] is True and state["status"] == "paused"
    assert state["alert"]["kind"] == "robot_unreachable"
    assert "stop it by hand" in state["alert"]["message"]


def test_base_turns_are_off_by_default_and_a_bad_value_names_the_field(
    client: TestClient,
) -> None:
    assert create_session(client)["allow_base_turn"] is False
    assert create_session(client, allow_base_turn=True)["allow_base_turn"] is True
    body = {"child_name": "Léo", "rhyme_id": "mains-en-lair", "allow_base_turn": "maybe"}
    response = client.post("/api/sessions", json=body)
    assert response.status_code == 422
    assert "allow_base_turn" in str(response.json()["detail"])


def test_a_past_trial_is_corrected_with_a_reason_and_each_change_is_kept(
    client: TestClient,
) -> None:
    sid = create_session(client)["session_id"]
    client.post(f"/api/sessions/{sid}/start")
    client.post(f"/api/sessions/{sid}/skip")
    wait_state(client, sid, lambda s: s["line_index"] == 1)
    path = f"/api/history/{sid}/trials/1/verdict"
    no_reason = client.post(path, json={"outcome": "incorrect"})
    assert no_reason.status_code == 422 and "reason" in no_reason.text
    assert (
        client.post(
            f"/api/history/{sid}/trials/9/verdict", json={"outcome": "incorrect", "reason": "x"}
        ).status_code
        == 409
    )  # not played: the live session says
    playing = client.post(
        f"/api/history/{sid}/trials/2/verdict", json={"outcome": "incorrect", "reason": "x"}
    )
    assert playing.status_code == 409 and "in progress" in playing.json()["detail"]
    corrected = client.post(path, json={"outcome": "no_response", "reason": "she left"})
    assert corrected.status_code == 200, corrected.text
    assert corrected.json()["outcome"] == "no_response"
    undo = client.post(f"/api/sessions/{sid}/undo-override", json={"trial": 0})
    assert undo.status_code == 200, undo.text
    client.post(f"/api/sessions/{sid}/stop")
    [first] = client.get(f"/api/sessions/{sid}/trials").json()
    assert first["outcome"] == "skipped"
    assert [(c["from_outcome"], c["to_outcome"], c["reason"]) for c in first["changes"]] == [
        ("skipped", "no_response", "she left"),
        ("no_response", "skipped", "undo"),
    ]
    # The stored session, read back from the database, says the same.
    stored = client.get(f"/api/history/{sid}").json()["trials"][0]
    assert len(stored["changes"]) == 2 and stored["outcome"] == "skipped"
    unknown = client.post(
        "/api/history/nope/trials/1/verdict", json={"outcome": "incorrect", "reason": "x"}
    )
    assert unknown.status_code == 404
