"""`comptine serve` as a real process: no pairing token in any log line, and X-Forwarded-For
believed only from a configured proxy (else the per-address login lock is easily dodged)."""

from __future__ import annotations

import os
from collections.abc import Iterator
from pathlib import Path

import httpx
import pytest
from websockets.sync.client import connect

from server.access_log import REDACTED, redact
from tests.conftest import ADMIN_PASSWORD
from tests.server_process import Server
from tests.store.test_persistence import _token_header


def _server(tmp_path: Path, **env: str) -> Server:
    data = tmp_path / "var"
    return Server(
        {
            **os.environ,
            "COMPTINE_DATA_DIR": str(data),
            "COMPTINE_DATABASE_URL": f"sqlite:///{data / 'comptine.db'}",
            "COMPTINE_DEMO": "false",
            "COMPTINE_ROBOT__TIME_SCALE": "0",
            "COMPTINE_ADMIN_PASSWORD": ADMIN_PASSWORD,
            "COMPTINE_LOGIN_MAX_FAILURES": "3",
            **env,
        },
        tmp_path / "server.log",
    )


@pytest.fixture
def server(tmp_path: Path) -> Iterator[Server]:
    running = _server(tmp_path)
    try:
        running.start()
        yield running
    finally:
        running.kill()


@pytest.mark.timeout(120)
def test_no_log_line_holds_the_pairing_token(server: Server, tmp_path: Path) -> None:
    db_url = f"sqlite:///{tmp_path / 'var' / 'comptine.db'}"
    with httpx.Client(base_url=server.url, headers=_token_header(db_url), timeout=10) as api:
        tablet_url = api.get("/api/auth/pairing").json()["tablet_url"]
    token = tablet_url.split("pair=", 1)[1]
    with httpx.Client(base_url=server.url, timeout=10, follow_redirects=True) as tablet:
        assert tablet.get(f"/tablet?pair={token}").status_code == 200  # redirected, cookie set
    socket_url = server.url.replace("http", "ws", 1) + f"/ws/tablet?pair={token}"
    with connect(socket_url, open_timeout=10) as ws:
        assert '"state"' in str(ws.recv(timeout=10))
    server.stop()
    log = (tmp_path / "server.log").read_text(errors="replace")
    assert "/tablet?pair=" in log and "/ws/tablet?pair=" in log  # both were logged...
    assert token not in log  # ...without the token
    assert REDACTED in log


def test_redact_blanks_every_secret_parameter() -> None:
    line = 'GET /tablet?robot=1&pair=abc123&x=1 "WebSocket /ws/tablet?pair=def"'
    assert redact(line) == (
        f'GET /tablet?robot=1&pair={REDACTED}&x=1 "WebSocket /ws/tablet?pair={REDACTED}"'
    )
    # An erasure's confirmation is the child's code: the log would keep who was erased.
    assert redact("DELETE /api/children/2?confirm=C-017") == (
        f"DELETE /api/children/2?confirm={REDACTED}"
    )


def _locked_after_forged_addresses(server: Server) -> int:
    """Failed logins, each claiming another address; the status of one more."""
    with httpx.Client(base_url=server.url, timeout=10) as browser:
        for n in range(3):
            browser.post(
                "/login",
                data={"username": f"someone{n}", "password": "guess"},
                headers={"X-Forwarded-For": f"203.0.113.{n}"},
            )
        last = browser.post(
            "/login",
            data={"username": "someone-else", "password": "guess"},
            headers={"X-Forwarded-For": "203.0.113.99"},
        )
        return last.status_code


@pytest.mark.timeout(120)
def test_a_forwarded_address_is_ignored_by_default(server: Server) -> None:
    # Three failures from this one address lock it, whatever the header claims.
    assert _locked_after_forged_addresses(server) == 429


@pytest.mark.timeout(120)
def test_a_configured_proxy_s_forwarded_address_counts(tmp_path: Path) -> None:
    proxied = _server(tmp_path, COMPTINE_TRUSTED_PROXIES="127.0.0.1")
    try:
        proxied.start()
        # Behind the proxy, each forwarded address is a client of its own: none is locked.
        assert _locked_after_forged_addresses(proxied) == 401
    finally:
        proxied.kill()
