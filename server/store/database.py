"""Open the store: engine, migrations to head, the trial store and the session log."""

from __future__ import annotations

import logging
from dataclasses import dataclass

from sqlalchemy import Engine
from sqlalchemy.orm import Session, sessionmaker

from server.store.engine import make_engine, make_session_factory
from server.store.migrate import upgrade
from server.store.sessions import SqlSessionLog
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
    """

    engine: Engine
    sessions: sessionmaker[Session]
    trials: SqlTrialStore
    session_log: SqlSessionLog
    interrupted: list[str]

    def close(self) -> None:
        """Close every pooled connection."""
        self.engine.dispose()


def open_store(url: str, *, migrate: bool = True) -> Store:
    """Connect, apply pending migrations, and mark crashed sessions interrupted. Blocking.

    Args:
        url: any SQLAlchemy URL.
        migrate: apply pending migrations first (the server does; tests may not).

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
        log = SqlSessionLog(factory)
        interrupted = log.interrupt_unfinished()
    except BaseException:
        engine.dispose()
        raise
    return Store(engine, factory, SqlTrialStore(factory), log, interrupted)
