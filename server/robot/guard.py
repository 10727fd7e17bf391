"""The stop guard: a process of its own that stops the robot when the server goes silent.

The server's own watchdog (server/safety/stop.py) is a thread of the server: a freeze that
holds the interpreter, a suspended process (SIGSTOP) or a killed one silences it with the
rest. The guard is another process, with its own connection to the robot (NAOqi), fed beats
on its stdin by the server's event loop (:class:`server.robot.guard_link.StopGuard`):

- ``M``: a beat while the robot may be moving, ``.``: a beat while it is idle;
- ``L``: the server has latched the stop the guard asked for;
- ``Q``: the server is shutting down in order: the guard leaves, stopping nothing.

When the beats stop for ``--limit`` seconds while the robot may be moving, or the pipe
closes without ``Q`` (the server died), the guard sends the robot the emergency stop's calls
and writes the stop's latch on disk, so a server killed now comes back stopped; it writes
``S`` on its stdout for the server, and sends the stop again every
:data:`REPEAT_S` until the server answers ``L`` (a server thawed by SIGCONT may have a
motion call in flight before it has read the ``S``). It writes ``R`` once it first has the
robot.

Run by the server: ``python -m server.robot.guard --latch PATH --limit S`` with the
server's environment (the robot's settings are read as the server reads them).
"""

from __future__ import annotations

import argparse
import contextlib
import logging
import os
import selectors
import sys
import threading
import time
from pathlib import Path
from typing import Any

from server.safety.stop import StopLatch

logger = logging.getLogger("server.robot.guard")

# How often the stop is sent again until the server has latched it.
REPEAT_S = 0.1
# How often the guard looks at its pipe.
TICK_S = 0.02
# How long the guard waits for the robot's answers to one round of stop calls.
ANSWER_S = 0.3
REASON_SILENT = "the server stopped answering for {silence:.1f} s: its guard stopped the robot"
REASON_GONE = "the server's process ended while the robot moved: its guard stopped the robot"


class RobotLink:
    """The guard's own session to the robot, opened (and reopened) on a thread of its own."""

    def __init__(self, target: Any) -> None:
        """Args:
        target: the robot's :class:`server.devices.pepper.net.NaoqiTarget`.
        """
        self._target = target
        self._services: dict[str, Any] = {}
        self._lock = threading.Lock()
        self._session: Any = None
        threading.Thread(target=self._keep_open, name="guard-link", daemon=True).start()

    def _keep_open(self) -> None:
        from server.devices.pepper.session import close_session, open_session

        while True:
            with self._lock:
                session = self._session
            if session is None or not session.isConnected():
                if session is not None:
                    close_session(session)
                try:
                    session = open_session(self._target, 5.0)
                    services = {
                        name: session.service(name)
                        for name in ("ALMotion", "ALTextToSpeech", "ALAudioPlayer")
                    }
                    with contextlib.suppress(RuntimeError):  # optional, as for the server
                        services["ALAutonomousLife"] = session.service("ALAutonomousLife")
                except Exception as exc:
                    logger.warning("the guard cannot reach the robot: %s", exc)
                    time.sleep(1.0)
                    continue
                with self._lock:
                    first, self._session, self._services = self._session is None, session, services
                if first:
                    _tell("R")  # the server may say so: the guard has the robot
            elif "ALAutonomousLife" not in self._services:
                # A NAOqi still starting registers its services one by one: look again.
                with contextlib.suppress(RuntimeError):
                    life = session.service("ALAutonomousLife")
                    with self._lock:
                        self._services = {**self._services, "ALAutonomousLife": life}
            time.sleep(1.0)

    def stop(self) -> bool:
        """The emergency stop's calls, fired at once; whether the robot answered killAll."""
        from server.robot.backends.naoqi.robot import STOP_CALLS, fire_quiet_life

        with self._lock:
            services = dict(self._services)
        futures: dict[str, Any] = {}
        for service, method in STOP_CALLS:
            proxy = services.get(service)
            if proxy is not None:
                try:
                    futures[f"{service}.{method}"] = getattr(proxy, method)(_async=True)
                except Exception as exc:
                    logger.warning("guard: %s.%s failed: %s", service, method, exc)
        fire_quiet_life(services.get("ALAutonomousLife"), "guard")
        killed = futures.get("ALMotion.killAll")
        if killed is None:
            return False
        try:
            killed.wait(int(ANSWER_S * 1000))
            return bool(killed.isFinished() and not killed.hasError())
        except Exception:
            return False


def watch(link: RobotLink, latch_path: Path, limit_s: float) -> int:
    """Watch the beats on stdin until ``Q`` (0) or the server's end (0 once stopped)."""
    selector = selectors.DefaultSelector()
    selector.register(sys.stdin.fileno(), selectors.EVENT_READ)
    last_beat = time.monotonic()
    moving = False
    asked = False  # the guard stopped the robot and waits for the server's "L"
    last_stop = 0.0
    stopped_at = None  # the last beat before the guard's stop: one stop per silence
    while True:
        ready = selector.select(TICK_S)
        now = time.monotonic()
        if ready:
            data = os.read(sys.stdin.fileno(), 4096)
            if not data:  # the server is gone without saying goodbye
                if moving or asked:
                    _stop(link, latch_path, REASON_GONE)
                return 0
            for byte in data:
                if byte in b"M.":
                    last_beat, moving = now, byte == ord("M")
                elif byte == ord("L"):
                    asked = False
                elif byte == ord("Q"):
                    return 0
        silence = now - last_beat
        if not asked and moving and silence >= limit_s and stopped_at != last_beat:
            _stop(link, latch_path, REASON_SILENT.format(silence=silence))
            _tell("S")
            asked, last_stop, stopped_at = True, now, last_beat
        elif asked and now - last_stop >= REPEAT_S:
            link.stop()  # still no "L": keep it still until the server has latched
            last_stop = now


def _stop(link: RobotLink, latch_path: Path, reason: str) -> None:
    acknowledged = link.stop()
    logger.error("%s (robot %s)", reason, "acknowledged" if acknowledged else "did not answer")
    latch = StopLatch(latch_path)  # the record as it is on disk now, then latched on top
    latch.set(reason)
    latch.write(latch.record())


def _tell(word: str) -> None:
    with contextlib.suppress(OSError):  # the server is gone: the latch on disk says it
        os.write(sys.stdout.fileno(), f"{word}\n".encode())


def main(argv: list[str] | None = None) -> int:
    """The guard's entry point (the server starts it; see the module docstring)."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--latch", type=Path, required=True, help="the stop's latch file")
    parser.add_argument("--limit", type=float, required=True, help="seconds of silence")
    args = parser.parse_args(argv)
    logging.basicConfig(level=logging.WARNING, format="guard %(levelname)s %(message)s")
    os.environ.setdefault("QI_LOG_LEVEL", "error")
    from server.robot.backends.naoqi.config import NaoqiRobotConfig
    from server.robot.backends.registry import RobotSettings

    robot = RobotSettings().robot
    if not isinstance(robot, NaoqiRobotConfig):
        logger.error("the stop guard drives a NAOqi robot only, not %r", robot.type)
        return 2
    link = RobotLink(robot.target())
    return watch(link, args.latch, args.limit)


if __name__ == "__main__":
    sys.exit(main())
