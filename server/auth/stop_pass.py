"""Who may press the emergency stop, decided in memory: never a database read, never refused
to a page or script that was logged in.

A stop only makes things safer, so the stop's door is wider than the others, and it opens
without the database (locked, slow or failing) and without a live login:

- every login cookie and API token this server has seen valid, or found in the database at
  start-up, is remembered (by its SHA-256 digest, as the database keeps them);
- a login also gives the browser a *stop pass*: a cookie signed with this server's key (kept
  in its data folder), read only by the stop's routes and good for :data:`PASS_DAYS`, so a
  dashboard whose login has ended, even across a restart, still stops the robot.

Nothing else opens this door: a stranger with no credential still gets a 401.
"""

from __future__ import annotations

import hashlib
import hmac
import logging
import os
import secrets
import threading
import time
from collections.abc import Iterable
from pathlib import Path

from server.auth.passwords import digest

logger = logging.getLogger(__name__)

STOP_COOKIE = "comptine_stop"
KEY_FILE = "stop-key"
PASS_DAYS = 30
# The stop pass rides with API requests only (both stop routes are under it); only the
# stop's door reads it.
STOP_COOKIE_PATH = "/api"


class StopPasses:
    """The credentials that may stop the robot; thread-safe, all in memory."""

    def __init__(self, key: bytes) -> None:
        """Args:
        key: this server's signing key for stop passes (see :func:`load_key`).
        """
        self._key = key
        self._lock = threading.Lock()
        self._known: set[str] = set()

    def remember(self, secret: str) -> None:
        """A credential seen valid: it may stop the robot from now on."""
        self.remember_digests([digest(secret)])

    def remember_digests(self, digests: Iterable[str]) -> None:
        """Credentials by their stored digests (the database's, read at start-up)."""
        with self._lock:
            self._known.update(digests)

    def knows(self, secret: str) -> bool:
        """Whether ``secret`` (a login cookie or an API token) was seen valid."""
        found = digest(secret)
        with self._lock:
            return found in self._known

    def issue(self, therapist_id: int, now: float | None = None) -> str:
        """A signed stop pass for ``therapist_id``, good for :data:`PASS_DAYS` days."""
        until = int((time.time() if now is None else now) + PASS_DAYS * 86400)
        body = f"{therapist_id}.{until}"
        return f"{body}.{self._sign(body)}"

    def valid_pass(self, value: str, now: float | None = None) -> bool:
        """Whether ``value`` is a stop pass this server signed that has not run out."""
        body, _, signature = value.rpartition(".")
        _, _, until = body.partition(".")
        if not body or not until.isdigit():
            return False
        if not hmac.compare_digest(signature, self._sign(body)):
            return False
        return int(until) >= (time.time() if now is None else now)

    def _sign(self, body: str) -> str:
        return hmac.new(self._key, f"stop:{body}".encode(), hashlib.sha256).hexdigest()


def load_key(path: Path) -> bytes:
    """This server's signing key, made (readable by its owner only) on first use.

    A key that cannot be kept is still made, for this run: passes then end with it.
    """
    try:
        key = path.read_bytes()
        if len(key) >= 32:
            return key
    except FileNotFoundError:
        pass
    except OSError as exc:
        logger.error("cannot read %s: stop passes last until the server stops (%s)", path, exc)
        return secrets.token_bytes(32)
    key = secrets.token_bytes(32)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)
        with os.fdopen(fd, "wb") as handle:
            handle.write(key)
    except OSError as exc:
        logger.error("cannot keep %s: stop passes last until the server stops (%s)", path, exc)
    return key
