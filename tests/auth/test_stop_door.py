"""The emergency stop's own door: never refused to a page or script that was logged in (an
ended login, a locked database, a restart), always refused to a stranger."""

from __future__ import annotations

import asyncio
import sqlite3
import threading
import time
from collections.abc import Iterator
from concurrent.futures import ThreadPoolExecutor
from contextlib import contextmanager
from pathlib import Path

from fastapi.testclient import TestClient
from sqlalchemy import update

from server.store.models import LoginSession, utcnow
from tests.conftest import ADMIN_PASSWORD, api_token, fast_settings, open_client, services_of

STOP = "/api/robot/emergency-stop"


def log_in(client: TestClient) -> None:
    answer = client.post(
        "/login",
        data={"username": "admin", "password": ADMIN_PASSWORD, "next": "/dashboard"},
        follow_redirects=False,
    )
    assert answer.status_code == 303, answer.text


def end_every_login(client: TestClient) -> None:
    """Every login's time runs out (as 12 hours of an open dashboard do)."""
    store = services_of(client).store
    assert store is not None
    with store.sessions.begin() as db:
        db.execute(update(LoginSession).values(expires_at=utcnow()))
    time.sleep(0.01)


@contextmanager
def database_locked(path: Path) -> Iterator[None]:
    """Another program holds the SQLite file's write lock (a backup, a stuck server)."""
    other = sqlite3.connect(path, timeout=0.1, isolation_level=None)
    try:
        other.execute("BEGIN EXCLUSIVE")
        yield
    finally:
        other.execute("ROLLBACK")
        other.close()


def assert_stopped(client: TestClient, **kwargs: object) -> None:
    started = time.monotonic()
    answer = client.post(STOP, **kwargs)  # type: ignore[arg-type]
    took = time.monotonic() - started
    assert answer.status_code == 200, answer.text
    assert answer.json()["latched"] is True
    assert services_of(client).robot.stop_latched
    # Not a speed goal (scripts/bench_stop.py measures that): the database's 5 s busy wait
    # must not be on the way.
    assert took < 3.0, took


def release(client: TestClient, token: str) -> None:
    """The therapist's release (a valid credential, the database answering)."""
    answer = client.post(
        "/api/robot/release",
        headers={"Authorization": f"Bearer {token}"},
        json={"stop_id": services_of(client).robot.stop_id},
    )
    assert answer.status_code == 200, answer.text
    assert not services_of(client).robot.stop_latched


def test_a_dashboard_whose_login_ended_still_stops_the_robot_and_nothing_else(
    tmp_path: Path,
) -> None:
    with open_client(fast_settings(tmp_path), authenticated=False) as client:
        token = api_token(client)
        log_in(client)
        assert client.get("/api/auth/me").status_code == 200
        end_every_login(client)
        assert client.get("/api/sessions").status_code == 401  # everything else asks again
        assert_stopped(client)
        assert client.post("/api/robot/release").status_code == 401  # the release does not
        release(client, token)
        client.post("/logout", follow_redirects=False)
        assert_stopped(client)  # logged out: the page's stop pass still stops the robot


def test_a_stranger_is_refused_and_a_forged_pass_opens_nothing(tmp_path: Path) -> None:
    with open_client(fast_settings(tmp_path), authenticated=False) as client:
        assert client.post(STOP).status_code == 401
        client.cookies.set("comptine_stop", "1.99999999999.deadbeef", path="/api")
        assert client.post(STOP).status_code == 401
        forged = {"Authorization": "Bearer cpt_not-a-token"}
        assert client.post(STOP, headers=forged).status_code == 401
        assert not services_of(client).robot.stop_latched


def test_a_token_stops_the_robot_while_the_database_is_locked(tmp_path: Path) -> None:
    settings = fast_settings(tmp_path)
    with open_client(settings, authenticated=False) as client:
        token = api_token(client)
        assert client.get("/api/sessions", headers={"Authorization": f"Bearer {token}"}).is_success
        with database_locked(settings.data_dir / "comptine.db"):
            assert_stopped(client, headers={"Authorization": f"Bearer {token}"})
        release(client, token)


def test_after_a_restart_an_old_token_and_an_ended_login_still_stop_a_locked_server(
    tmp_path: Path,
) -> None:
    settings = fast_settings(tmp_path)
    with open_client(settings, authenticated=False) as first:
        log_in(first)
        token = api_token(first)  # made, never used: the restart reads it from the database
        cookies = dict(first.cookies.items())
        stop_pass = first.cookies.get("comptine_stop", path="/api")
        end_every_login(first)
    assert stop_pass
    with open_client(settings, authenticated=False) as second:
        with database_locked(settings.data_dir / "comptine.db"):
            assert_stopped(second, headers={"Authorization": f"Bearer {token}"})
        release(second, token)
        second.cookies.set("comptine_session", cookies["comptine_session"])
        second.cookies.set("comptine_stop", stop_pass, path="/api")
        with database_locked(settings.data_dir / "comptine.db"):
            assert_stopped(second)
        release(second, token)


def test_a_resume_sent_before_a_stop_and_its_release_is_refused_once_the_database_frees(
    tmp_path: Path,
) -> None:
    """Resume sent, held on its way by a locked database; the stop pressed and released
    meanwhile: when the Resume is handled at last, it is refused, and nothing plays."""
    settings = fast_settings(tmp_path)
    with open_client(settings, authenticated=False) as client:
        token = api_token(client)
        auth = {"Authorization": f"Bearer {token}"}
        sid = client.post(
            "/api/sessions", headers=auth, json={"child_name": "Léo", "rhyme_id": "mains-en-lair"}
        ).json()["session_id"]
        assert client.post(f"/api/sessions/{sid}/start", headers=auth).is_success
        assert client.post(f"/api/sessions/{sid}/pause", headers=auth).is_success
        robot = services_of(client).robot
        with ThreadPoolExecutor(2) as pool:
            with database_locked(settings.data_dir / "comptine.db"):
                resume = pool.submit(client.post, f"/api/sessions/{sid}/resume", headers=auth)
                time.sleep(0.5)
                assert not resume.done(), "the Resume was meant to wait for the database"
                assert_stopped(client, headers=auth)
                released = pool.submit(
                    client.post, "/api/robot/release", headers=auth, json={"stop_id": robot.stop_id}
                )
                time.sleep(1.0)
            assert released.result().status_code == 200, released.result().text
            answer = resume.result()
        assert answer.status_code == 409, answer.text
        assert "before the emergency stop" in answer.json()["detail"]
        state = client.get(f"/api/sessions/{sid}", headers=auth).json()
        assert (state["status"], state["paused_reasons"]) == ("paused", ["therapist"])
        # The therapist's own Resume, after the release, plays.
        again = client.post(f"/api/sessions/{sid}/resume", headers=auth)
        assert again.json()["status"] == "running"


def test_a_credential_never_seen_is_looked_up_beside_a_full_shared_pool(tmp_path: Path) -> None:
    """Made by another server on the database, never used here: looked up on the stop's own
    threads, so a shared pool held by slow work does not make the stop wait its turn."""
    settings = fast_settings(tmp_path)
    with open_client(settings, authenticated=False) as client:
        token = api_token(client)  # in the database, never seen by this server
        gate = threading.Event()

        async def fill_the_pool() -> None:
            loop = asyncio.get_running_loop()
            for _ in range(64):
                loop.run_in_executor(None, gate.wait, 10)

        try:
            client.portal.call(fill_the_pool)  # type: ignore[union-attr]
            assert_stopped(client, headers={"Authorization": f"Bearer {token}"})
        finally:
            gate.set()
        release(client, token)
