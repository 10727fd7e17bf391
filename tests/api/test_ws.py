"""The pages' WebSockets with the real app: resync on connect, errors, commands, dead pages."""

from __future__ import annotations

import base64
import time
from pathlib import Path

import cv2
import numpy as np
from fastapi.testclient import TestClient
from starlette.testclient import WebSocketTestSession

from tests.api.helpers import create_session, receive_until
from tests.conftest import black_jpeg, fast_settings, open_client


def _send_until_connected(
    client: TestClient, ws: WebSocketTestSession, frame: dict[str, object]
) -> None:
    """Send the browser camera's ``frame`` on ``ws`` until the health says the camera is
    connected (a few tries: the pipeline takes a frame or two to say so); fail if it never is."""
    for _ in range(40):
        ws.send_json(frame)
        if client.get("/api/health").json()["camera_connected"]:
            break
        time.sleep(0.05)
    assert client.get("/api/health").json()["camera_connected"] is True


def test_hello_gets_the_current_state(client: TestClient) -> None:
    sid = create_session(client)["session_id"]
    with client.websocket_connect("/ws/tablet") as ws:
        assert receive_until(ws, "state")["session_id"] == sid  # on connect
        ws.send_json({"topic": "hello", "payload": {}})
        state = receive_until(ws, "state")
        assert state["session_id"] == sid
        assert state["line"]["picture_url"].endswith("hands_up.svg")


def test_an_idle_server_says_so(client: TestClient) -> None:
    with client.websocket_connect("/ws/dashboard") as ws:
        state = receive_until(ws, "state")
        assert state["session_id"] is None
        assert state["status"] == "idle"


def test_a_malformed_message_gets_an_error_and_the_socket_stays(client: TestClient) -> None:
    with client.websocket_connect("/ws/dashboard") as ws:
        receive_until(ws, "state")
        ws.send_text("{not json")
        assert "JSON" in receive_until(ws, "error")["reason"]
        ws.send_json({"topic": "launch_rockets", "payload": {}})
        assert "may not send" in receive_until(ws, "error")["reason"]
        ws.send_json({"topic": "command", "payload": {"action": "dance"}})
        assert "unknown action" in receive_until(ws, "error")["reason"]
        ws.send_bytes(b"\x00\x01")
        assert "binary" in receive_until(ws, "error")["reason"]
        ws.send_json({"topic": "hello", "payload": {}})
        assert receive_until(ws, "state")["status"] == "idle"


def test_a_tablet_cannot_command(client: TestClient) -> None:
    sid = create_session(client)["session_id"]
    client.post(f"/api/sessions/{sid}/start")
    with client.websocket_connect("/ws/tablet") as ws:
        receive_until(ws, "state")
        ws.send_json({"topic": "command", "payload": {"action": "stop"}})
        assert "tablet may not send 'command'" in receive_until(ws, "error")["reason"]
    assert client.get(f"/api/sessions/{sid}").json()["status"] == "running"


def test_the_dashboard_commands_over_its_socket(client: TestClient) -> None:
    sid = create_session(client)["session_id"]
    with client.websocket_connect("/ws/dashboard") as ws:
        receive_until(ws, "state")
        ws.send_json({"topic": "command", "payload": {"action": "skip"}})
        assert "ready" in receive_until(ws, "error")["reason"]  # 409's reason, socket-side
        ws.send_json({"topic": "command", "payload": {"action": "start", "session_id": sid}})
        receive_until(ws, "state", lambda s: s["status"] == "running")
        ws.send_json({"topic": "command", "payload": {"action": "pause"}})
        receive_until(ws, "state", lambda s: s["status"] == "paused")
    assert client.get(f"/api/sessions/{sid}").json()["status"] == "paused"


def test_a_page_that_vanished_does_not_stop_the_others_hearing(client: TestClient) -> None:
    sid = create_session(client)["session_id"]
    with client.websocket_connect("/ws/dashboard") as good:
        receive_until(good, "state")
        gone = client.websocket_connect("/ws/tablet")
        ws = gone.__enter__()
        receive_until(ws, "state")
        gone.__exit__(None, None, None)  # closes without a goodbye
        assert receive_until(good, "clients", lambda c: c["tablet"] == 0) == {
            "tablet": 0,
            "dashboard": 1,
        }
        client.post(f"/api/sessions/{sid}/start")
        assert receive_until(good, "state", lambda s: s["status"] == "running")["session_id"] == sid


