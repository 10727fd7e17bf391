"""The ``login_failures`` table: failed logins per key (a username, an address), shared by
the servers on one database.

Takes the store's session factory and the keys; the lockout rules are the caller's
(server/auth/throttle.py), applied to the row inside the transaction that reads it. Every
function is blocking: call it from a plain ``def`` route or a thread.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from datetime import datetime

from sqlalchemy import select

from server.store.engine import SessionFactory
from server.store.models import LoginFailures


def locked_until(sessions: SessionFactory, keys: Sequence[str]) -> list[datetime]:
    """Until when each of ``keys`` that is locked is locked (keys never locked left out).

    Raises:
        StoreError: the database could not be read.
    """
    with sessions() as db:
        rows = db.scalars(select(LoginFailures).where(LoginFailures.key.in_(keys)))
        return [r.locked_until for r in rows if r.locked_until]


def count_failure(
    sessions: SessionFactory,
    key: str,
    now: datetime,
    count: Callable[[LoginFailures], None],
) -> None:
    """Count one failure of ``key`` at ``now``: its row (locked against the other servers,
    made with no failures when new) is handed to ``count``, which changes it, in one
    transaction.

    Raises:
        Conflict: another server inserted the same new key first (try again).
        StoreError: any other database error.
    """
    with sessions.begin() as db:
        row = db.scalar(select(LoginFailures).where(LoginFailures.key == key).with_for_update())
        if row is None:
            row = LoginFailures(key=key, window_start=now, failures=0, lockouts=0)
            db.add(row)
        count(row)


def clear_failures(sessions: SessionFactory, keys: Sequence[str]) -> None:
    """Forget the keys' failures.

    Raises:
        StoreError: the database refused.
    """
    with sessions.begin() as db:
        for row in db.scalars(select(LoginFailures).where(LoginFailures.key.in_(keys))):
            db.delete(row)
