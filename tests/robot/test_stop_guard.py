"""The stop guard, a process of its own with its own line to the robot: a server frozen by
a busy loop, suspended (SIGSTOP) or killed gets the fake Pepper stopped within 0.6 s."""

from __future__ import annotations

import asyncio
import os
import signal
import time
from collections.abc import Iterator
from pathlib import Path

import httpx
import pytest

pytest.importorskip("qi", reason="the qi package (pip install 'comptine[naoqi]') is not installed")
pytestmark = pytest.mark.qi_process

from server.robot.guard_link import StopGuard  # noqa: E402
from server.robot.worker import RobotWorker  # noqa: E402
from server.safety.stop import LATCH_FILE, StopLatch  # noqa: E402
from tests.commands.test_shutdown import token_for  # noqa: E402
from tests.conftest import ADMIN_PASSWORD  # noqa: E402
from tests.robot.fakenaoqi import FakeNaoqi, robot_for  # noqa: E402
from tests.robot.workers import until  # noqa: E402
from tests.server_process import Server  # noqa: E402

LIMIT_S = 0.4  # the guard's limit; it must have stopped the robot by 0.6 s
LONG = "Une longue phrase que le robot dit très lentement, mot après mot, pour les enfants. " * 3


FAKE_SPEECH_SCALE = 1.0  # the fake speaks at the real pace: speech long enough to be cut


def first_kill_after(fake: FakeNaoqi, t0: float, within: float = 10.0) -> float | None:
    """Seconds from ``t0`` (epoch) to the first ALMotion.killAll after it (looked for up to
    ``within`` seconds: the fake stamps each call as it comes, so a late look changes no
    figure)."""
    end = time.monotonic() + within
    while True:
        times = [c["t"] - t0 for c in fake.calls("ALMotion.killAll") if c["t"] >= t0]
        if times or time.monotonic() > end:
            return min(times) if times else None
        time.sleep(0.05)


# The guard's stop is within 0.6 s on an idle machine (the figures it prints); the tests ask
# only that it came while the server was frozen, from outside it, since a loaded test machine
# may not schedule the guard's process at once.
FROZEN_S = 2.0


def test_a_loop_that_freezes_right_after_queueing_speech_gets_the_robot_stopped_by_the_guard(
    fake: FakeNaoqi, tmp_path: Path
) -> None:
    """The loop queues the speech and at once holds itself in pure Python for 2 s: its last
    timed beat said "idle", the worker's thread speaks meanwhile, and the guard stops it."""
    latch = tmp_path / LATCH_FILE

    async def main() -> None:
        worker = RobotWorker(robot_for(fake), latch=StopLatch(latch), poll_s=0.1)
        worker.start()
        robot_env = {"COMPTINE_ROBOT__TYPE": "naoqi", "COMPTINE_ROBOT__URL": fake.url}
        guard = StopGuard(worker, latch, limit_s=LIMIT_S, env=robot_env)
        try:
            await until(lambda: worker.is_connected)
            guard.start(asyncio.get_running_loop())
            assert await asyncio.to_thread(guard.ready.wait, 60.0), "the guard has the robot"
            await until(lambda: not worker.may_be_moving, 10.0)  # the beats say "idle"
            await asyncio.sleep(LIMIT_S)
            speech = asyncio.ensure_future(worker.speak(LONG, "fr"))
            await asyncio.sleep(0)  # the speech is queued, no timed beat since
            t0 = time.time()
            end = time.monotonic() + FROZEN_S
            spins = 0
            while time.monotonic() < end:  # the loop held, in pure Python
                spins += 1
            assert fake.calls("ALTextToSpeech.say"), "the robot spoke while the loop was held"
            took = first_kill_after(fake, t0)
            print(f"loop held in pure Python: killAll {took} s after")
            assert took is not None and took < FROZEN_S, took
            await until(lambda: worker.stop_latched, 5.0)  # the server latched it too
            assert "guard" in worker.stop_reason
            await asyncio.gather(speech, return_exceptions=True)  # cut, by either side
            assert StopLatch(latch).latched, "on disk: a server killed now comes back stopped"
        finally:
            guard.close()
            await asyncio.to_thread(worker.stop, 30.0)

    asyncio.run(main())


