"""`comptine serve --tls-cert --tls-key`: HTTPS, and the login cookie is then Secure."""

from __future__ import annotations

import os
import shutil
import subprocess
from collections.abc import Iterator
from http.cookies import SimpleCookie
from pathlib import Path

import httpx
import pytest
from pydantic import ValidationError

from server.config import Settings
from tests.conftest import ADMIN_PASSWORD
from tests.server_process import Server


def _self_signed(folder: Path) -> tuple[Path, Path]:
    if shutil.which("openssl") is None:
        pytest.skip("no openssl command to make a test certificate")
    cert, key = folder / "cert.pem", folder / "key.pem"
    subprocess.run(
        ["openssl", "req", "-x509", "-newkey", "rsa:2048", "-nodes", "-days", "1"]
        + ["-subj", "/CN=127.0.0.1", "-keyout", str(key), "-out", str(cert)],
        check=True,
        capture_output=True,
    )
    return cert, key


@pytest.fixture
def https_server(tmp_path: Path) -> Iterator[Server]:
    cert, key = _self_signed(tmp_path)
    env = {
        **os.environ,
        "COMPTINE_DATA_DIR": str(tmp_path / "var"),
        "COMPTINE_DEMO": "false",
        "COMPTINE_ADMIN_PASSWORD": ADMIN_PASSWORD,
    }
    args = ("--tls-cert", str(cert), "--tls-key", str(key))
    server = Server(env, tmp_path / "server.log", args=args, https=True)
    try:
        server.start()
        yield server
    finally:
        server.stop()


def test_the_server_speaks_https_and_marks_the_login_cookie_secure(https_server: Server) -> None:
    with httpx.Client(base_url=https_server.url, verify=False, timeout=10) as client:
        login = client.post("/login", data={"username": "admin", "password": ADMIN_PASSWORD})
        assert login.status_code == 303, login.text
        jar: SimpleCookie = SimpleCookie()
        for header in login.headers.get_list("set-cookie"):
            jar.load(header)
        cookie = jar["comptine_session"]
        assert cookie["secure"] and cookie["httponly"]
        assert jar["comptine_stop"]["secure"]  # the stop pass too
        pairing = client.get("/api/auth/pairing").json()["tablet_url"]
        assert pairing.startswith(f"https://127.0.0.1:{https_server.port}/tablet?pair=")
    plain = https_server.url.replace("https://", "http://")
    with pytest.raises(httpx.HTTPError):
        httpx.get(f"{plain}/api/health", timeout=5)


def test_a_certificate_needs_its_key(tmp_path: Path) -> None:
    cert = tmp_path / "cert.pem"
    cert.write_text("x")
    with pytest.raises(ValidationError, match="both tls_certfile and tls_keyfile"):
        Settings(tls_certfile=cert)
    with pytest.raises(ValidationError, match="does not exist"):
        Settings(tls_certfile=cert, tls_keyfile=tmp_path / "missing.pem")
