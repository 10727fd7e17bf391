"""Two servers (one per robot) on one PostgreSQL database, as real processes: each serves its
own session, each lists the other's, and a session resumes once however the two race."""

from __future__ import annotations

import os
import threading
from collections.abc import Iterator
from pathlib import Path

import httpx
import pytest

from tests.conftest import ADMIN_PASSWORD, PG_ENV, _empty
from tests.server_process import Server
from tests.store.test_persistence import _token_header

pytestmark = pytest.mark.skipif(
    not os.environ.get(PG_ENV), reason=f"no PostgreSQL: set {PG_ENV} to run two servers on it"
)
BODY = {"child_name": "Léa", "rhyme_id": "mains-en-lair"}


def _env(db_url: str, data: Path) -> dict[str, str]:
    return {
        **os.environ,
        "COMPTINE_DATA_DIR": str(data),
        "COMPTINE_DATABASE_URL": db_url,
        "COMPTINE_CAMERA": "sim-child",
        "COMPTINE_DEMO": "false",
        "COMPTINE_ROBOT__TIME_SCALE": "0",
        "COMPTINE_BETWEEN_LINES_S": "0",
        "COMPTINE_ADMIN_PASSWORD": ADMIN_PASSWORD,
    }


@pytest.fixture
def servers(tmp_path: Path) -> Iterator[tuple[Server, Server]]:
    """Two servers (started) on the shared, emptied test database, each its own data folder."""
    url = os.environ[PG_ENV]
    _empty(url)
    first = Server(_env(url, tmp_path / "a"), tmp_path / "a.log")
    second = Server(_env(url, tmp_path / "b"), tmp_path / "b.log")
    try:
        first.start()
        second.start()
        yield first, second
    finally:
        first.kill()
        second.kill()
        _empty(url)


@pytest.mark.timeout(170)
def test_two_servers_share_sessions_and_a_session_resumes_once(
    servers: tuple[Server, Server],
) -> None:
    first, second = servers
    auth = _token_header(os.environ[PG_ENV])
    a = httpx.Client(base_url=first.url, headers=auth, timeout=20)
    b = httpx.Client(base_url=second.url, headers=auth, timeout=20)
    try:
        # Each robot plays its own session; each server lists both.
        mine = a.post("/api/sessions", json=BODY).json()["session_id"]
        theirs = b.post("/api/sessions", json=BODY).json()["session_id"]
        assert a.post(f"/api/sessions/{mine}/start").status_code == 200
        assert b.post(f"/api/sessions/{theirs}/start").status_code == 200
        for client in (a, b):
            listed = {s["session_id"] for s in client.get("/api/history").json()}
            assert {mine, theirs} <= listed

        # The first server stops mid-session: its session is interrupted; it comes back.
        first.stop()
        first.start()
        a.close()
        a = httpx.Client(base_url=first.url, headers=auth, timeout=20)
        stored = b.get(f"/api/history/{mine}").json()
        assert stored["status"] == "interrupted"

        # Both servers resume it at the same moment: exactly one does. Which check refuses
        # the other depends on timing (its read of the history, or the row reopened only
        # while interrupted: test_sweep.py forces that case).
        gate = threading.Barrier(2)
        statuses: list[int] = []

        def resume(client: httpx.Client) -> None:
            gate.wait()
            statuses.append(client.post(f"/api/history/{mine}/resume").status_code)

        threads = [threading.Thread(target=resume, args=(c,)) for c in (a, b)]
        for thread in threads:
            thread.start()
        for thread in threads:
            thread.join(30)
        assert sorted(statuses) == [201, 409]
        assert b.get(f"/api/history/{mine}").json()["status"] == "ready"
        live = [s["session_id"] for c in (a, b) for s in c.get("/api/sessions").json()]
        assert live.count(mine) == 1
    finally:
        a.close()
        b.close()
