"""One thread that makes the game's database calls, in the order the event loop asks for them.

The engine runs on the event loop, and a commit takes milliseconds on SQLite (more on
PostgreSQL or a slow disk): made on the loop, it would hold up every WebSocket message and
the emergency stop meanwhile. So the engine hands each store call to the :class:`StoreWriter`
of its manager instead: one worker thread runs the calls one at a time, in submission order
(a trial's add before its replace by an override, state changes in order), and the loop
gets each outcome back as a future. The stores themselves stay plain synchronous objects.
"""

from __future__ import annotations

import asyncio
import logging
import threading
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from typing import Any, TypeVar

logger = logging.getLogger(__name__)

T = TypeVar("T")


class StoreWriter:
    """Runs blocking store calls on one thread, first submitted first run."""

    def __init__(self, name: str = "store-writer") -> None:
        """Args:
        name: the worker thread's name (in logs and thread dumps).
        """
        self._executor = ThreadPoolExecutor(max_workers=1, thread_name_prefix=name)
        self._lock = threading.Lock()
        self._pending = 0
        self._closed = False

    @property
    def busy(self) -> bool:
        """Calls are waiting or running."""
        with self._lock:
            return self._pending > 0

    def submit(self, call: Callable[..., T], *args: Any) -> asyncio.Future[T]:
        """Queue ``call(*args)`` after every call submitted before it (on the running loop).

        Returns:
            A future of the running loop settled with the call's result or exception. The
            call runs whatever becomes of the future: wait on it through
            :func:`asyncio.shield` or :func:`asyncio.wait` where the waiter may be cancelled,
            so that its done-callbacks still see the outcome.

        Raises:
            RuntimeError: the writer is closed.
        """
        loop = asyncio.get_running_loop()
        future: asyncio.Future[T] = loop.create_future()

        def run() -> None:
            try:
                result = call(*args)
            except Exception as exc:  # handed to the loop, which decides what to say
                loop.call_soon_threadsafe(_fail, future, exc)
            else:
                loop.call_soon_threadsafe(_resolve, future, result)
            finally:
                # After the hand-over is queued: the loop never sees an idle writer with an
                # outcome still in flight (virtual-time tests rely on it).
                with self._lock:
                    self._pending -= 1

        self._enqueue(run)
        return future

    def post(self, call: Callable[..., object], *args: Any) -> None:
        """Queue ``call(*args)`` and forget it (from any thread): a failure is logged, and so
        is a call refused by a closed writer."""
        what = getattr(call, "__qualname__", repr(call))

        def run() -> None:
            try:
                call(*args)
            except Exception:
                logger.exception("store call %s failed", what)
            finally:
                with self._lock:
                    self._pending -= 1

        try:
            self._enqueue(run)
        except RuntimeError:
            logger.debug("store writer closed: %s not made", what)

    def _enqueue(self, run: Callable[[], None]) -> None:
        # ``run`` takes its own count back off once done.
        with self._lock:
            if self._closed:
                raise RuntimeError("the store writer is closed")
            self._pending += 1
        try:
            self._executor.submit(run)
        except RuntimeError:
            with self._lock:
                self._pending -= 1
            raise

    async def call(self, call: Callable[..., T], *args: Any) -> T:
        """Run ``call(*args)`` after every call submitted so far, and wait for its result.

        Raises:
            Exception: what the call raised; RuntimeError: the writer is closed.
        """
        return await asyncio.shield(self.submit(call, *args))

    async def drain(self) -> None:
        """Wait until every call submitted so far has run."""
        await self.call(_nothing)

    async def close(self) -> None:
        """Run what is queued, then refuse new calls and let the thread go."""
        with self._lock:
            closed = self._closed
        if not closed:
            await self.drain()
        with self._lock:
            self._closed = True
        self._executor.shutdown(wait=False)


def _nothing() -> None:
    return None


def _resolve(future: asyncio.Future[T], result: T) -> None:
    if not future.done():  # else cancelled by a waiter: nobody is left to tell
        future.set_result(result)


def _fail(future: asyncio.Future[Any], exc: BaseException) -> None:
    if not future.done():
        future.set_exception(exc)
