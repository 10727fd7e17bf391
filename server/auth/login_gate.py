"""Password checks, bounded: one at a time per address, in line per account, two at once.

An argon2 check costs tens of milliseconds of a core and a slice of memory on purpose. Left
unbounded, 200 wrong logins from 40 addresses were all checked at once, and 32 sent together
from one address were checked before any of their failures was counted, slipping past the
lockout. Here an address has one login being checked at a time (a second one meanwhile is
refused: 429), logins for one account wait their turn, and at most
:data:`CONCURRENT_CHECKS` passwords are checked at once on the whole server.
"""

from __future__ import annotations

import threading
from collections.abc import Iterator
from contextlib import contextmanager

CONCURRENT_CHECKS = 2
# How long a login waits for its account's turn before it is refused (429).
ACCOUNT_WAIT_S = 5.0


class LoginGate:
    """Admits one password check at a time per address and per account."""

    def __init__(self, concurrent: int = CONCURRENT_CHECKS) -> None:
        """Args:
        concurrent: password checks at once on the whole server.
        """
        self._checks = threading.BoundedSemaphore(concurrent)
        self._lock = threading.Lock()
        self._addresses: set[str] = set()
        self._accounts: dict[str, threading.Lock] = {}

    @contextmanager
    def attempt(self, address: str, account: str) -> Iterator[bool]:
        """Hold this address's and account's turn while the block checks a password.

        Yields:
            False when the address already has a login being checked, or the account's turn
            did not come within :data:`ACCOUNT_WAIT_S` (refuse with a 429); else True.
        """
        with self._lock:
            if address in self._addresses:
                admitted = False
            else:
                self._addresses.add(address)
                admitted = True
            turn = self._accounts.setdefault(account, threading.Lock())
        if not admitted:
            yield False
            return
        try:
            if not turn.acquire(timeout=ACCOUNT_WAIT_S):
                yield False
                return
            try:
                with self._checks:
                    yield True
            finally:
                turn.release()
        finally:
            with self._lock:
                self._addresses.discard(address)
                if not turn.locked():
                    self._accounts.pop(account, None)
