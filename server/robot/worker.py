"""One thread that makes every robot call, one at a time, with async wrappers for the game.

Robot SDKs block (a NAOqi ``say`` returns when the sentence is over) and are not safe to call
from several threads at once, so calls queue here in order. The emergency stop skips the
queue: it drops what is waiting and calls the robot at once from the caller's thread. While
idle the worker watches the connection and reconnects with a growing delay.
"""

from __future__ import annotations

import asyncio
import logging
import queue
import threading
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from server.rhymes import Gesture
from server.robot.base import Robot

logger = logging.getLogger(__name__)

ConnectionListener = Callable[[bool], None]


class RobotCallError(RuntimeError):
    """A robot call raised; the message names the call and the cause, for an alert."""


@dataclass
class _Call:
    name: str
    args: tuple[Any, ...]
    future: asyncio.Future[None]
    loop: asyncio.AbstractEventLoop


class RobotWorker:
    """Serialises calls to one robot on its own thread."""

    def __init__(self, robot: Robot, *, poll_s: float = 1.0, reconnect_max_s: float = 15.0) -> None:
        """Args:
        robot: the backend.
        poll_s: how often the idle worker checks the connection.
        reconnect_max_s: the longest wait between two reconnection attempts.
        """
        self.robot = robot
        self._poll_s = poll_s
        self._reconnect_max_s = reconnect_max_s
        self._queue: queue.Queue[_Call | None] = queue.Queue()
        self._thread: threading.Thread | None = None
        self._loop: asyncio.AbstractEventLoop | None = None
        self._listeners: list[ConnectionListener] = []
        self._connected = False
        self._pending = 0
        self._lock = threading.Lock()

    @property
    def is_connected(self) -> bool:
        """The robot was connected at the last check."""
        return self._connected

    @property
    def busy(self) -> bool:
        """A call is queued or running."""
        with self._lock:
            return self._pending > 0

    def add_connection_listener(self, listener: ConnectionListener) -> None:
        """Call ``listener(connected)`` on the event loop whenever the connection changes."""
        self._listeners.append(listener)

    def start(self, loop: asyncio.AbstractEventLoop | None = None) -> None:
        """Connect and start the thread; listeners are called on ``loop`` (default: running)."""
        if self._thread is not None:
            return
        self._loop = loop or asyncio.get_running_loop()
        self._thread = threading.Thread(target=self._run, name="robot-worker", daemon=True)
        self._thread.start()

    def stop(self, timeout: float = 5.0) -> None:
        """Finish the call in progress, drop the others, disconnect and join the thread."""
        if self._thread is None:
            return
        self._drain()
        self._queue.put(None)
        self._thread.join(timeout)
        self._thread = None

    async def call(self, name: str, *args: Any) -> None:
        """Queue ``robot.<name>(*args)`` and wait for it.

        Raises:
            RobotCallError: the call raised (or the worker is not running).
        """
        loop = asyncio.get_running_loop()
        if self._thread is None:
            raise RobotCallError(f"robot {name}: the robot worker is not running")
        future: asyncio.Future[None] = loop.create_future()
        with self._lock:
            self._pending += 1
        self._queue.put(_Call(name, args, future, loop))
        await future

    async def speak(self, text: str, language: str) -> None:
        """Say ``text``; returns when it has been said."""
        await self.call("speak", text, language)

    async def play_audio(self, path: Path, start_s: float | None, end_s: float | None) -> None:
        """Play a sound (or a span of it); returns when it is over."""
        await self.call("play_audio", path, start_s, end_s)

    async def stop_audio(self) -> None:
        """Cut speech or sound."""
        await self.call("stop_audio")

    async def perform_gesture(self, gesture: Gesture, speed: float) -> None:
        """Start a gesture (returns once it has started)."""
        await self.call("perform_gesture", gesture, speed)

    async def rest(self) -> None:
        """Back to the neutral posture."""
        await self.call("rest")

    async def show_on_tablet(self, url: str) -> None:
        """Show a page on the robot's tablet."""
        await self.call("show_on_tablet", url)

    def emergency_stop(self) -> None:
        """Drop every queued call and halt the robot now, from this thread (never queued)."""
        self._drain()
        try:
            self.robot.emergency_stop()
        except Exception:
            logger.exception("emergency stop failed")

    def _drain(self) -> None:
        while True:
            try:
                item = self._queue.get_nowait()
            except queue.Empty:
                return
            if item is not None:
                self._finish(item, RobotCallError(f"robot {item.name}: cancelled by a stop"))

    def _finish(self, call: _Call, error: BaseException | None) -> None:
        def settle() -> None:
            with self._lock:
                self._pending -= 1
            if call.future.done():
                return
            if error is None:
                call.future.set_result(None)
            else:
                call.future.set_exception(error)

        try:
            call.loop.call_soon_threadsafe(settle)
        except RuntimeError:
            logger.debug("loop closed before robot %s finished", call.name)

    def _set_connected(self, connected: bool) -> None:
        if connected == self._connected:
            return
        self._connected = connected
        logger.info("robot %s", "connected" if connected else "disconnected")
        loop = self._loop
        for listener in self._listeners:
            if loop is not None and not loop.is_closed():
                loop.call_soon_threadsafe(listener, connected)

    def _try_connect(self) -> None:
        try:
            self.robot.connect()
        except Exception as exc:
            logger.warning("robot connection failed: %s", exc)
        self._set_connected(self.robot.is_connected)

    def _run(self) -> None:
        self._try_connect()
        backoff = self._poll_s
        while True:
            try:
                item = self._queue.get(timeout=backoff if not self._connected else self._poll_s)
            except queue.Empty:
                if self.robot.is_connected:
                    self._set_connected(True)
                    backoff = self._poll_s
                else:
                    self._set_connected(False)
                    self._try_connect()
                    if not self._connected:
                        backoff = min(backoff * 2, self._reconnect_max_s)
                continue
            if item is None:
                break
            error: BaseException | None = None
            try:
                getattr(self.robot, item.name)(*item.args)
            except Exception as exc:
                logger.warning("robot %s failed: %s", item.name, exc)
                error = RobotCallError(f"robot {item.name} failed: {exc}")
            self._set_connected(self.robot.is_connected)
            self._finish(item, error)
        try:
            self.robot.disconnect()
        except Exception:
            logger.exception("robot disconnect failed")
        self._set_connected(False)
