"""`comptine users`: accounts and tokens made on the server's machine work on the server."""

from __future__ import annotations

import io
from pathlib import Path

import pytest
from fastapi.testclient import TestClient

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


def test_a_reset_revokes_the_tokens_and_an_account_can_be_listed_revoked_and_disabled(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    settings = fast_settings(tmp_path)
    url = settings.store_url()
    monkeypatch.setattr("sys.stdin", io.StringIO("bob's long password\n"))
    assert main(["users", "add", "bob", "--password-stdin", "--url", url]) == 0
    tokens = []
    for name in ("export", "backup"):
        assert main(["users", "token", "bob", "--name", name, "--url", url]) == 0
        tokens.append(capsys.readouterr().out.strip().splitlines()[-1])

    def answers(token: str) -> int:
        with open_client(settings, authenticated=False) as client:
            headers = {"Authorization": f"Bearer {token}"}
            return client.get("/api/auth/me", headers=headers).status_code

    assert main(["users", "tokens", "bob", "--url", url]) == 0
    listed = capsys.readouterr().out
    assert "export" in listed and "backup" in listed and tokens[0] not in listed, "never shown"
    token_id = next(line.split("\t")[0] for line in listed.splitlines() if "\texport\t" in line)
    assert main(["users", "revoke", "bob", token_id, "--url", url]) == 0
    assert answers(tokens[0]) == 401 and answers(tokens[1]) == 200

    # A reset is for a password someone else may know: the tokens go with it, for good.
    assert main(["users", "reset-password", "bob", "--url", url]) == 0
    assert "tokens are revoked" in capsys.readouterr().out
    assert answers(tokens[1]) == 401

    assert main(["users", "token", "bob", "--url", url]) == 0
    fresh = capsys.readouterr().out.strip().splitlines()[-1]
    assert main(["users", "disable", "bob", "--url", url]) == 0
    assert answers(fresh) == 401
    with open_client(settings, authenticated=False) as client:
        login = client.post("/login", data={"username": "bob", "password": "x" * 12})
        assert login.status_code == 401
    assert main(["users", "enable", "bob", "--url", url]) == 0
    assert answers(fresh) == 401, "enabled again, its tokens stay revoked"
    assert main(["users", "disable", "nobody", "--url", url]) == 1


def test_a_token_cannot_make_tokens(client: TestClient) -> None:
    answer = client.post("/api/auth/tokens", json={"name": "more"})
    assert answer.status_code == 403 and "cannot make tokens" in answer.json()["detail"]
