"""Open the store: engine, migrations to head, this server's row, the trial store and the
session log."""

from __future__ import annotations

import logging
from dataclasses import dataclass

from sqlalchemy import Engine
from sqlalchemy.orm import Session, sessionmaker

from server.store.engine import make_engine, make_session_factory
from server.store.instances import DEAD_AFTER_S, HEARTBEAT_S, Heartbeat, ServerIdentity, register
from server.store.migrate import upgrade
from server.store.session_log import SqlSessionLog
from server.store.trials import SqlTrialStore

logger = logging.getLogger(__name__)


@dataclass
class Store:
    """An open database and what the game writes to it.

    Attributes:
        engine: the engine (dispose it with :meth:`close`).
        sessions: the session factory.
        trials: trial records.
        session_log: session rows.
        interrupted: the sessions found unfinished when it opened (a crash stopped them).
        server: this server process, as its session rows name it.
        heartbeat: refreshes the server's row (started by :meth:`start_heartbeat`).
    """

    engine: Engine
    sessions: sessionmaker[Session]
    trials: SqlTrialStore
    session_log: SqlSessionLog
    interrupted: list[str]
    server: ServerIdentity
    heartbeat: Heartbeat

    def start_heartbeat(self) -> None:
        """Tell other servers on this database, every few seconds, that this one is alive
        (and sweep the sessions of those that died). Its own thread."""
        self.heartbeat.start()

    def close(self) -> None:
        """Stop the heartbeat, remove this server's row, close every pooled connection."""
        self.heartbeat.stop()
        self.engine.dispose()


def open_store(
    url: str,
    *,
    migrate: bool = True,
    server_name: str | None = None,
    heartbeat_s: float = HEARTBEAT_S,
    dead_after_s: float = DEAD_AFTER_S,
) -> Store:
    """Connect, apply pending migrations, register this server, and mark interrupted the
    sessions that dead servers (a crash) left running or paused. Blocking.

    Args:
        url: any SQLAlchemy URL.
        migrate: apply pending migrations first (the server does; tests may not).
        server_name: this server's stable name (the host's name by default): unique among
            the servers running at once on this database.
        heartbeat_s: between two heartbeats, once started.
        dead_after_s: a server silent for longer than this is dead (its sessions swept).

    Returns:
        The open store.

    Raises:
        sqlalchemy.exc.SQLAlchemyError: the database cannot be reached or migrated.
    """
    engine = make_engine(url)
    try:
        if migrate:
            upgrade(engine)
        factory = make_session_factory(engine)
        server = ServerIdentity.new(server_name)
        # Registered before the sweep and any session: a sweep that sees one of our sessions
        # sees us alive.
        register(factory, server)
        log = SqlSessionLog(factory, server)
        interrupted = log.interrupt_unfinished(dead_after_s=dead_after_s)
    except BaseException:
        engine.dispose()
        raise
    heartbeat = Heartbeat(factory, server, interval_s=heartbeat_s, dead_after_s=dead_after_s)
    return Store(engine, factory, SqlTrialStore(factory), log, interrupted, server, heartbeat)
