"""Store fixtures: a database URL per backend, a real SQLite file always, PostgreSQL when
COMPTINE_TEST_DATABASE_URL names one (each case then starts from an empty database)."""

from __future__ import annotations

import os
from collections.abc import Iterator
from pathlib import Path

import pytest
from sqlalchemy import text

from server.store.engine import make_engine
from server.store.models import Base

PG_ENV = "COMPTINE_TEST_DATABASE_URL"


def _empty(url: str) -> None:
    """Drop our tables and Alembic's from a shared test database."""
    engine = make_engine(url)
    try:
        with engine.begin() as connection:
            Base.metadata.drop_all(connection)
            connection.execute(text("DROP TABLE IF EXISTS alembic_version"))
    finally:
        engine.dispose()


@pytest.fixture(params=["sqlite", "postgresql"])
def db_url(request: pytest.FixtureRequest, tmp_path: Path) -> Iterator[str]:
    """An empty database: a SQLite file in tmp_path, or the PostgreSQL one given by env."""
    if request.param == "sqlite":
        yield f"sqlite:///{tmp_path / 'comptine.db'}"
        return
    url = os.environ.get(PG_ENV)
    if not url:
        pytest.skip(f"no PostgreSQL: set {PG_ENV} to a SQLAlchemy URL to run this case")
    _empty(url)
    yield url
    _empty(url)
