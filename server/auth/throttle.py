"""Login throttling: repeated failures lock a username, and an address, for a while."""

from __future__ import annotations

import logging
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field

logger = logging.getLogger(__name__)


@dataclass
class _Record:
    failures: list[float] = field(default_factory=list)
    locked_until: float = 0.0
    lockouts: int = 0


class LoginThrottle:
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
        max_failures: failures allowed in the window before a lockout.
        window_s: the window's length.
        lockout_s: the first lockout's length.
        clock: a monotonic time source (tests pass their own).
        """
        self._max = max_failures
        self._window = window_s
        self._lockout = lockout_s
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
                record.failures = [t for t in record.failures if now - t < self._window]
                record.failures.append(now)
                if len(record.failures) >= self._max:
                    wait = min(self._lockout * 2**record.lockouts, 3600.0)
                    record.locked_until = now + wait
                    record.lockouts += 1
                    record.failures.clear()
                    logger.warning("login locked for %.0f s after repeated failures: %s", wait, key)

    def succeeded(self, *keys: str) -> None:
        """Forget the keys' failures."""
        with self._lock:
            for key in keys:
                self._records.pop(key, None)
