"""Shutting down a real server with the fake Pepper: the stop still answers until the robot
is at rest, and Pepper is not handed back to its own life."""

from __future__ import annotations

import os
import signal
import time
from collections.abc import Iterator
from pathlib import Path

import httpx
import pytest

pytest.importorskip("qi", reason="the qi package (pip install 'comptine[naoqi]') is not installed")
pytestmark = pytest.mark.qi_process

from tests.conftest import ADMIN_PASSWORD  # noqa: E402
from tests.robot.fakenaoqi import FakeNaoqi, running_fake  # noqa: E402
from tests.server_process import Server  # noqa: E402
from tests.store.test_persistence import _token_header  # noqa: E402


@pytest.fixture
def fake() -> Iterator[FakeNaoqi]:
    with running_fake(speech_scale=1.0, rest_s=5.0) as robot:  # a real rest takes seconds
        yield robot


def token_for(data: Path) -> dict[str, str]:
    """An API token header of the first account, in the data folder's database."""
    return _token_header(f"sqlite:///{data / 'comptine.db'}")


@pytest.mark.timeout(120)
def test_after_sigterm_the_stop_answers_until_the_robot_is_at_rest(
    fake: FakeNaoqi, tmp_path: Path
) -> None:
    data = tmp_path / "var"
    env = {
        **os.environ,
        "COMPTINE_DATA_DIR": str(data),
        "COMPTINE_ROBOT__TYPE": "naoqi",
        "COMPTINE_ROBOT__URL": fake.url,
        "COMPTINE_CAMERA": "sim-child",
        "COMPTINE_DEMO": "false",
        "COMPTINE_ADMIN_PASSWORD": ADMIN_PASSWORD,
    }
    server = Server(env, tmp_path / "server.log")
    proc = server.start()
    try:
        auth = token_for(data)
        with httpx.Client(base_url=server.url, headers=auth, timeout=10) as api:
            made = api.post("/api/sessions", json={"child_name": "Léo", "rhyme_id": "hands-up"})
            sid = made.json()["session_id"]
            assert api.post(f"/api/sessions/{sid}/start").status_code == 200
            fake.wait_call("ALTextToSpeech.say", 20.0)  # playing: the robot speaks
            proc.send_signal(signal.SIGTERM)
            # The robot is being put at rest (its call reached the robot: on a busy machine
            # a fixed wait could let the stop come first, and a latched stop refuses the rest).
            fake.wait_call("ALMotion.rest", 20.0)
            started = time.monotonic()
            stopped = api.post("/api/robot/emergency-stop")
            took = time.monotonic() - started
        assert stopped.status_code == 200, stopped.text
        assert stopped.json()["latched"] is True
        assert took < 2.0, took
        proc.wait(60)
    finally:
        server.kill()
    log = (tmp_path / "server.log").read_text(errors="replace")
    assert "put at rest" in log, log[-2000:]
    # The rest was under way when the stop came: the stop cut it.
    calls = [f"{c['service']}.{c['method']}" for c in fake.calls()]
    resting = calls.index("ALMotion.rest")
    assert "ALMotion.killAll" in calls[resting:], calls[resting:]
    rests = fake.ends("ALMotion.rest")
    assert rests and rests[0]["cut"] is True
    assert ["solitary"] not in [c["args"] for c in fake.calls("ALAutonomousLife.setState")]
