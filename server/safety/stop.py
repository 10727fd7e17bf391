"""The emergency stop's own parts: a latch kept on disk, and a watchdog on the event loop.

The latch is the one truth about the stop (the worker, the game and the pages read it here).
It is set in memory at once, under the worker's lock, by whoever stops, so nothing queued
afterwards reaches the robot; then, on the stop's own thread, it is written to disk (flushed
to the device) before the robot is told: a server killed while the robot is slow to answer
still comes back stopped. At start-up the file is read before the robot is connected, and
only a therapist's release of that very stop clears it (the file then says released, and
keeps the count of stops and releases, so stamps stay comparable across restarts).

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

from server.i18n.catalogue import N_

logger = logging.getLogger(__name__)

LATCH_FILE = "robot-stop.json"
# Why the stop latched, when the caller does not say.
PRESSED = "the emergency stop was pressed"
# What a latch read back from disk says when its file gives no reason.
UNKNOWN_REASON = "the emergency stop was latched before the server restarted"


def stop_message(reason: str) -> tuple[str, dict[str, object]]:
    """The therapist's sentence for a latched stop, with its reason unless it was pressed:
    the English sentence (marked for the catalogue) and its values."""
    if reason in ("", PRESSED):
        return N_(
            "Emergency stop: the robot is stopped and stays stopped until you release it."
        ), {}
    return (
        N_(
            "Emergency stop ({reason}): the robot is stopped and stays stopped until you release it."
        ),
        {"reason": reason},
    )


class StopLatch:
    """The emergency stop's latch: a count of every stop and release, kept on disk when given
    a path.

    ``generation`` grows by one at every stop (pressed again too) and every release, and is
    kept across restarts: a command stamped with an older generation comes from before the
    latest stop or release (server/game/session/commands.py refuses it). ``stop_id`` is the generation
    of the latest stop while latched: a release names it, so it clears that stop and never a
    newer one that came while it waited.

    Not thread-safe by itself: the robot worker reads and sets it under its own lock, and
    writes the :meth:`record` it took there off the lock, with :meth:`write`.
    """

    def __init__(self, path: Path | None = None) -> None:
        """Args:
        path: where the latch is kept across restarts (None: in memory only).
        """
        self.path = path
        self.generation = 0
        self.stop_id: int | None = None
        self.reason = ""
        self.since: datetime | None = None
        # Why the latest write of a latched stop failed ("" when it is on disk, or in memory
        # only by design): the stop is then not kept across a restart, and is not released.
        self.unsaved = ""
        if path is not None:
            self._load(path)

    @property
    def latched(self) -> bool:
        """The stop holds."""
        return self.stop_id is not None

    def set(self, reason: str) -> bool:
        """Latch, in memory only (:meth:`write` keeps it); True when it was not latched.

        Every call is a new stop (its own ``stop_id``); the first reason stays.
        """
        newly = not self.latched
        self.generation += 1
        self.stop_id = self.generation
        if newly:
            self.reason = reason
            self.since = datetime.now(UTC)
        return newly

    def clear(self, stop_id: int) -> bool:
        """Release the stop ``stop_id``, in memory (:meth:`write` keeps it); False, and
        nothing changes, when it is not the stop that holds (none holds, or a newer one)."""
        if self.stop_id is None or stop_id != self.stop_id:
            return False
        self.generation += 1
        self.stop_id = None
        self.reason = ""
        self.since = None
        self.unsaved = ""
        return True

    def record(self) -> dict[str, object]:
        """What :meth:`write` keeps: the latch as it is now."""
        if self.stop_id is None:
            return {"latched": False, "generation": self.generation}
        since = self.since.isoformat() if self.since is not None else None
        return {
            "latched": True,
            "generation": self.generation,
            "stop_id": self.stop_id,
            "reason": self.reason,
            "since": since,
        }

    def write(self, record: dict[str, object]) -> str:
        """Keep ``record`` on disk, flushed to the device before it returns, atomically (a
        crash leaves the old file or the new one); "" once written, else why not."""
        path = self.path
        if path is None:
            return ""
        # A name of its own: the stop guard (another process) may write the latch at once.
        tmp = path.with_name(f"{path.name}.{os.getpid()}.{threading.get_ident()}.tmp")
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            with open(tmp, "w", encoding="utf-8") as handle:
                handle.write(json.dumps(record))
                handle.flush()
                os.fsync(handle.fileno())
            os.replace(tmp, path)
            _sync_folder(path.parent)
        except OSError as exc:
            logger.error("emergency stop record not kept on disk (%s): %s", path, exc)
            return f"{path}: {exc.strerror or exc}"
        return ""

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
        generation = data.get("generation")
        if isinstance(generation, int) and not isinstance(generation, bool) and generation > 0:
            self.generation = generation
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
        # A stop of its own, newer than any command the pages may still hold.
        self.generation += 1
        self.stop_id = self.generation
        self.reason = reason
        self.since = since
        logger.warning("emergency stop still latched from before: %s", reason)


def _sync_folder(folder: Path) -> None:
    """Flush the folder's entry of a file just replaced (a rename is kept only then)."""
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:
        return  # not every system opens folders; the file itself is flushed
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


def watch_limit(limit_s: float, watch: str) -> float:
    """A silence limit, checked: a watch (the loop's watchdog, the guard process) with a
    limit of zero or less would stop the robot at once, or never.

    Raises:
        ValueError: the limit is not positive.
    """
    if limit_s <= 0:
        raise ValueError(f"the {watch}'s limit must be positive, not {limit_s}")
    return limit_s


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
        self.limit_s = watch_limit(limit_s, "watchdog")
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
