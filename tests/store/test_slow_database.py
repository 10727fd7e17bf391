"""A stalled database, through the real app: the pages and the emergency stop still answer,
and a trial is shown (REST list, ``trial`` event) only once it is committed."""

from __future__ import annotations

import threading
from typing import Any

import pytest
from fastapi.testclient import TestClient

from server.game.trials.records import TrialRecord
from server.store.trials import SqlTrialStore
from tests.api.helpers import create_session, receive_until, wait_state

GATE_TIMEOUT_S = 20.0


class Stall:
    """Holds every trial commit until :meth:`release` (a disk that stopped answering)."""

    def __init__(self) -> None:
        self.entered = threading.Event()
        self._gate = threading.Event()

    def install(self, monkeypatch: pytest.MonkeyPatch) -> None:
        original = SqlTrialStore.add

        def add(store: SqlTrialStore, record: TrialRecord) -> None:
            self.entered.set()
            if not self._gate.wait(GATE_TIMEOUT_S):
                raise TimeoutError("the test never released the database")
            original(store, record)

        monkeypatch.setattr(SqlTrialStore, "add", add)

    def release(self) -> None:
        self._gate.set()


def test_a_stalled_commit_holds_up_neither_the_pages_nor_the_emergency_stop(
    client: TestClient, monkeypatch: pytest.MonkeyPatch
) -> None:
    stall = Stall()
    stall.install(monkeypatch)
    sid = create_session(client)["session_id"]
    assert client.post(f"/api/sessions/{sid}/start").status_code == 200
    wait_state(client, sid, lambda s: s["phase"] == "respond")
    answers: list[int] = []  # the skip's status code, once it answers
    # The skip answers once its trial is committed: it waits on its own thread meanwhile.
    skip = threading.Thread(
        target=lambda: answers.append(client.post(f"/api/sessions/{sid}/skip").status_code),
        daemon=True,
    )
    try:
        skip.start()
        assert stall.entered.wait(10), "the skipped trial was never written"
        with client.websocket_connect("/ws/dashboard") as ws:
            # The server still talks while the commit waits.
            assert receive_until(ws, "state")["session_id"] == sid
            stopped = client.post(f"/api/sessions/{sid}/emergency-stop")
            assert stopped.status_code == 200 and stopped.json()["status"] == "paused"
            assert client.get(f"/api/sessions/{sid}/trials").json() == []  # not stored yet
            assert answers == []
            stall.release()
            reported: dict[str, Any] = receive_until(ws, "trial")
        skip.join(10)
    finally:
        stall.release()
    assert answers == [200]
    stored = client.get(f"/api/sessions/{sid}/trials").json()
    assert stored == [reported]
    assert reported["outcome"] == "skipped"
