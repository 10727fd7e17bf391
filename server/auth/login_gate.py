"""Password checks, bounded: one at a time per address, in line per account, two at once.

An argon2 check costs tens of milliseconds of a core and a slice of memory on purpose. Left
unbounded, 200 wrong logins from 40 addresses were all checked at once, and 32 sent together
from one address were checked before any of their failures was counted, slipping past the
lockout. Here an address has one login being checked at a time (a second one meanwhile is
refused: 429), logins for one account wait their turn, and at most
:data:`CONCURRENT_CHECKS` passwords are checked at once on the whole server, on threads of
their own.

Their own threads because of memory: argon2 takes its 19 MiB from the C allocator of the
thread that hashes, and glibc keeps a freed block of that size in the thread's arena. Run
on the request threads (up to 40), a flood of wrong logins left a block in every arena:
+150 MB. Two threads keep two blocks.
"""

from __future__ import annotations

import threading
from collections.abc import Callable, Iterator
from concurrent.futures import ThreadPoolExecutor
from contextlib import contextmanager
from typing import TypeVar

T = TypeVar("T")

CONCURRENT_CHECKS = 2
# How long a login waits for its account's turn before it is refused (429).
ACCOUNT_WAIT_S = 5.0


class LoginGate:
    """Admits one password check at a time per address and per account."""

    def __init__(self, concurrent: int = CONCURRENT_CHECKS) -> None:
        """Args:
        concurrent: password checks at once on the whole server.
        """
        self._checks = ThreadPoolExecutor(concurrent, thread_name_prefix="password-check")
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
                yield True
            finally:
                turn.release()
        finally:
            with self._lock:
                self._addresses.discard(address)
                if not turn.locked():
                    self._accounts.pop(account, None)

    def check(self, work: Callable[..., T], *args: object) -> T:
        """Run a password check (``work(*args)``) on the gate's threads, in turn with the
        others, and wait for its answer."""
        return self._checks.submit(work, *args).result()

    def close(self) -> None:
        """Let the gate's threads end (server shutdown)."""
        self._checks.shutdown(wait=False, cancel_futures=True)
