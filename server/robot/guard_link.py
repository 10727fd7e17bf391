"""The server's side of the stop guard (server/robot/guard.py): start it, beat, hear it.

The event loop beats (:data:`BEATS_PER_LIMIT` times per limit), and once more as each robot
call is queued (the call is queued on the loop, so the guard knows the robot may move before
the loop can freeze; a beat of "idle" just before would otherwise be the guard's last word):
a loop that is frozen, flooded, suspended or killed stops beating, and the guard, a process
of its own, stops the robot. When the guard says it did (``S``), a thread of this process latches the worker's
stop at once (so nothing the server still has in flight moves the robot again), tells the
guard (``L``) and hands the news to the loop (the session pauses for the stop, the
therapist is told why). Shutting down in order says ``Q`` first: the guard leaves quietly.
"""

from __future__ import annotations

import asyncio
import contextlib
import logging
import os
import subprocess
import sys
import threading
from collections.abc import Callable
from pathlib import Path

from server.robot.guard import REASON_SILENT
from server.robot.worker import RobotWorker
from server.safety.stop import watch_limit

logger = logging.getLogger(__name__)

BEATS_PER_LIMIT = 5


class StopGuard:
    """The guard process of one server, and the beats it is fed."""

    def __init__(
        self,
        robot: RobotWorker,
        latch_path: Path,
        *,
        limit_s: float,
        on_stopped: Callable[[], None] | None = None,
        env: dict[str, str] | None = None,
    ) -> None:
        """Args:
        robot: the worker whose stop the guard's is latched into.
        latch_path: the stop's latch file (the guard writes it when it stops the robot).
        limit_s: how long the loop may stay silent while the robot may be moving.
        on_stopped: called on the loop after the guard stopped the robot (and the worker
            latched).
        env: settings for the guard beside this process's environment (the robot's, as
            ``COMPTINE_ROBOT__*``, when they are not in it).
        """
        self.limit_s = watch_limit(limit_s, "guard")
        self._robot = robot
        self._latch_path = latch_path
        self._on_stopped = on_stopped
        self._proc: subprocess.Popen[bytes] | None = None
        self._loop: asyncio.AbstractEventLoop | None = None
        self._timer: asyncio.TimerHandle | None = None
        self._write_lock = threading.Lock()
        self._listener: threading.Thread | None = None
        self.ready = threading.Event()  # the guard has reached the robot
        self._env = {**os.environ, "QI_LOG_LEVEL": "error", **(env or {})}

    def start(self, loop: asyncio.AbstractEventLoop) -> None:
        """Start the guard process and the beats (on ``loop``, which must be running)."""
        self._loop = loop
        self._proc = subprocess.Popen(
            [sys.executable, "-m", "server.robot.guard", "--latch", str(self._latch_path)]
            + ["--limit", str(self.limit_s)],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            env=self._env,
        )
        self._listener = threading.Thread(target=self._listen, name="stop-guard", daemon=True)
        self._listener.start()
        self._robot.add_submit_listener(self._moving)
        self._beat()

    def close(self) -> None:
        """Shutdown in order: the guard leaves without stopping anything."""
        if self._timer is not None:
            self._timer.cancel()
        proc, self._proc = self._proc, None
        if proc is None:
            return
        self._send(b"Q", proc)
        try:
            proc.wait(5.0)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait(5.0)
        if self._listener is not None:
            self._listener.join(2.0)  # the guard's end closed its side: the reading ends
        for pipe in (proc.stdin, proc.stdout):
            if pipe is not None:
                with contextlib.suppress(OSError):
                    pipe.close()

    def _beat(self) -> None:
        proc = self._proc
        if proc is None or self._loop is None:
            return
        self._send(b"M" if self._robot.may_be_moving else b".", proc)
        self._timer = self._loop.call_later(self.limit_s / BEATS_PER_LIMIT, self._beat)

    def _moving(self) -> None:
        proc = self._proc
        if proc is not None:
            self._send(b"M", proc)

    def _send(self, word: bytes, proc: subprocess.Popen[bytes]) -> None:
        stdin = proc.stdin
        if stdin is None:
            return
        with self._write_lock:
            try:
                stdin.write(word)
                stdin.flush()
            except (BrokenPipeError, ValueError, OSError):
                logger.error("the stop guard is gone: a frozen server would not stop the robot")

    def _listen(self) -> None:
        proc = self._proc
        if proc is None or proc.stdout is None:
            return
        for line in proc.stdout:
            if line.strip() == b"R":
                self.ready.set()
                logger.info("the stop guard has the robot")
            if line.strip() != b"S":
                continue
            reason = REASON_SILENT.format(silence=self.limit_s)
            if not self._robot.stop_latched:
                self._robot.stop_now(reason)
            self._send(b"L", proc)
            logger.error("the stop guard stopped the robot: the server did not answer")
            loop, told = self._loop, self._on_stopped
            if loop is not None and told is not None and not loop.is_closed():
                loop.call_soon_threadsafe(told)
