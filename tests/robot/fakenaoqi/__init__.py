"""Start, drive, kill and restart the fake Pepper (tests/robot/fake_naoqi.py) from a test."""

from __future__ import annotations

import json
import os
import selectors
import signal
import subprocess
import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from server.devices.pepper.net import NaoqiTarget
from server.devices.pepper.session import close_session, open_session

FAKE_SCRIPT = Path(__file__).resolve().parent.parent / "fake_naoqi.py"
START_TIMEOUT_S = 30.0  # a loaded CI machine imports cv2 and qi slowly


class FakeNaoqi:
    """One fake robot process (restartable on the same port) and a control session to it."""

    def __init__(
        self,
        *,
        video: Path | None = None,
        speech_scale: float = 0.02,
        rest_s: float = 0.2,
        life_after_s: float = 0.0,
    ) -> None:
        """Args:
        video: what ALVideoDevice serves (none: no camera frames).
        speech_scale: how long ALTextToSpeech.say takes, as a part of real speech.
        rest_s: how long ALMotion.rest takes.
        life_after_s: ALAutonomousLife is registered this long after the others (a NAOqi
            still starting registers its services one by one).
        """
        self.video = video
        self.speech_scale = speech_scale
        self.rest_s = rest_s
        self.life_after_s = life_after_s
        self.proc: subprocess.Popen[str] | None = None
        self.port = 0
        self.url = ""
        self._control_session: Any = None
        self._control: Any = None

    def start(self, port: int = 0) -> str:
        """Start the process (on ``port``, 0 for any) and return its URL."""
        cmd = [sys.executable, str(FAKE_SCRIPT), "--port", str(port)]
        cmd += ["--speech-scale", str(self.speech_scale), "--rest-s", str(self.rest_s)]
        cmd += ["--life-after", str(self.life_after_s)]
        if self.video is not None:
            cmd += ["--video", str(self.video)]
        env = dict(os.environ, QI_LOG_LEVEL="error")
        self.proc = subprocess.Popen(
            cmd, stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True, env=env
        )
        assert self.proc.stdout is not None
        with selectors.DefaultSelector() as sel:
            sel.register(self.proc.stdout, selectors.EVENT_READ)
            end = time.monotonic() + START_TIMEOUT_S
            line = ""
            while not line.startswith("URL ") and time.monotonic() < end:
                if sel.select(timeout=0.5):
                    line = self.proc.stdout.readline()
                    if not line:
                        break
        if not line.startswith("URL "):
            self.kill()
            raise RuntimeError(f"the fake robot did not start (got {line!r})")
        self.url = line.split()[1]
        self.port = int(self.url.rsplit(":", 1)[1])
        self._control_session = open_session(NaoqiTarget(self.url), 10.0)
        self._control = self._control_session.service("FakeControl")
        return self.url

    def restart(self) -> str:
        """Start again on the same port (retrying while the port is still held)."""
        end = time.monotonic() + 10.0
        while True:
            try:
                return self.start(self.port)
            except RuntimeError:
                if time.monotonic() > end:
                    raise
                time.sleep(0.2)

    def calls(self, method: str | None = None) -> list[dict[str, Any]]:
        """Calls received, oldest first; only ``Service.method`` ones when given."""
        assert self._control is not None
        items: list[dict[str, Any]] = json.loads(self._control.calls())
        if method is None:
            return items
        return [c for c in items if f"{c['service']}.{c['method']}" == method]

    def wait_call(self, method: str, within: float = 10.0, count: int = 1) -> list[dict[str, Any]]:
        """Wait until ``method`` was called ``count`` times; return those calls."""
        end = time.monotonic() + within
        while True:
            found = self.calls(method)
            if len(found) >= count:
                return found
            if time.monotonic() > end:
                raise AssertionError(f"{method} not called {count} times within {within} s")
            time.sleep(0.02)

    def ends(self, method: str | None = None) -> list[dict[str, Any]]:
        """How blocking calls ended ("cut": stopped early), oldest first; one method's only."""
        assert self._control is not None
        items: list[dict[str, Any]] = json.loads(self._control.ends())
        if method is None:
            return items
        return [c for c in items if f"{c['service']}.{c['method']}" == method]

    def vanish_during(self, method: str, after_s: float) -> None:
        """Make the robot die ``after_s`` into the next call of ``Service.method``."""
        assert self._control is not None
        self._control.vanishDuring(method, after_s)

    def vanish_in(self, after_s: float) -> None:
        """Make the robot die ``after_s`` from now, whatever it is doing."""
        assert self._control is not None
        self._control.vanishIn(after_s)

    def wait_dead(self, within: float = 30.0) -> None:
        """Wait until the process has exited by itself, then forget it (restart() next)."""
        assert self.proc is not None
        self.proc.wait(within)
        self.kill()

    def clear(self) -> None:
        """Forget the calls so far."""
        assert self._control is not None
        self._control.clear()

    def fail(self, method: str, message: str) -> None:
        """Make ``Service.method`` raise ``message`` (an empty message stops it)."""
        assert self._control is not None
        self._control.fail(method, message)

    def set_data(self, key: str, value: float) -> None:
        """Set an ALMemory value (e.g. a head touch sensor)."""
        assert self._control is not None
        self._control.setData(key, value)

    def pause(self) -> None:
        """Freeze the process: the connection stays open but nothing answers (Wi-Fi gone)."""
        assert self.proc is not None
        self.proc.send_signal(signal.SIGSTOP)

    def unpause(self) -> None:
        """Thaw a frozen process."""
        assert self.proc is not None
        self.proc.send_signal(signal.SIGCONT)

    def kill(self) -> None:
        """The robot vanishes at once (SIGKILL); the control session is closed."""
        self._close_control()
        if self.proc is not None:
            self.proc.send_signal(signal.SIGCONT)
            self.proc.kill()
            self.proc.wait(10.0)
            self._close_pipes()
            self.proc = None

    def close(self) -> None:
        """Stop the process cleanly (stdin closed), killing it if it lingers."""
        self._close_control()
        if self.proc is None:
            return
        self.proc.send_signal(signal.SIGCONT)
        try:
            assert self.proc.stdin is not None
            self.proc.stdin.close()
            self.proc.wait(5.0)
        except (subprocess.TimeoutExpired, OSError):
            self.proc.kill()
            self.proc.wait(5.0)
        self._close_pipes()
        self.proc = None

    def _close_control(self) -> None:
        if self._control_session is not None:
            close_session(self._control_session)
        self._control_session = self._control = None

    def _close_pipes(self) -> None:
        assert self.proc is not None
        for pipe in (self.proc.stdin, self.proc.stdout):
            if pipe is not None and not pipe.closed:
                pipe.close()


@contextmanager
def running_fake(**options: Any) -> Iterator[FakeNaoqi]:
    """A started fake Pepper (``options`` as :class:`FakeNaoqi`'s), closed at the end."""
    robot = FakeNaoqi(**options)
    robot.start()
    try:
        yield robot
    finally:
        robot.close()


def robot_for(fake: FakeNaoqi, **kwargs: Any) -> Any:
    """A NaoqiRobot aimed at the fake (quick heartbeat, short deadlines)."""
    from server.robot.backends.naoqi.robot import NaoqiRobot

    options: dict[str, Any] = {
        "server_port": 8123,
        "connect_timeout_s": 5.0,
        "heartbeat_timeout_s": 2.0,
    }
    options.update(kwargs)
    return NaoqiRobot(NaoqiTarget(fake.url), **options)
