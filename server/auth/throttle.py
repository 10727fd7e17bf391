"""Login throttling: repeated failures lock a username, and an address, for a while.

:class:`LoginThrottle` counts in memory (a server without a database);
:class:`StoredLoginThrottle` in the database, so that a restart, or another server on the
same database (one per robot), keeps a lockout.
"""

from __future__ import annotations

import logging
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from datetime import datetime, timedelta
from typing import Protocol

from server.store import throttle as rows
from server.store.engine import Conflict, SessionFactory, StoreError
from server.store.models import LoginFailures, utcnow

logger = logging.getLogger(__name__)


MAX_LOCKOUT_S = 3600.0


class Throttle(Protocol):
    """What the login form asks of a throttle."""

    def retry_after(self, *keys: str) -> float:
        """Seconds until every key may try again (0 when none is locked)."""

    def failed(self, *keys: str) -> None:
        """Count a failure against each key, locking those over the limit."""

    def succeeded(self, *keys: str) -> None:
        """Forget the keys' failures."""


class _Limits:
    """What both throttles count against, and how long a lockout lasts."""

    def __init__(self, max_failures: int, window_s: float, lockout_s: float) -> None:
        """Args:
        max_failures: failures allowed in the window before a lockout.
        window_s: the window's length.
        lockout_s: the first lockout's length (each further one doubles, up to an hour).
        """
        self._max = max_failures
        self._window_s = window_s
        self._lockout = lockout_s

    def _lock_for(self, key: str, lockouts: int) -> float:
        """The seconds ``key`` is now locked for, after ``lockouts`` earlier lockouts (logged)."""
        wait = min(self._lockout * 2**lockouts, MAX_LOCKOUT_S)
        logger.warning("login locked for %.0f s after repeated failures: %s", wait, key)
        return wait


@dataclass
class _Record:
    failures: list[float] = field(default_factory=list)
    locked_until: float = 0.0
    lockouts: int = 0


class LoginThrottle(_Limits):
    """Counts failed logins per key (a username, an address) in a sliding window.

    After ``max_failures`` failures within ``window_s`` the key is locked for ``lockout_s``,
    doubling with each further lockout (capped at an hour). A success clears the key. The
    counts live in memory: a restart forgets them, which only helps someone who can restart
    the server anyway.
    """

    def __init__(
        self,
        *,
        max_failures: int = 5,
        window_s: float = 900.0,
        lockout_s: float = 60.0,
        clock: Callable[[], float] = time.monotonic,
    ) -> None:
        """Args:
        max_failures, window_s, lockout_s: the limits (see :class:`_Limits`).
        clock: a monotonic time source (tests pass their own).
        """
        super().__init__(max_failures, window_s, lockout_s)
        self._clock = clock
        self._lock = threading.Lock()
        self._records: dict[str, _Record] = {}

    def retry_after(self, *keys: str) -> float:
        """Seconds until every key may try again (0 when none is locked)."""
        now = self._clock()
        with self._lock:
            waits = [self._records[k].locked_until - now for k in keys if k in self._records]
        return max([0.0, *waits])

    def failed(self, *keys: str) -> None:
        """Count a failure against each key, locking those over the limit."""
        now = self._clock()
        with self._lock:
            for key in keys:
                record = self._records.setdefault(key, _Record())
                record.failures = [t for t in record.failures if now - t < self._window_s]
                record.failures.append(now)
                if len(record.failures) >= self._max:
                    record.locked_until = now + self._lock_for(key, record.lockouts)
                    record.lockouts += 1
                    record.failures.clear()

    def succeeded(self, *keys: str) -> None:
        """Forget the keys' failures."""
        with self._lock:
            for key in keys:
                self._records.pop(key, None)


class StoredLoginThrottle(_Limits):
    """:class:`LoginThrottle`'s limits, counted in the ``login_failures`` table: the window
    starts at the first failure counted (one row per key, not one per failure), and times are
    wall-clock UTC (the servers sharing the table have no common monotonic clock).

    A database error never locks anyone out nor lets the form fail: it is logged, and that
    attempt is not counted.
    """

    def __init__(
        self,
        sessions: SessionFactory,
        *,
        max_failures: int = 5,
        window_s: float = 900.0,
        lockout_s: float = 60.0,
        clock: Callable[[], datetime] = utcnow,
    ) -> None:
        """Args:
        sessions: the database.
        max_failures, window_s, lockout_s: the limits (see :class:`_Limits`).
        clock: the current UTC time (tests pass their own).
        """
        super().__init__(max_failures, window_s, lockout_s)
        self._sessions = sessions
        self._window = timedelta(seconds=window_s)
        self._clock = clock

    def retry_after(self, *keys: str) -> float:
        """Seconds until every key may try again (0 when none is locked)."""
        now = self._clock()
        try:
            waits = [(u - now).total_seconds() for u in rows.locked_until(self._sessions, keys)]
        except StoreError:
            logger.exception("login throttle: could not read the failures")
            return 0.0
        return max([0.0, *waits])

    def failed(self, *keys: str) -> None:
        """Count a failure against each key, locking those over the limit."""
        for key in keys:
            for attempt in range(2):  # a second server may insert the same new key first
                try:
                    self._count(key)
                    break
                except Conflict:
                    if attempt:
                        logger.exception("login throttle: failure of %s not counted", key)
                except StoreError:
                    logger.exception("login throttle: failure of %s not counted", key)
                    break

    def _count(self, key: str) -> None:
        now = self._clock()

        def count(row: LoginFailures) -> None:
            if now - row.window_start >= self._window:
                row.window_start, row.failures = now, 0
            row.failures += 1
            if row.failures >= self._max:
                row.locked_until = now + timedelta(seconds=self._lock_for(key, row.lockouts))
                row.lockouts += 1
                row.window_start, row.failures = now, 0

        rows.count_failure(self._sessions, key, now, count)

    def succeeded(self, *keys: str) -> None:
        """Forget the keys' failures."""
        try:
            rows.clear_failures(self._sessions, keys)
        except StoreError:
            logger.exception("login throttle: could not clear the failures")
