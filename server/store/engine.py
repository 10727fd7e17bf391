"""Engine and session factory: SQLite in WAL mode with foreign keys on, or any SQLAlchemy URL.

Also the names the layers above the store type their arguments and catch errors with, so
that they import no SQLAlchemy themselves: :data:`SessionFactory`, :data:`DbSession`,
:data:`StoreError`, :data:`Conflict`; and the steps every repository takes,
:func:`add_row`, :func:`all_rows` and :func:`get_row`.
"""

from __future__ import annotations

import logging
from pathlib import Path
from typing import Any, TypeAlias, TypeVar

from sqlalchemy import Engine, Select, create_engine, event, make_url
from sqlalchemy.exc import IntegrityError, SQLAlchemyError
from sqlalchemy.orm import Session, sessionmaker

logger = logging.getLogger(__name__)

SessionFactory: TypeAlias = sessionmaker[Session]
"""The store's session factory (``Store.sessions``), as the repositories take it."""
DbSession: TypeAlias = Session
"""One open database session (a unit of work), for the queries that share one."""
StoreError: TypeAlias = SQLAlchemyError
"""Any database error (unreachable, locked, refused)."""
Conflict: TypeAlias = IntegrityError
"""A write a constraint refused (a unique key taken, a row referred to gone meanwhile)."""

Row = TypeVar("Row")


def make_engine(url: str) -> Engine:
    """An engine for ``url``; a SQLite file gets WAL journaling and enforced foreign keys.

    Args:
        url: any SQLAlchemy URL (``sqlite:///path``, ``postgresql+psycopg://...``).

    Returns:
        The engine; its folder is created for a SQLite file.
    """
    parsed = make_url(url)
    connect_args: dict[str, Any] = {}
    is_sqlite = parsed.get_backend_name() == "sqlite"
    if is_sqlite:
        # Connections are pooled and handed from the event loop to REST threads.
        connect_args["check_same_thread"] = False
        if parsed.database and parsed.database != ":memory:":
            Path(parsed.database).parent.mkdir(parents=True, exist_ok=True)
    engine = create_engine(url, connect_args=connect_args, pool_pre_ping=not is_sqlite)
    if is_sqlite:
        event.listen(engine, "connect", _sqlite_pragmas)
    logger.info("database: %s", parsed.render_as_string(hide_password=True))
    return engine


def _sqlite_pragmas(dbapi_connection: Any, connection_record: Any) -> None:
    """WAL: readers never block the writer and a commit survives a killed process;
    SQLite leaves foreign keys unenforced unless asked, per connection; deleted rows are
    overwritten, not left in free pages (an erased child's name must not stay in the file)."""
    del connection_record
    cursor = dbapi_connection.cursor()
    try:
        cursor.execute("PRAGMA journal_mode=WAL")
        cursor.execute("PRAGMA foreign_keys=ON")
        cursor.execute("PRAGMA secure_delete=ON")
    finally:
        cursor.close()


def make_session_factory(engine: Engine) -> sessionmaker[Session]:
    """A session factory whose objects stay readable after commit."""
    return sessionmaker(engine, expire_on_commit=False)


def add_row(sessions: SessionFactory, row: Row) -> Row:
    """Store ``row`` in a transaction of its own; it comes back with its id and defaults set.

    Raises:
        Conflict: a constraint refused it.
    """
    with sessions.begin() as db:
        db.add(row)
        db.flush()
        return row


def all_rows(sessions: SessionFactory, query: Select[Row]) -> list[Row]:
    """Every row ``query`` selects, in a session of its own."""
    with sessions() as db:
        return list(db.scalars(query))


def get_row(db: DbSession, model: type[Row], key: Any) -> Row:
    """The row of ``model`` whose primary key is ``key``.

    Raises:
        KeyError: no such row (its argument the key).
    """
    row = db.get(model, key)
    if row is None:
        raise KeyError(key)
    return row
