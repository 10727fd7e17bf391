"""`comptine serve` in a subprocess, for tests that need a real server process."""

from __future__ import annotations

import signal
import socket
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import TypeVar

import httpx

from server.paths import REPO_ROOT

T = TypeVar("T")
# Generous: a cold start-up on a loaded 2-core machine.
START_TIMEOUT_S = 45.0


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port: int = s.getsockname()[1]
        return port


def _comptine() -> list[str]:
    script = Path(sys.executable).parent / "comptine"
    return [str(script)] if script.exists() else [sys.executable, "-m", "server"]


def poll(
    fetch: Callable[[], T | None], timeout: float, what: str, proc: subprocess.Popen[bytes]
) -> T:
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if proc.poll() is not None:
            raise AssertionError(f"the server exited ({proc.returncode}) while waiting for {what}")
        try:
            value = fetch()
        except httpx.HTTPError:
            value = None
        if value is not None:
            return value
        time.sleep(0.25)
    raise AssertionError(f"timed out waiting for {what}")


class Server:
    """`comptine serve` in a subprocess on a data folder; always killed by the fixture."""

    def __init__(
        self, env: dict[str, str], log: Path, *, args: tuple[str, ...] = (), https: bool = False
    ) -> None:
        """Args:
        env: the server's environment (``COMPTINE_*`` settings).
        log: where its output goes.
        args: more ``comptine serve`` flags.
        https: it serves HTTPS (with a certificate these tests made: not verified).
        """
        self.env, self.log, self.args = env, log, args
        self.port = _free_port()
        self.url = f"{'https' if https else 'http'}://127.0.0.1:{self.port}"
        self.proc: subprocess.Popen[bytes] | None = None

    def start(self) -> subprocess.Popen[bytes]:
        # Every core of the test machine runs flat out (parallel workers, browsers): a loop
        # held 0.5 s is no fault there. The watchdog's default is tested on its own
        # (tests/robot/test_stop_latch.py); a test may still set its own.
        env = {"COMPTINE_LOOP_WATCHDOG_S": "2", **self.env}
        with self.log.open("ab") as out:
            self.proc = proc = subprocess.Popen(
                [*_comptine(), "serve", "--port", str(self.port), *self.args],
                cwd=REPO_ROOT,
                env=env,
                stdout=out,
                stderr=subprocess.STDOUT,
            )

        def healthy() -> bool | None:
            answer = httpx.get(f"{self.url}/api/health", timeout=2, verify=False)
            return answer.status_code == 200 or None

        try:
            poll(healthy, START_TIMEOUT_S, "the server to start", proc)
        except AssertionError as exc:
            raise AssertionError(f"{exc}\n{self.log.read_text(errors='replace')}") from None
        return proc

    def kill(self) -> None:
        if self.proc is not None and self.proc.poll() is None:
            self.proc.send_signal(signal.SIGKILL)
            self.proc.wait(10)

    def stop(self) -> None:
        if self.proc is not None and self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(10)
            except subprocess.TimeoutExpired:
                self.kill()
