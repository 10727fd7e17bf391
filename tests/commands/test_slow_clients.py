"""A real `comptine serve` closes connections that never finish their request head, keeps a
WebSocket that is past its head, and refuses a body that trickles in too slowly."""

from __future__ import annotations

import socket
import time
from collections.abc import Iterator

import httpx
import pytest

from tests.web.browser import PASSWORD, serve

HEAD_TIMEOUT_S = 1.5
BODY_TIMEOUT_S = 1.0
CAP = 10


@pytest.fixture(scope="module")
def server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[str]:
    folder = tmp_path_factory.mktemp("slow")
    with serve(
        folder,
        COMPTINE_REQUEST_HEAD_TIMEOUT_S=str(HEAD_TIMEOUT_S),
        COMPTINE_REQUEST_BODY_TIMEOUT_S=str(BODY_TIMEOUT_S),
        COMPTINE_MAX_CONNECTIONS=str(CAP),
    ) as url:
        yield url


def _connect(url: str) -> socket.socket:
    host, port = url.removeprefix("http://").split(":")
    conn = socket.create_connection((host, int(port)), timeout=10)
    return conn


def _closed_after(conn: socket.socket, trickle: bytes, every_s: float, within_s: float) -> float:
    """Send ``trickle`` every ``every_s`` until the server closes; how long that took."""
    started = time.monotonic()
    conn.settimeout(every_s)
    while time.monotonic() - started < within_s:
        try:
            conn.sendall(trickle)
            if conn.recv(1024) == b"":
                return time.monotonic() - started
        except TimeoutError:
            continue
        except (BrokenPipeError, ConnectionResetError):
            return time.monotonic() - started
    raise AssertionError(f"still open after {within_s} s")


def test_a_request_head_sent_a_line_at_a_time_is_cut_off(server: str) -> None:
    with _connect(server) as conn:
        conn.sendall(b"GET /api/health HTTP/1.1\r\nHost: x\r\n")
        took = _closed_after(conn, b"X-Slow: 1\r\n", 0.3, 10 * HEAD_TIMEOUT_S)
    assert took < 4 * HEAD_TIMEOUT_S, took


def test_after_an_answer_the_next_head_has_its_own_deadline(server: str) -> None:
    with _connect(server) as conn:
        conn.sendall(b"GET /api/health HTTP/1.1\r\nHost: x\r\n\r\n")
        assert conn.recv(4096).startswith(b"HTTP/1.1 200")
        conn.sendall(b"GET /api/health HTTP/1.1\r\n")
        took = _closed_after(conn, b"X-Slow: 1\r\n", 0.3, 10 * HEAD_TIMEOUT_S)
    assert took < 4 * HEAD_TIMEOUT_S, took


def test_a_socket_past_its_head_stays_open(server: str) -> None:
    with httpx.Client(base_url=server) as web:
        web.post("/login", data={"username": "admin", "password": PASSWORD, "next": "/"})
        cookie = web.cookies["comptine_session"]
    with _connect(server) as conn:
        conn.sendall(
            b"GET /ws/dashboard HTTP/1.1\r\nHost: x\r\nUpgrade: websocket\r\n"
            b"Connection: Upgrade\r\nSec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n"
            b"Sec-WebSocket-Version: 13\r\nCookie: comptine_session="
            + cookie.encode()
            + b"\r\n\r\n"
        )
        conn.settimeout(5)
        head = conn.recv(4096)
        assert head.startswith(b"HTTP/1.1 101"), head
        time.sleep(2 * HEAD_TIMEOUT_S)
        conn.settimeout(0.2)
        try:
            data = conn.recv(4096)  # frames from the server, or nothing yet: not a close
        except TimeoutError:
            data = b"still open"
        assert data != b"", "the upgraded socket was closed by the head's deadline"


def test_a_body_that_trickles_in_past_its_deadline_gets_a_408(server: str) -> None:
    with _connect(server) as conn:
        conn.sendall(
            b"POST /api/sessions HTTP/1.1\r\nHost: x\r\n"
            b"Content-Type: application/json\r\nContent-Length: 40\r\n\r\n{"
        )
        conn.settimeout(0.3)
        answer = b""
        end = time.monotonic() + 10 * BODY_TIMEOUT_S
        while not answer and time.monotonic() < end:
            try:
                conn.sendall(b" ")
                answer = conn.recv(4096)
            except TimeoutError:
                continue
        conn.settimeout(2.0)
        while b"\r\n\r\n" in answer and not answer.rstrip().endswith(b"}"):
            more = conn.recv(4096)  # the body may follow the head in a packet of its own
            if not more:
                break
            answer += more
    assert answer.startswith(b"HTTP/1.1 408"), answer
    assert b"not all sent within 1 s" in answer


def test_the_stop_goes_through_a_flood_of_connections_at_the_cap(server: str) -> None:
    with httpx.Client(base_url=server, headers={"Origin": server}, timeout=10) as web:
        web.post("/login", data={"username": "admin", "password": PASSWORD, "next": "/"})
        token = web.post("/api/auth/tokens", json={"name": "stop"}).json()["token"]
    flood = [_connect(server) for _ in range(CAP + 2)]
    try:
        for conn in flood:  # each has sent half a request: all held, the cap reached
            conn.sendall(b"GET /api/health HTTP/1.1\r\nHost: x\r\n")
        time.sleep(0.2)
        with httpx.Client(base_url=server, timeout=10) as api:
            assert api.get("/api/health").status_code == 503, "everyone else waits"
            stop = api.post(
                "/api/robot/emergency-stop", headers={"Authorization": f"Bearer {token}"}
            )
            assert stop.status_code == 200, stop.text
    finally:
        for conn in flood:
            conn.close()
    time.sleep(2 * HEAD_TIMEOUT_S)  # the flood gone: the server serves again
    with httpx.Client(base_url=server, timeout=10) as api:
        assert api.get("/api/health").status_code == 200
        stop_id = api.get("/api/health").json()["stop_id"]
        for _ in range(3):  # on a busy machine a body may miss the 1 s limit: say it again
            released = api.post(
                "/api/robot/release",
                headers={"Authorization": f"Bearer {token}"},
                json={"stop_id": stop_id},
            )
            if "not all sent within" not in released.text:
                break
        assert released.status_code == 200, released.text


def test_sockets_take_no_compression_and_no_frame_larger_than_a_command(server: str) -> None:
    """A frame of one letter repeated compresses to almost nothing on the wire and costs the
    server its whole size: the server offers no compression, and without the browser's
    camera it closes a socket sending a frame over 64 KiB (1009) without reading it."""
    from websockets.exceptions import ConnectionClosed
    from websockets.sync.client import connect

    with httpx.Client(base_url=server) as web:
        web.post("/login", data={"username": "admin", "password": PASSWORD, "next": "/"})
        cookie = web.cookies["comptine_session"]
    ws_url = server.replace("http://", "ws://") + "/ws/dashboard"
    headers = {"Cookie": f"comptine_session={cookie}"}
    with connect(ws_url, additional_headers=headers, open_timeout=10) as ws:
        assert ws.response is not None
        assert "permessage-deflate" not in ws.response.headers.get("Sec-WebSocket-Extensions", "")
        ws.recv(timeout=10)  # the state: the socket is open
        ws.send('{"topic":"hello","payload":{"x":"' + "A" * 70_000 + '"}}')
        with pytest.raises(ConnectionClosed) as closed:
            for _ in range(100):
                ws.recv(timeout=10)
    assert closed.value.rcvd is not None and closed.value.rcvd.code == 1009
