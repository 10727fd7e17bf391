"""Two servers on one database (two robots, one PostgreSQL): a start-up marks interrupted
only the sessions of servers that are dead, never those another live server is playing."""

from __future__ import annotations

import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager

import pytest
from sqlalchemy import select

from server.game.manager import OpenConflict
from server.game.session.settings import SessionSettings
from server.library.loading import load_library
from server.library.rhymes import Rhyme
from server.paths import RHYMES_DIR
from server.store import Store, open_store
from server.store.instances import sweep
from server.store.models import ServerInstance, SessionRow
from tests.snapshots import snapshot

# Short, so the tests wait seconds rather than half a minute; 25 beats to the timeout, so a
# test machine running every core flat out does not make a live server look dead.
BEAT_S = 0.1
DEAD_AFTER_S = 2.5


@pytest.fixture(scope="module")
def rhyme() -> Rhyme:
    """The study's rhyme."""
    return load_library(RHYMES_DIR).rhyme("mains-en-lair")


@contextmanager
def server(url: str, name: str, *, beating: bool = True) -> Iterator[Store]:
    """The store a server named ``name`` opens at start-up, its heartbeat running."""
    store = open_store(url, server_name=name, heartbeat_s=BEAT_S, dead_after_s=DEAD_AFTER_S)
    if beating:
        store.start_heartbeat()
    try:
        yield store
    finally:
        store.close()


def play(store: Store, rhyme: Rhyme, session_id: str, status: str = "running") -> None:
    """A session of this server, playing (or ``status``)."""
    settings = SessionSettings(child_name="Léo", rhyme_id=rhyme.id)
    store.session_log.opened(session_id, settings, rhyme, "fr")
    store.session_log.changed(session_id, snapshot(status=status, line_index=1))


def status(store: Store, session_id: str) -> str:
    return store.session_log.status(session_id)


def wait_until(condition: Callable[[], bool], within: float = 10.0) -> None:
    end = time.monotonic() + within
    while not condition():
        if time.monotonic() > end:
            raise AssertionError("timed out")
        time.sleep(0.05)


def test_a_second_server_starting_leaves_the_first_ones_sessions_playing(
    db_url: str, rhyme: Rhyme
) -> None:
    with server(db_url, "robot-a") as a:
        play(a, rhyme, "a-live")
        play(a, rhyme, "a-paused", "paused")
        with server(db_url, "robot-b") as b:
            assert b.interrupted == []
            play(b, rhyme, "b-live")
            # Well past the timeout: both beat, so neither's periodic sweep touches the other.
            time.sleep(2 * DEAD_AFTER_S)
            assert status(b, "a-live") == "running" and status(b, "a-paused") == "paused"
            assert status(a, "b-live") == "running"
            # A clean stop of one robot interrupts only its own sessions.
            assert b.session_log.stop_following() == ["b-live"]
        assert status(a, "b-live") == "interrupted"
        assert status(a, "a-live") == "running" and status(a, "a-paused") == "paused"


def test_a_server_whose_heartbeat_stopped_has_its_sessions_swept(db_url: str, rhyme: Rhyme) -> None:
    with server(db_url, "robot-a", beating=False) as dead, server(db_url, "robot-b") as b:
        play(dead, rhyme, "a-live")
        play(b, rhyme, "b-live")
        # robot-a's process froze or its network went: no heartbeat since its start-up.
        # robot-b's running server notices on its own, without a restart.
        wait_until(lambda: status(b, "a-live") == "interrupted")
        assert status(b, "b-live") == "running"
        point = b.session_log.resume_point("a-live")
        assert point.status == "interrupted" and point.next_line == 1
        with b.sessions() as db:  # the dead server's row is gone, the live one's is there
            assert list(db.scalars(select(ServerInstance.name))) == ["robot-b"]


def test_a_later_start_of_any_server_sweeps_a_dead_servers_sessions(
    db_url: str, rhyme: Rhyme
) -> None:
    with server(db_url, "robot-a", beating=False) as a:
        play(a, rhyme, "a-live")
        with server(db_url, "robot-b", beating=False) as early:
            assert early.interrupted == []  # robot-a may still be alive
        time.sleep(DEAD_AFTER_S + 0.2)
        with server(db_url, "robot-c", beating=False) as late:
            assert late.interrupted == ["a-live"]
            assert status(late, "a-live") == "interrupted"


def test_a_restarted_server_finds_its_old_sessions_interrupted_at_once(
    db_url: str, rhyme: Rhyme
) -> None:
    with server(db_url, "robot-b") as other:
        play(other, rhyme, "b-live")
        crashed = open_store(db_url, server_name="robot-a")
        play(crashed, rhyme, "a-live")
        crashed.engine.dispose()  # as a SIGKILL: its row stays, its heartbeat fresh
        with server(db_url, "robot-a") as restarted:
            assert restarted.interrupted == ["a-live"]
            assert status(restarted, "b-live") == "running"
        crashed.heartbeat.stop(forget_me=False)


def test_rows_of_no_server_are_swept_and_ready_ones_are_left(db_url: str, rhyme: Rhyme) -> None:
    with server(db_url, "robot-a", beating=False) as a:
        play(a, rhyme, "old")
        play(a, rhyme, "unstarted", "ready")
        with a.sessions.begin() as db:  # written before servers had an id
            db.get_one(SessionRow, "old").server_id = None
            db.get_one(SessionRow, "unstarted").server_id = None
        assert sweep(a.sessions, a.server) == ["old"]
        assert status(a, "unstarted") == "ready"


def test_two_servers_cannot_both_write_a_resume_of_one_session(db_url: str, rhyme: Rhyme) -> None:
    """Both passed their checks (each saw the session interrupted): the row is reopened only
    while it is interrupted, so only the first server gets it."""
    with server(db_url, "robot-a") as a, server(db_url, "robot-b") as b:
        play(a, rhyme, "old", status="paused")
        with a.sessions.begin() as db:  # as a sweep leaves it (test_two_servers.py plays it)
            db.get_one(SessionRow, "old").status = "interrupted"
        settings = SessionSettings(child_name="Léo", rhyme_id=rhyme.id)
        a.session_log.opened("old", settings, rhyme, "fr", start_line=1, resumed_from="old")
        with pytest.raises(OpenConflict, match="already resumed"):
            b.session_log.opened("old", settings, rhyme, "fr", start_line=1, resumed_from="old")
        with b.sessions() as db:
            row = db.get_one(SessionRow, "old")
            assert row.status == "ready" and row.server_id == a.server.id
