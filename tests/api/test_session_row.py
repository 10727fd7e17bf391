"""Creating a session writes its row off the event loop: a slow insert holds up neither the
pages nor the emergency stop, and a refused insert (the child erased meanwhile, the database
down) answers 409 or 503 with nothing half-created."""

from __future__ import annotations

import threading
from collections.abc import Callable
from typing import Any

import pytest
from fastapi.testclient import TestClient
from sqlalchemy.exc import OperationalError

from server.config import Settings
from server.store.models import Child, SessionRow
from server.store.session_log import SqlSessionLog
from tests.api.helpers import create_session, receive_until, wait_state
from tests.conftest import open_client, services_of

GATE_TIMEOUT_S = 20.0
BODY = {"child_name": "Léo", "rhyme_id": "mains-en-lair"}


class SlowInsert:
    """Holds every session-row insert until :meth:`release`, running ``before`` first."""

    def __init__(self, before: Callable[[], None] | None = None) -> None:
        self.entered = threading.Event()
        self._gate = threading.Event()
        self._before = before

    def install(self, monkeypatch: pytest.MonkeyPatch) -> None:
        original = SqlSessionLog.opened

        def opened(log: SqlSessionLog, *args: Any, **kwargs: Any) -> None:
            self.entered.set()
            if not self._gate.wait(GATE_TIMEOUT_S):
                raise TimeoutError("the test never released the database")
            if self._before is not None:
                self._before()
            original(log, *args, **kwargs)

        monkeypatch.setattr(SqlSessionLog, "opened", opened)

    def release(self) -> None:
        self._gate.set()


def _in_thread(call: Callable[[], Any]) -> tuple[threading.Thread, list[Any]]:
    """Make a request on its own thread; its response lands in the list once it answers."""
    answers: list[Any] = []
    thread = threading.Thread(target=lambda: answers.append(call()), daemon=True)
    thread.start()
    return thread, answers


def _stored(client: TestClient) -> list[str]:
    store = services_of(client).store
    assert store is not None
    with store.sessions() as db:
        return [row.id for row in db.query(SessionRow)]


def test_a_slow_session_insert_holds_up_neither_the_pages_nor_the_emergency_stop(
    client: TestClient, monkeypatch: pytest.MonkeyPatch
) -> None:
    playing = create_session(client)["session_id"]
    assert client.post(f"/api/sessions/{playing}/start").status_code == 200
    wait_state(client, playing, lambda s: s["phase"] == "respond")
    slow = SlowInsert()
    slow.install(monkeypatch)
    creating, answers = _in_thread(lambda: client.post("/api/sessions", json=BODY))
    try:
        assert slow.entered.wait(10), "the session row was never written"
        with client.websocket_connect("/ws/dashboard") as ws:
            assert receive_until(ws, "state")["session_id"] == playing
            stopped = client.post(f"/api/sessions/{playing}/emergency-stop")
            assert stopped.status_code == 200 and stopped.json()["status"] == "paused"
            # Not there until its row is: nobody can start a session the database lacks.
            assert [s["session_id"] for s in client.get("/api/sessions").json()] == [playing]
            assert answers == []
            slow.release()
            created = receive_until(ws, "state", lambda s: s["session_id"] != playing)
        creating.join(10)
    finally:
        slow.release()
    assert [a.status_code for a in answers] == [201]
    new = answers[0].json()["session_id"]
    assert created["session_id"] == new and created["status"] == "ready"
    assert [s["session_id"] for s in client.get("/api/sessions").json()] == [playing, new]
    assert client.get(f"/api/history/{new}").json()["status"] == "ready"


def test_a_child_erased_while_their_session_is_created_gets_a_409(
    client: TestClient, monkeypatch: pytest.MonkeyPatch
) -> None:
    child = client.post("/api/children", json={"display_name": "Mila"}).json()
    store = services_of(client).store
    assert store is not None

    def erase() -> None:  # after the route checked the child, before the row is written
        with store.sessions.begin() as db:
            db.delete(db.get_one(Child, child["id"]))

    slow = SlowInsert(erase)
    slow.install(monkeypatch)
    slow.release()
    response = client.post("/api/sessions", json={**BODY, "child_id": child["id"]})
    assert response.status_code == 409, response.text
    assert f"child {child['id']} was erased meanwhile" in response.json()["detail"]
    assert client.get("/api/sessions").json() == []
    assert _stored(client) == []
    monkeypatch.undo()  # the server goes on: the next session is created
    assert create_session(client)["status"] == "ready"


def test_a_database_error_while_a_session_is_created_gets_a_503(
    client: TestClient, monkeypatch: pytest.MonkeyPatch
) -> None:
    def down(*args: Any, **kwargs: Any) -> None:
        del args, kwargs
        raise OperationalError(
            "INSERT INTO sessions", {}, Exception("server closed the connection")
        )

    monkeypatch.setattr(SqlSessionLog, "_insert", down)
    response = client.post("/api/sessions", json=BODY)
    assert response.status_code == 503, response.text
    assert "did not record the session" in response.json()["detail"]
    assert client.get("/api/sessions").json() == []


def test_two_resumes_of_one_session_during_a_slow_insert_give_one_session(
    settings: Settings, monkeypatch: pytest.MonkeyPatch
) -> None:
    with open_client(settings) as before:  # the server stops while the session plays
        old = create_session(before)["session_id"]
        assert before.post(f"/api/sessions/{old}/start").status_code == 200
    slow = SlowInsert()
    slow.install(monkeypatch)
    with open_client(settings) as client:
        _resume_twice(client, slow, old)


def _resume_twice(client: TestClient, slow: SlowInsert, old: str) -> None:
    first, answers = _in_thread(lambda: client.post(f"/api/history/{old}/resume"))
    try:
        assert slow.entered.wait(10)
        second = client.post(f"/api/history/{old}/resume")
        assert second.status_code == 409
        assert "already resumed" in second.json()["detail"]
        slow.release()
        first.join(10)
    finally:
        slow.release()
    assert [a.status_code for a in answers] == [201]
    assert answers[0].json()["session_id"] == answers[0].json()["resumed_from"] == old
    assert [s["session_id"] for s in client.get("/api/sessions").json()] == [old]
    assert client.post(f"/api/history/{old}/resume").status_code == 409
