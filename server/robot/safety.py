"""The emergency stop's own parts: a latch kept on disk, and a watchdog on the event loop.

The latch is the one truth about the stop (the worker, the game and the pages read it here).
It is set in memory at once, under the worker's lock, by whoever stops; the file is written
afterwards on the stop's own thread, so a stop never waits for a disk. At start-up the file
is read before the robot is connected: a server restarted after a stop comes back stopped,
and only a therapist's release clears it (the file goes with the release).

A file that cannot be read, or says anything but "released", counts as latched: when in
doubt, the robot stays still.

The watchdog is a thread that expects a heartbeat from the event loop. When the loop has not
answered for ``limit_s`` (it is frozen or flooded) while the robot may be moving (``armed``),
the watchdog calls ``on_silent`` from its own thread, which latches the stop and halts the
robot; once the loop answers again, ``on_back`` runs on the loop with how long it was silent,
to tell the therapist. A robot that has done nothing for a while is not stopped for a loop
that is merely slow (a busy laptop at start-up): there is nothing to stop.
"""

from __future__ import annotations

import asyncio
import json
import logging
import os
import threading
import time
from collections.abc import Callable
from datetime import UTC, datetime
from pathlib import Path

logger = logging.getLogger(__name__)

LATCH_FILE = "robot-stop.json"
# Why the stop latched, when the caller does not say.
PRESSED = "the emergency stop was pressed"
# What a latch read back from disk says when its file gives no reason.
UNKNOWN_REASON = "the emergency stop was latched before the server restarted"


def stop_message(reason: str) -> str:
    """The therapist's sentence for a latched stop, with its reason unless it was pressed."""
    why = "" if reason in ("", PRESSED) else f" ({reason})"
    return f"Emergency stop{why}: the robot is stopped and stays stopped until you release it."


class StopLatch:
    """The emergency stop's latch, kept on disk when given a path.

    Not thread-safe by itself: the robot worker reads and sets it under its own lock.
    """

    def __init__(self, path: Path | None = None) -> None:
        """Args:
        path: where the latch is kept across restarts (None: in memory only).
        """
        self.path = path
        self.latched = False
        self.reason = ""
        self.since: datetime | None = None
        if path is not None:
            self._load(path)

    def set(self, reason: str) -> bool:
        """Latch, in memory only (:meth:`save` writes it); True when it was not latched."""
        newly = not self.latched
        if newly:
            self.latched = True
            self.reason = reason
            self.since = datetime.now(UTC)
        return newly

    def clear(self) -> None:
        """Release: in memory and on disk (a file that cannot be removed is logged)."""
        self.latched = False
        self.reason = ""
        self.since = None
        if self.path is None:
            return
        try:
            self.path.unlink(missing_ok=True)
        except OSError as exc:
            # Safe side: the next start-up comes back latched and the therapist releases again.
            logger.error("emergency stop released, but %s stays: %s", self.path, exc)

    def save(self) -> None:
        """Write the latch to disk if it is set (atomically: a crash leaves old or new)."""
        path = self.path
        if path is None or not self.latched:
            return
        since = self.since.isoformat() if self.since is not None else None
        data = json.dumps({"latched": True, "reason": self.reason, "since": since})
        tmp = path.with_suffix(".tmp")
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            with open(tmp, "w", encoding="utf-8") as handle:
                handle.write(data)
                handle.flush()
                os.fsync(handle.fileno())
            os.replace(tmp, path)
        except OSError as exc:
            logger.error("emergency stop latched but not kept on disk (%s): %s", path, exc)

    def _load(self, path: Path) -> None:
        try:
            text = path.read_text(encoding="utf-8")
        except FileNotFoundError:
            return
        except OSError as exc:
            self._restore(f"{UNKNOWN_REASON} ({path} unreadable: {exc})", None)
            return
        try:
            data = json.loads(text)
            if not isinstance(data, dict):
                raise ValueError("not an object")
        except ValueError as exc:
            self._restore(f"{UNKNOWN_REASON} ({path} damaged: {exc})", None)
            return
        if data.get("latched") is False:
            return
        reason = data.get("reason")
        since = data.get("since")
        try:
            when = datetime.fromisoformat(since) if isinstance(since, str) else None
        except ValueError:
            when = None
        self._restore(reason if isinstance(reason, str) and reason else UNKNOWN_REASON, when)

    def _restore(self, reason: str, since: datetime | None) -> None:
        self.latched = True
        self.reason = reason
        self.since = since
        logger.warning("emergency stop still latched from before: %s", reason)


class LoopWatchdog:
    """Calls ``on_silent`` from its own thread when the event loop stops answering."""

    def __init__(
        self,
        loop: asyncio.AbstractEventLoop,
        on_silent: Callable[[float], object],
        *,
        limit_s: float = 0.5,
        on_back: Callable[[float], None] | None = None,
        armed: Callable[[], bool] | None = None,
    ) -> None:
        """Args:
        loop: the loop to watch (running, or about to run).
        on_silent: called on the watchdog's thread, once per silence, with how long the loop
            has been silent; it must not need the loop.
        limit_s: how long the loop may stay silent.
        on_back: called on the loop, once it answers after a silence, with how long it was.
        armed: whether a silence now needs the stop (default: always); called on the
            watchdog's thread, it must not need the loop.
        """
        if limit_s <= 0:
            raise ValueError(f"the watchdog's limit must be positive, not {limit_s}")
        self.limit_s = limit_s
        self._loop = loop
        self._on_silent = on_silent
        self._on_back = on_back
        self._armed = armed
        # The loop beats several times within the limit (one late beat is not a silence),
        # and the thread looks twice as often, so a freeze is caught at most a tenth late.
        self._period_s = limit_s / 5
        self._check_s = limit_s / 10
        # The beat (on the loop) and the watch (on the thread) share these two.
        self._lock = threading.Lock()
        self._last_beat = time.monotonic()
        self._silent_since: float | None = None
        self._closed = threading.Event()
        self._thread: threading.Thread | None = None
        self._timer: asyncio.TimerHandle | None = None

    def start(self) -> None:
        """Start beating (on the loop) and watching (on a thread); call it on the loop."""
        if self._thread is not None:
            return
        self._last_beat = time.monotonic()
        self._beat()
        self._thread = threading.Thread(target=self._watch, name="loop-watchdog", daemon=True)
        self._thread.start()

    def stop(self) -> None:
        """Stop watching (server shutdown: the loop is about to stop beating)."""
        self._closed.set()
        if self._timer is not None:
            self._timer.cancel()
        if self._thread is not None:
            self._thread.join(1.0)
            self._thread = None

    def _beat(self) -> None:
        now = time.monotonic()
        with self._lock:
            silent_since, self._silent_since = self._silent_since, None
            self._last_beat = now
        if silent_since is not None:
            silence = now - silent_since
            logger.error("the event loop answers again after %.1f s", silence)
            if self._on_back is not None:
                self._on_back(silence)
        if not self._closed.is_set():
            self._timer = self._loop.call_later(self._period_s, self._beat)

    def _watch(self) -> None:
        while not self._closed.wait(self._check_s):
            with self._lock:
                last = self._last_beat
                silence = time.monotonic() - last
                if silence < self.limit_s or self._silent_since is not None:
                    continue
                if self._armed is not None and not self._armed():
                    continue  # nothing to stop; looked at again next time
                self._silent_since = last
            if self._loop.is_closed():
                return
            logger.error("the event loop has not answered for %.2f s: stopping the robot", silence)
            try:
                self._on_silent(silence)
            except Exception:
                logger.exception("the watchdog's stop failed")
