"""The dashboard login: form, cookie, logout, throttling and the first run's one-time password."""

from __future__ import annotations

import threading
from collections.abc import Iterator
from datetime import datetime, timedelta
from http.cookies import SimpleCookie
from pathlib import Path

import pytest
from fastapi.testclient import TestClient
from sqlalchemy import select, update

from server.store.models import LoginSession, utcnow
from tests.conftest import ADMIN_PASSWORD, fast_settings, open_client, services_of


def _login(client: TestClient, username: str, password: str, next: str = "/dashboard") -> object:
    return client.post(
        "/login",
        data={"username": username, "password": password, "next": next},
        follow_redirects=False,
    )


def set_cookies(response: object) -> SimpleCookie:
    """Every cookie an answer sets (one Set-Cookie header each), by name."""
    jar: SimpleCookie = SimpleCookie()
    for header in response.headers.get_list("set-cookie"):  # type: ignore[attr-defined]
        jar.load(header)
    return jar


def test_logging_in_sets_a_safe_cookie_that_opens_the_dashboard(anonymous: TestClient) -> None:
    assert anonymous.get("/dashboard", follow_redirects=False).headers["location"] == (
        "/login?next=/dashboard"
    )
    form = anonymous.get("/login?next=/children")
    assert 'name="password"' in form.text and 'value="/children"' in form.text

    response = _login(anonymous, "admin", ADMIN_PASSWORD, next="/children")
    assert response.status_code == 303  # type: ignore[attr-defined]
    assert response.headers["location"] == "/children"  # type: ignore[attr-defined]
    cookie = set_cookies(response)["comptine_session"]
    assert cookie["httponly"] and cookie["samesite"].lower() == "strict"
    assert not cookie["secure"]  # plain http here: "auto" marks it Secure over HTTPS only
    # The stop pass: as safe, sent to the API only, and it outlives the login.
    stop_pass = set_cookies(response)["comptine_stop"]
    assert stop_pass["httponly"] and stop_pass["samesite"].lower() == "strict"
    assert stop_pass["path"] == "/api" and int(stop_pass["max-age"]) > int(cookie["max-age"])

    assert anonymous.get("/dashboard").status_code == 200
    assert anonymous.get("/api/auth/me").json()["via"] == "cookie"
    with anonymous.websocket_connect("/ws/dashboard") as ws:
        assert ws.receive_json()["topic"] == "state"

    anonymous.post("/logout", follow_redirects=False)
    assert anonymous.get("/api/sessions").status_code == 401


def test_the_cookie_is_secure_over_https(tmp_path: Path) -> None:
    with open_client(fast_settings(tmp_path), authenticated=False) as client:
        client.base_url = client.base_url.copy_with(scheme="https")
        response = _login(client, "admin", ADMIN_PASSWORD)
        cookie = set_cookies(response)["comptine_session"]
        assert cookie["secure"]


def test_a_wrong_password_says_so_and_never_logs_in(anonymous: TestClient) -> None:
    response = _login(anonymous, "admin", "not the password")
    assert response.status_code == 401  # type: ignore[attr-defined]
    assert "Wrong username or password" in response.text  # type: ignore[attr-defined]
    assert "set-cookie" not in response.headers  # type: ignore[attr-defined]
    unknown = _login(anonymous, "nobody", "not the password")
    assert unknown.status_code == 401  # type: ignore[attr-defined]


def test_repeated_failures_lock_the_login_even_with_the_right_password(
    anonymous: TestClient,
) -> None:
    for _ in range(5):
        assert _login(anonymous, "admin", "guess").status_code == 401  # type: ignore[attr-defined]
    locked = _login(anonymous, "admin", ADMIN_PASSWORD)
    assert locked.status_code == 429  # type: ignore[attr-defined]
    assert int(locked.headers["retry-after"]) > 0  # type: ignore[attr-defined]
    assert "Too many failed logins" in locked.text  # type: ignore[attr-defined]


def test_the_next_page_stays_on_this_server(anonymous: TestClient) -> None:
    for target in ("https://evil.example/", "//evil.example/x", "/\\evil.example"):
        response = _login(anonymous, "admin", ADMIN_PASSWORD, next=target)
        assert response.headers["location"] == "/dashboard"  # type: ignore[attr-defined]


@pytest.fixture
def first_run(
    tmp_path: Path, capfd: pytest.CaptureFixture[str]
) -> Iterator[tuple[TestClient, str]]:
    """A server on an empty database with no configured password: it prints a one-time one."""
    settings = fast_settings(tmp_path, admin_password=None)
    with open_client(settings, authenticated=False) as client:
        printed = capfd.readouterr().err
        yield client, printed


