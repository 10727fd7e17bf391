"""Trials survive the server: through the app, and across a SIGKILL of a real server process."""

from __future__ import annotations

import os
import signal
from collections.abc import Callable, Iterator
from datetime import timedelta
from pathlib import Path
from typing import Any

import httpx
import pytest

from server.auth.accounts import AccountStore
from server.store.engine import make_engine, make_session_factory
from server.store.session_log import SqlSessionLog
from server.store.trials import SqlTrialStore
from tests.api.helpers import create_session
from tests.conftest import ADMIN_PASSWORD, fast_settings, open_client
from tests.server_process import Server, poll

# Generous: a few trials on a loaded 2-core machine.
TRIALS_TIMEOUT_S = 45.0


def _readers(url: str) -> tuple[SqlTrialStore, SqlSessionLog, Callable[[], None]]:
    engine = make_engine(url)
    factory = make_session_factory(engine)
    return SqlTrialStore(factory), SqlSessionLog(factory), engine.dispose


def test_the_apps_sessions_and_trials_are_in_the_database(tmp_path: Path) -> None:
    settings = fast_settings(tmp_path)
    with open_client(settings) as client:
        sid = create_session(client)["session_id"]
        client.post(f"/api/sessions/{sid}/start")
        client.post(f"/api/sessions/{sid}/skip")
        served = client.get(f"/api/sessions/{sid}/trials").json()
        client.post(f"/api/sessions/{sid}/stop")
    assert (tmp_path / "var" / "comptine.db").is_file()
    trials, log, close = _readers(settings.store_url())
    try:
        assert [t.model_dump(mode="json") for t in trials.list(sid)] == served
        assert log.status(sid) == "ended"
    finally:
        close()


def test_a_session_playing_when_the_server_stops_is_interrupted(tmp_path: Path) -> None:
    settings = fast_settings(tmp_path)
    with open_client(settings) as client:
        playing = create_session(client)["session_id"]
        client.post(f"/api/sessions/{playing}/start")
        waiting = create_session(client)["session_id"]
    _, log, close = _readers(settings.store_url())
    try:
        assert log.status(playing) == "interrupted"
        point = log.resume_point(playing)
        assert point.next_line == point.trial_count  # one trial per line so far
        assert log.status(waiting) == "ready"
    finally:
        close()


def _token_header(url: str) -> dict[str, str]:
    """An API token of the first account, made in the database the server uses."""
    engine = make_engine(url)
    try:
        accounts = AccountStore(make_session_factory(engine), login_ttl=timedelta(hours=1))
        admin = accounts.find("admin")
        assert admin is not None
        return {"Authorization": f"Bearer {accounts.create_token(admin.therapist_id, 'test')[1]}"}
    finally:
        engine.dispose()


@pytest.fixture
def server(db_url: str, tmp_path: Path) -> Iterator[Server]:
    """A server (not started) with the simulated robot speaking instantly and child imitating."""
    env = {
        **os.environ,
        "COMPTINE_DATA_DIR": str(tmp_path / "var"),
        "COMPTINE_DATABASE_URL": db_url,
        "COMPTINE_CAMERA": "sim-child",
        "COMPTINE_DEMO": "true",
        "COMPTINE_ROBOT__TIME_SCALE": "0",
        "COMPTINE_RESPONSE_WINDOW_S": "2.0",
        "COMPTINE_HOLD_S": "0.2",
        "COMPTINE_BETWEEN_LINES_S": "0",
        "COMPTINE_ADMIN_PASSWORD": ADMIN_PASSWORD,
    }
    running = Server(env, tmp_path / "server.log")
    try:
        yield running
    finally:
        running.kill()


@pytest.mark.timeout(150)
def test_completed_trials_survive_a_sigkill(
    server: Server, db_url: str, request: pytest.FixtureRequest
) -> None:
    proc = server.start()
    api = httpx.Client(base_url=server.url, headers=_token_header(db_url), timeout=10)
    request.addfinalizer(api.close)
    body = {"child_name": "Léa", "rhyme_id": "mains-en-lair"}
    created = api.post("/api/sessions", json=body)
    assert created.status_code == 201, created.text
    sid = created.json()["session_id"]
    assert api.post(f"/api/sessions/{sid}/start").status_code == 200

    def two_trials() -> list[dict[str, Any]] | None:
        trials: list[dict[str, Any]] = api.get(f"/api/sessions/{sid}/trials", timeout=5).json()
        return trials if len(trials) >= 2 else None

    reported = poll(two_trials, TRIALS_TIMEOUT_S, "two trials", proc)
    server.kill()  # mid-session: no shutdown hook runs
    assert proc.returncode == -signal.SIGKILL

    server.start()  # same data folder: start-up finds the session unfinished
    trials, log, close = _readers(db_url)
    try:
        stored = [t.model_dump(mode="json") for t in trials.list(sid)]
        assert stored[: len(reported)] == reported  # every reported trial, unchanged
        assert [t["index"] for t in stored] == list(range(len(stored)))
        point = log.resume_point(sid)
        assert point.status == "interrupted"
        assert point.trial_count == len(stored)
        # Resumable from the line after the last one recorded.
        assert point.next_line == min(stored[-1]["line_index"] + 1, point.line_count)
    finally:
        close()
    server.stop()
