"""A store of its own per test, in tmp_path, migrated like the server's."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest

from server.store import Store, open_store


@pytest.fixture
def store(tmp_path: Path) -> Iterator[Store]:
    """An open, migrated SQLite store."""
    opened = open_store(f"sqlite:///{tmp_path / 'comptine.db'}")
    try:
        yield opened
    finally:
        opened.close()