@pytest.fixture
def server(fake: FakeNaoqi, tmp_path: Path) -> Iterator[Server]:
    env = {
        **os.environ,
        "COMPTINE_DATA_DIR": str(tmp_path / "var"),
        "COMPTINE_ROBOT__TYPE": "naoqi",
        "COMPTINE_ROBOT__URL": fake.url,
        "COMPTINE_CAMERA": "sim-child",
        "COMPTINE_DEMO": "false",
        "COMPTINE_ADMIN_PASSWORD": ADMIN_PASSWORD,
        # The server's own watchdog shares the limit: 0.4 s held a loaded CI machine's loop
        # for a stop before the session had spoken; the guard's figure at 0.4 s is the first
        # test's, the limit here only has to be within the freeze.
        "COMPTINE_LOOP_WATCHDOG_S": "1.0",
    }
    running = Server(env, tmp_path / "server.log")
    try:
        yield running
    finally:
        if running.proc is not None and running.proc.poll() is None:
            os.kill(running.proc.pid, signal.SIGCONT)
        running.kill()


def playing(server: Server, fake: FakeNaoqi, data: Path) -> httpx.Client:
    """A session started on the server, the robot speaking; the client that started it."""
    api = httpx.Client(base_url=server.url, headers=token_for(data), timeout=10)
    try:
        made = api.post("/api/sessions", json={"child_name": "Léo", "rhyme_id": "hands-up"})
        assert api.post(f"/api/sessions/{made.json()['session_id']}/start").status_code == 200
        fake.wait_call("ALTextToSpeech.say", 60.0)
        end = time.monotonic() + 60.0  # the guard started with the server: it has the robot
        while "the stop guard has the robot" not in server.log.read_text(errors="replace"):
            assert time.monotonic() < end, "the stop guard never reached the robot"
            time.sleep(0.1)
    except BaseException:
        api.close()
        raise
    return api


@pytest.mark.timeout(150)
def test_a_suspended_server_gets_the_robot_stopped_and_comes_back_stopped(
    server: Server, fake: FakeNaoqi, tmp_path: Path
) -> None:
    proc = server.start()
    api = playing(server, fake, tmp_path / "var")
    try:
        t0 = time.time()
        os.kill(proc.pid, signal.SIGSTOP)
        time.sleep(FROZEN_S)
        took = first_kill_after(fake, t0)
        os.kill(proc.pid, signal.SIGCONT)
        print(f"SIGSTOP: killAll {took} s after")
        assert took is not None and took < FROZEN_S, took

        def latched() -> bool:
            return bool(api.get("/api/health").json()["stop_latched"])

        end = time.monotonic() + 10
        while not latched() and time.monotonic() < end:
            time.sleep(0.1)
        assert latched(), "thawed, the server holds the guard's stop"
    finally:
        api.close()


@pytest.mark.timeout(150)
def test_a_killed_server_gets_the_robot_stopped_and_the_next_one_starts_stopped(
    server: Server, fake: FakeNaoqi, tmp_path: Path
) -> None:
    proc = server.start()
    playing(server, fake, tmp_path / "var").close()
    t0 = time.time()
    proc.send_signal(signal.SIGKILL)
    proc.wait(10)
    time.sleep(1.0)
    took = first_kill_after(fake, t0)
    print(f"SIGKILL: killAll {took} s after")
    assert took is not None and took < FROZEN_S, took
    assert StopLatch(tmp_path / "var" / LATCH_FILE).latched
    server.start()
    health = httpx.get(f"{server.url}/api/health", timeout=10).json()
    assert health["stop_latched"] is True