def test_the_first_run_prints_a_one_time_password_to_replace(
    first_run: tuple[TestClient, str],
) -> None:
    client, printed = first_run
    assert "First run: log in at" in printed and "username: admin" in printed
    password = printed.split("one-time password: ")[1].split()[0]
    assert "one-time password the server printed" in client.get("/login").text

    response = _login(client, "admin", password)
    assert response.headers["location"] == "/account/password"  # type: ignore[attr-defined]
    # Until the password is changed, nothing else opens.
    assert client.get("/api/sessions").status_code == 403
    assert client.get("/dashboard", follow_redirects=False).headers["location"] == (
        "/account/password"
    )
    short = client.post(
        "/account/password",
        data={"current_password": password, "new_password": "short", "repeat_password": "short"},
    )
    assert short.status_code == 422 and "at least 10 characters" in short.text
    new = "a long new password"
    changed = client.post(
        "/account/password",
        data={"current_password": password, "new_password": new, "repeat_password": new},
        follow_redirects=False,
    )
    # Straight on to the dashboard, logged in: no second login, no one-time password asked.
    assert (changed.status_code, changed.headers["location"]) == (303, "/dashboard")
    assert client.get("/api/sessions").status_code == 200
    page = client.get("/dashboard")
    assert page.status_code == 200 and 'id="setup"' in page.text
    client.cookies.clear()
    assert client.get("/api/sessions").status_code == 401
    # Changed: the login page speaks of it no more (issue 28, point 9).
    form = client.get("/login").text
    assert "one-time password" not in form and "A forgotten password" in form
    assert _login(client, "admin", password).status_code == 401  # type: ignore[attr-defined]
    assert _login(client, "admin", new).headers["location"] == "/dashboard"  # type: ignore[attr-defined]
    assert client.get("/api/sessions").status_code == 200


def test_the_one_time_password_is_printed_only_once(
    tmp_path: Path, capfd: pytest.CaptureFixture[str]
) -> None:
    settings = fast_settings(tmp_path, admin_password=None)
    with open_client(settings, authenticated=False):
        assert "one-time password" in capfd.readouterr().err
    with open_client(settings, authenticated=False):
        assert "one-time password" not in capfd.readouterr().err


def _expiry(client: TestClient) -> datetime:
    store = services_of(client).store
    assert store is not None
    with store.sessions() as db:
        return db.scalars(select(LoginSession.expires_at)).one()


def _leave_an_hour(client: TestClient) -> None:
    """The login was opened long ago: an hour of its lifetime is left."""
    store = services_of(client).store
    assert store is not None
    with store.sessions.begin() as db:
        db.execute(update(LoginSession).values(expires_at=utcnow() + timedelta(hours=1)))


@pytest.mark.parametrize("path", ["/api/auth/me", "/dashboard"])
def test_a_login_in_use_lives_on_and_its_cookie_with_it(anonymous: TestClient, path: str) -> None:
    _login(anonymous, "admin", ADMIN_PASSWORD)
    lifetime = timedelta(hours=services_of(anonymous).settings.login_hours)
    fresh = anonymous.get(path)
    assert fresh.status_code == 200
    assert "comptine_session" not in set_cookies(fresh), "a young login is not rewritten"

    _leave_an_hour(anonymous)
    used = anonymous.get(path)
    assert used.status_code == 200
    cookie = set_cookies(used)["comptine_session"]
    assert int(cookie["max-age"]) == int(lifetime.total_seconds())
    assert cookie["httponly"] and cookie["samesite"].lower() == "strict"
    assert _expiry(anonymous) - utcnow() > lifetime - timedelta(minutes=1)
    # Renewed once: the next request writes nothing.
    assert "comptine_session" not in set_cookies(anonymous.get(path))


def test_an_unused_login_still_ends(anonymous: TestClient) -> None:
    _login(anonymous, "admin", ADMIN_PASSWORD)
    store = services_of(anonymous).store
    assert store is not None
    with store.sessions.begin() as db:
        db.execute(update(LoginSession).values(expires_at=utcnow() - timedelta(seconds=1)))
    assert anonymous.get("/api/auth/me").status_code == 401
    assert anonymous.get("/dashboard", follow_redirects=False).status_code == 303


def test_a_strangers_failures_never_lock_the_owner_out_from_another_address(
    anonymous: TestClient,
) -> None:
    for _ in range(8):
        assert _login(anonymous, "admin", "guess").status_code in (401, 429)  # type: ignore[attr-defined]
    assert _login(anonymous, "admin", ADMIN_PASSWORD).status_code == 429  # type: ignore[attr-defined]
    # The owner, at their own desk (the same server: its services are already up).
    owner = TestClient(anonymous.app, client=("192.0.2.10", 50000))
    assert _login(owner, "admin", ADMIN_PASSWORD).status_code == 303  # type: ignore[attr-defined]


def test_logins_sent_at_once_from_one_address_cannot_slip_past_the_limit(
    anonymous: TestClient,
) -> None:
    answers: list[int] = []

    def guess() -> None:
        answers.append(_login(anonymous, "admin", "guess").status_code)  # type: ignore[attr-defined]

    threads = [threading.Thread(target=guess) for _ in range(24)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join(30)
    assert len(answers) == 24
    assert answers.count(401) <= 5, answers  # checked: at most the limit, the rest refused
    assert set(answers) <= {401, 429}


def test_a_password_hashed_with_older_parameters_is_remade_at_the_next_login(
    anonymous: TestClient,
) -> None:
    """Hashes of argon2-cffi's default (64 MiB) become OWASP's 19 MiB ones, and still log in."""
    from argon2 import PasswordHasher

    from server.store.models import Therapist

    store = services_of(anonymous).store
    assert store is not None
    with store.sessions.begin() as db:
        db.execute(
            update(Therapist)
            .where(Therapist.username == "admin")
            .values(password_hash=PasswordHasher().hash(ADMIN_PASSWORD))
        )
    answer = anonymous.post(
        "/login", data={"username": "admin", "password": ADMIN_PASSWORD}, follow_redirects=False
    )
    assert answer.status_code == 303
    with store.sessions() as db:
        stored = db.scalar(select(Therapist.password_hash).where(Therapist.username == "admin"))
    assert stored is not None and "$m=19456,t=2,p=1$" in stored