def test_a_reconnecting_tablet_resyncs_to_the_session(client: TestClient) -> None:
    sid = create_session(client)["session_id"]
    with client.websocket_connect("/ws/tablet") as ws:
        receive_until(ws, "state")
    client.post(f"/api/sessions/{sid}/start")
    client.post(f"/api/sessions/{sid}/pause")
    with client.websocket_connect("/ws/tablet") as ws:
        state = receive_until(ws, "state")
        assert (state["session_id"], state["status"]) == (sid, "paused")


def test_camera_frames_are_refused_unless_the_camera_is_the_browser(client: TestClient) -> None:
    with client.websocket_connect("/ws/tablet") as ws:
        receive_until(ws, "state")
        ws.send_json({"topic": "camera_frame", "payload": {"jpeg": "AAAA"}})
        assert "--camera browser" in receive_until(ws, "error")["reason"]


def test_a_browser_camera_takes_the_pages_frames(tmp_path: Path) -> None:
    frame = "data:image/jpeg;base64," + base64.b64encode(black_jpeg(640, 480)).decode()
    with open_client(fast_settings(tmp_path, camera="browser")) as client:
        assert client.get("/api/health").json()["camera_connected"] is False  # no page yet
        with client.websocket_connect("/ws/dashboard") as ws:
            receive_until(ws, "state")
            ws.send_json({"topic": "camera_frame", "payload": {"jpeg": "%%%"}})
            assert "base64" in receive_until(ws, "error")["reason"]
            _send_until_connected(client, ws, {"topic": "camera_frame", "payload": {"jpeg": frame}})


def test_a_browser_camera_refuses_huge_and_non_jpeg_frames_and_keeps_the_socket(
    tmp_path: Path,
) -> None:
    jpeg = black_jpeg(640, 480)
    bomb = bytearray(jpeg)
    sof = bomb.index(b"\xff\xc0")  # the frame header claims 16000x16000 pixels
    bomb[sof + 5 : sof + 9] = (16000).to_bytes(2, "big") * 2
    ok, png = cv2.imencode(".png", np.zeros((16, 16, 3), np.uint8))

    def message(data: bytes) -> dict[str, object]:
        return {"topic": "camera_frame", "payload": {"jpeg": base64.b64encode(data).decode()}}

    with (
        open_client(fast_settings(tmp_path, camera="browser")) as client,
        client.websocket_connect("/ws/dashboard") as ws,
    ):
        receive_until(ws, "state")
        ws.send_json(message(bytes(bomb)))
        assert "16000x16000 pixels" in receive_until(ws, "error")["reason"]
        ws.send_json(message(png.tobytes()))
        assert "not a JPEG" in receive_until(ws, "error")["reason"]
        ws.send_json({"topic": "camera_frame", "payload": {"jpeg": "A" * 3_000_000}})
        assert "KiB" in receive_until(ws, "error")["reason"]
        _send_until_connected(client, ws, message(jpeg))  # the same socket still works


def test_the_stop_latches_and_releases_over_the_socket_with_no_session(
    client: TestClient,
) -> None:
    with client.websocket_connect("/ws/dashboard") as ws:
        assert receive_until(ws, "state")["stop_latched"] is False
        ws.send_json({"topic": "command", "payload": {"action": "emergency-stop"}})
        assert receive_until(ws, "state", lambda s: s["stop_latched"])["status"] == "idle"
        ws.send_json({"topic": "hello", "payload": {}})
        stopped = receive_until(ws, "state")
        assert stopped["stop_latched"] is True, "after a reload too"
        ws.send_json({"topic": "command", "payload": {"action": "release"}})
        assert "stop_id" in receive_until(ws, "error")["reason"]  # which stop: it must say
        release = {"action": "release", "stop_id": stopped["stop_id"]}
        ws.send_json({"topic": "command", "payload": release})
        receive_until(ws, "state", lambda s: not s["stop_latched"])
        ws.send_json({"topic": "command", "payload": release})
        assert "not latched" in receive_until(ws, "error")["reason"]
