"""`comptine users`: accounts and tokens made on the server's machine work on the server."""

from __future__ import annotations

import io

import pytest
from fastapi.testclient import TestClient

from server.cli import main
from server.config import Settings
from tests.conftest import open_client


class Users:
    """`comptine users` on the database of one test's data folder."""

    def __init__(self, settings: Settings, monkeypatch: pytest.MonkeyPatch) -> None:
        self.settings = settings
        self._monkeypatch = monkeypatch

    def __call__(self, *args: str, stdin: str = "") -> int:
        """Run ``comptine users ARGS --url`` (the folder's database), ``stdin`` typed in;
        its exit code."""
        self._monkeypatch.setattr("sys.stdin", io.StringIO(stdin))
        return main(["users", *args, "--url", self.settings.store_url()])


@pytest.fixture
def users(settings: Settings, monkeypatch: pytest.MonkeyPatch) -> Users:
    """`comptine users` on the database of the test's settings (a fresh data folder)."""
    return Users(settings, monkeypatch)


def test_an_account_and_a_token_made_on_the_command_line_work(
    users: Users, capsys: pytest.CaptureFixture[str]
) -> None:
    add = ("add", "camille", "--name", "Camille D.", "--password-stdin")
    assert users(*add, stdin="a long enough password\n") == 0
    assert "account 'camille' made" in capsys.readouterr().out
    assert users("add", "Camille", "--password-stdin", stdin="another password!\n") == 1
    assert "taken" in capsys.readouterr().err
    assert users("add", "sam", "--password-stdin", stdin="short\n") == 1
    assert "at least 10 characters" in capsys.readouterr().err

    assert users("token", "camille", "--name", "export") == 0
    token = capsys.readouterr().out.strip()
    assert token.startswith("cpt_")
    assert users("token", "nobody") == 1

    with open_client(users.settings, authenticated=False) as client:
        me = client.get("/api/auth/me", headers={"Authorization": f"Bearer {token}"}).json()
        assert (me["username"], me["name"], me["via"]) == ("camille", "Camille D.", "token")
        login = client.post(
            "/login",
            data={"username": "camille", "password": "a long enough password"},
            follow_redirects=False,
        )
        assert login.headers["location"] == "/dashboard"


def test_reset_password_prints_a_one_time_password(
    users: Users, capsys: pytest.CaptureFixture[str]
) -> None:
    with open_client(users.settings, authenticated=False):
        pass  # the first run made "admin"
    assert users("reset-password", "admin") == 0
    password = capsys.readouterr().out.split("one-time password for admin: ")[1].split()[0]
    with open_client(users.settings, authenticated=False) as client:
        login = client.post(
            "/login", data={"username": "admin", "password": password}, follow_redirects=False
        )
        assert login.headers["location"] == "/account/password"
    assert users("reset-password", "nobody") == 1


def test_a_reset_revokes_the_tokens_and_an_account_can_be_listed_revoked_and_disabled(
    users: Users, capsys: pytest.CaptureFixture[str]
) -> None:
    assert users("add", "bob", "--password-stdin", stdin="bob's long password\n") == 0
    tokens = []
    for name in ("export", "backup"):
        assert users("token", "bob", "--name", name) == 0
        tokens.append(capsys.readouterr().out.strip().splitlines()[-1])

    def answers(token: str) -> int:
        with open_client(users.settings, authenticated=False) as client:
            headers = {"Authorization": f"Bearer {token}"}
            return client.get("/api/auth/me", headers=headers).status_code

    assert users("tokens", "bob") == 0
    listed = capsys.readouterr().out
    assert "export" in listed and "backup" in listed and tokens[0] not in listed, "never shown"
    token_id = next(line.split("\t")[0] for line in listed.splitlines() if "\texport\t" in line)
    assert users("revoke", "bob", token_id) == 0
    assert answers(tokens[0]) == 401 and answers(tokens[1]) == 200

    # A reset is for a password someone else may know: the tokens go with it, for good.
    assert users("reset-password", "bob") == 0
    assert "tokens are revoked" in capsys.readouterr().out
    assert answers(tokens[1]) == 401

    assert users("token", "bob") == 0
    fresh = capsys.readouterr().out.strip().splitlines()[-1]
    assert users("disable", "bob") == 0
    assert answers(fresh) == 401
    with open_client(users.settings, authenticated=False) as client:
        login = client.post("/login", data={"username": "bob", "password": "x" * 12})
        assert login.status_code == 401
    assert users("enable", "bob") == 0
    assert answers(fresh) == 401, "enabled again, its tokens stay revoked"
    assert users("disable", "nobody") == 1


def test_a_token_cannot_make_tokens(client: TestClient) -> None:
    answer = client.post("/api/auth/tokens", json={"name": "more"})
    assert answer.status_code == 403 and "cannot make tokens" in answer.json()["detail"]
