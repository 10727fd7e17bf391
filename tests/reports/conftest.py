"""A store of its own per test, migrated like the server's, on each database under test."""

from __future__ import annotations

from collections.abc import Iterator

import pytest

from server.store import Store, open_store


@pytest.fixture
def store(db_url: str) -> Iterator[Store]:
    """An open, migrated store: a SQLite file, and PostgreSQL when the tests are given one."""
    opened = open_store(db_url)
    try:
        yield opened
    finally:
        opened.close()
