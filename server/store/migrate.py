"""Alembic migrations, configured in code (no alembic.ini): upgrade a database to head.

Alembic is imported on first use, with its chatty INFO loggers (plugin set-up, "Context impl
SQLiteImpl") turned down first: this module's own log line says what was migrated.
:func:`upgrade_url` takes a URL and gives the revisions before and after (``comptine db
upgrade``); the others take an engine.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from sqlalchemy import Engine
from sqlalchemy.exc import SQLAlchemyError

from server.store.engine import make_engine

if TYPE_CHECKING:
    from alembic.config import Config

logger = logging.getLogger(__name__)

MIGRATIONS_DIR = Path(__file__).resolve().parent / "migrations"
_NOISY_LOGGERS = ("alembic.runtime.plugins", "alembic.runtime.migration")


def _quiet_alembic() -> None:
    for name in _NOISY_LOGGERS:
        noisy = logging.getLogger(name)
        if noisy.level == logging.NOTSET:  # leave a level someone chose alone
            noisy.setLevel(logging.WARNING)


def _scripts_config() -> Config:
    _quiet_alembic()
    from alembic.config import Config

    config = Config()
    config.set_main_option("script_location", str(MIGRATIONS_DIR))
    return config


def alembic_config(engine: Engine) -> Config:
    """An Alembic config for ``engine``: the package's scripts, migrating over its connection.

    Args:
        engine: the database to migrate (its connect hooks, e.g. SQLite's pragmas, apply).

    Returns:
        A config usable with ``alembic.command`` (``upgrade``, ``downgrade``, ``revision``).
    """
    config = _scripts_config()
    url = engine.url.render_as_string(hide_password=False)
    config.set_main_option("sqlalchemy.url", url.replace("%", "%%"))  # configparser syntax
    config.attributes["engine"] = engine
    return config


def current_revision(engine: Engine) -> str | None:
    """The database's revision, or None for an empty database."""
    _quiet_alembic()
    from alembic.runtime.migration import MigrationContext

    with engine.connect() as connection:
        return MigrationContext.configure(connection).get_current_revision()


def head_revision() -> str | None:
    """The newest migration's revision."""
    from alembic.script import ScriptDirectory

    return ScriptDirectory.from_config(_scripts_config()).get_current_head()


def upgrade(engine: Engine) -> tuple[str | None, str | None]:
    """Apply every pending migration (none when already at head). Blocking.

    Args:
        engine: the database.

    Returns:
        The revisions before and after.
    """
    before, head = current_revision(engine), head_revision()
    if before == head:
        logger.debug("database at revision %s: nothing to migrate", head)
        return before, head
    logger.info("migrating the database from %s to %s", before or "empty", head)
    from alembic import command

    command.upgrade(alembic_config(engine), "head")
    return before, current_revision(engine)


class MigrationFailed(Exception):
    """The database could not be migrated (the message is the database's error)."""


@dataclass(frozen=True)
class Upgraded:
    """A database brought to the newest revision.

    Attributes:
        where: its URL, the password hidden.
        before: its revision before (None: it was empty).
        after: its revision now.
    """

    where: str
    before: str | None
    after: str | None


def upgrade_url(url: str) -> Upgraded:
    """Connect to ``url``, apply every pending migration, and close. Blocking.

    Raises:
        MigrationFailed: the database could not be reached or migrated.
    """
    engine = make_engine(url)
    try:
        before, after = upgrade(engine)
    except SQLAlchemyError as exc:
        raise MigrationFailed(str(exc)) from exc
    finally:
        engine.dispose()
    return Upgraded(engine.url.render_as_string(hide_password=True), before, after)
