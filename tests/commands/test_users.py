"""`comptine users`: accounts and tokens made on the server's machine work on the server."""

from __future__ import annotations

import io
from pathlib import Path

import pytest

from server.cli import main
from tests.conftest import fast_settings, open_client


def test_an_account_and_a_token_made_on_the_command_line_work(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    settings = fast_settings(tmp_path)
    url = settings.store_url()
    monkeypatch.setattr("sys.stdin", io.StringIO("a long enough password\n"))
    assert (
        main(["users", "add", "camille", "--name", "Camille D.", "--password-stdin", "--url", url])
        == 0
    )
    assert "account 'camille' made" in capsys.readouterr().out
    monkeypatch.setattr("sys.stdin", io.StringIO("another password!\n"))
    assert main(["users", "add", "Camille", "--password-stdin", "--url", url]) == 1
    assert "taken" in capsys.readouterr().err
    monkeypatch.setattr("sys.stdin", io.StringIO("short\n"))
    assert main(["users", "add", "sam", "--password-stdin", "--url", url]) == 1
    assert "at least 10 characters" in capsys.readouterr().err

    assert main(["users", "token", "camille", "--name", "export", "--url", url]) == 0
    token = capsys.readouterr().out.strip()
    assert token.startswith("cpt_")
    assert main(["users", "token", "nobody", "--url", url]) == 1

    with open_client(settings, authenticated=False) as client:
        me = client.get("/api/auth/me", headers={"Authorization": f"Bearer {token}"}).json()
        assert (me["username"], me["name"], me["via"]) == ("camille", "Camille D.", "token")
        login = client.post(
            "/login",
            data={"username": "camille", "password": "a long enough password"},
            follow_redirects=False,
        )
        assert login.headers["location"] == "/dashboard"


def test_reset_password_prints_a_one_time_password(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    settings = fast_settings(tmp_path)
    with open_client(settings, authenticated=False):
        pass  # the first run made "admin"
    assert main(["users", "reset-password", "admin", "--url", settings.store_url()]) == 0
    password = capsys.readouterr().out.split("one-time password for admin: ")[1].split()[0]
    with open_client(settings, authenticated=False) as client:
        login = client.post(
            "/login", data={"username": "admin", "password": password}, follow_redirects=False
        )
        assert login.headers["location"] == "/account/password"
    assert main(["users", "reset-password", "nobody", "--url", settings.store_url()]) == 1
