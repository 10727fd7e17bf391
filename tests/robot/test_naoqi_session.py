"""Whole sessions through the NAOqi backend against the fake Pepper: calls, loss and return."""

from __future__ import annotations

import asyncio
import shutil
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

pytest.importorskip("qi", reason="the qi package (pip install 'comptine[naoqi]') is not installed")
# Each test talks to a fake Pepper in a process of its own (`make test-quick` leaves them out).
pytestmark = pytest.mark.qi_process

from server.game.manager import SessionManager  # noqa: E402
from server.game.session.engine import GameSession, SessionSettings  # noqa: E402
from server.game.trials.records import InMemoryTrialStore  # noqa: E402
from server.library.loading import RhymeLibrary, load_library  # noqa: E402
from server.paths import RHYMES_DIR  # noqa: E402
from server.robot.backends.naoqi.robot import NaoqiRobot  # noqa: E402
from server.robot.worker import RobotWorker  # noqa: E402
from server.safety.envelope import JOINT_LIMITS, PEAK_TO_MEAN, speed_cap  # noqa: E402
from server.vision.observation import PoseObservation  # noqa: E402
from server.vision.recognition.classifier import PoseScores  # noqa: E402
from tests.robot.fakenaoqi import FakeNaoqi, robot_for  # noqa: E402

TOL = 1e-4
RHYME = "hands-up"
SHORT_RHYME = """\
title: Short
language: en
source: a test rhyme
intro: "Hello {name}!"
outro: "Bye {name}!"
lines:
  - {words: Hands up high, pose: hands_up}
  - {words: Hands on your head, pose: hands_on_head}
  - {words: Arms out in front, pose: arms_forward}
  - {words: Hands on your hips, pose: hands_on_hips}
"""


def short_library(tmp: Path) -> RhymeLibrary:
    """The shipped poses and a four-line rhyme "short" (a shorter test)."""
    shutil.copy(RHYMES_DIR / "poses.yaml", tmp / "poses.yaml")
    (tmp / "short").mkdir()
    (tmp / "short" / "rhyme.yaml").write_text(SHORT_RHYME, encoding="utf-8")
    library = load_library(tmp)
    assert not library.errors, library.errors
    return library


class Game:
    """A real manager and worker on the NAOqi backend, with a child who imitates at once."""

    def __init__(self, fake: FakeNaoqi, library: RhymeLibrary, rhyme_id: str) -> None:
        self.library = library
        self.robot: NaoqiRobot = robot_for(fake)
        self.worker = RobotWorker(self.robot, poll_s=0.1, reconnect_max_s=0.5)
        self.trials = InMemoryTrialStore()
        self.manager = SessionManager(self.library, self.worker, self.trials, self.publish)
        self.states: list[dict[str, Any]] = []
        self._settings = SessionSettings(
            child_name="Léo",
            rhyme_id=rhyme_id,
            response_window_s=3.0,
            hold_s=0.1,
            between_lines_s=0.0,
            praise_s=0.0,
            seed=1,
        )
        self.session: GameSession  # created on entering: creation awaits the session's row
        self._driver: asyncio.Task[None] | None = None

    def publish(self, topic: str, payload: dict[str, Any]) -> None:
        if topic == "state":
            self.states.append(payload)

    async def __aenter__(self) -> Game:
        self.session = await self.manager.create(self._settings)
        self.worker.start(asyncio.get_running_loop())
        await self.until(lambda: self.session.robot_connected, 20.0)
        self._driver = asyncio.create_task(self._child())
        return self

    async def __aexit__(self, *exc: object) -> None:
        if self._driver is not None:
            self._driver.cancel()
        await self.manager.close()
        await asyncio.to_thread(self.worker.stop, 30.0)

    async def _child(self) -> None:
        while True:
            await asyncio.sleep(0.05)
            state = self.session.snapshot().payload()
            line = state.get("line")
            label = line["pose_id"] if state["phase"] == "respond" and line else "none"
            scores = PoseScores(label, 0.95, {label: 0.95})
            self.manager.observe(PoseObservation(time.monotonic(), True, None, scores))

    async def until(self, condition: Callable[[], bool], within: float) -> float:
        """Wait (real time) for ``condition``; return how long it took."""
        started = time.monotonic()
        while not condition():
            if time.monotonic() - started > within:
                raise AssertionError(f"timed out; state: {self.session.snapshot().payload()}")
            await asyncio.sleep(0.01)
        return time.monotonic() - started


def test_a_whole_session_plays_on_the_robot(fake: FakeNaoqi) -> None:
    library = load_library(RHYMES_DIR)
    rhyme = library.rhyme(RHYME)

    async def main() -> None:
        async with Game(fake, library, RHYME) as game:
            await game.session.start()
            await game.until(lambda: game.session.status == "ended", 45.0)
            records = game.trials.list(game.session.session_id)
            assert [r.line_index for r in records] == list(range(len(rhyme.lines)))
            assert {r.outcome for r in records} == {"independent_correct"}
        assert not game.robot.is_connected

    asyncio.run(main())
    said = [c["args"][0] for c in fake.calls("ALTextToSpeech.say")]
    assert any("Léo" in s for s in said)
    for line in rhyme.lines:
        assert any(line.words in s for s in said), line.words
    assert {c["args"][0] for c in fake.calls("ALTextToSpeech.setLanguage")} == {"English"}
    assert fake.calls("ALTabletService.showWebview")[0]["args"] == ["http://127.0.0.1:8123/tablet"]
    moves = fake.calls("ALMotion.angleInterpolation")
    gestures = [m for m in moves if "LShoulderPitch" in m["args"][0] and len(m["args"][0]) < 17]
    assert len(gestures) >= len(rhyme.lines)
    for move in moves:
        names, angles, times, absolute = move["args"]
        assert absolute is True and set(names) <= set(JOINT_LIMITS)
        for joint, keys, stamps in zip(names, angles, times, strict=True):
            low, high = JOINT_LIMITS[joint]
            assert all(low - TOL <= a <= high + TOL for a in keys)
            assert stamps == sorted(stamps) and stamps[0] > 0
    # Autonomous life off during the session, and left off at the end (in "solitary" the
    # robot would move by itself with nobody watching).
    life = [c["args"] for c in fake.calls("ALAutonomousLife.setState")]
    assert life == [["disabled"]]
    # Shutting down: the motion is cut first (the disconnect kills it again itself, awaited,
    # so that no cut fired earlier lands on the rest), then the page hidden, the robot put at
    # rest.
    calls = [f"{c['service']}.{c['method']}" for c in fake.calls()]
    ending = ("ALTabletService.hideWebview", "ALMotion.rest")
    assert [c for c in calls if c in ending][-2:] == list(ending)
    last_kill = len(calls) - 1 - calls[::-1].index("ALMotion.killAll")
    assert last_kill < calls.index("ALMotion.rest", last_kill), "cut before the rest"


@pytest.mark.parametrize("rhyme_id", ["jack-be-nimble", "tourne-petit-moulin"])
def test_a_rhyme_of_movements_plays_on_the_robot_every_call_within_limits(
    fake: FakeNaoqi, rhyme_id: str
) -> None:
    """Two rhymes of the repertoire (whole-body movements in English, arm movements in
    French) played whole on Pepper over qi: each line's gesture within the joint limits
    and, eased, under the speed cap."""
    library = load_library(RHYMES_DIR)
    rhyme = library.rhyme(rhyme_id)

    async def main() -> None:
        async with Game(fake, library, rhyme_id) as game:
            await game.session.start()
            await game.until(lambda: game.session.status == "ended", 90.0)
            records = game.trials.list(game.session.session_id)
            assert [r.pose_id for r in records] == [line.pose for line in rhyme.lines]

    asyncio.run(main())
    said = [c["args"][0] for c in fake.calls("ALTextToSpeech.say")]
    for line in rhyme.lines:
        assert any(line.words in s for s in said), line.words
    moves = fake.calls("ALMotion.angleInterpolation")
    assert len(moves) >= len(rhyme.lines)
    for move in moves:
        names, angles, times, _ = move["args"]
        for joint, keys, stamps in zip(names, angles, times, strict=True):
            low, high = JOINT_LIMITS[joint]
            assert all(low - TOL <= a <= high + TOL for a in keys), (rhyme_id, joint)
            here, t0 = None, 0.0
            for angle, t in zip(keys, stamps, strict=True):
                if here is not None:
                    peak = PEAK_TO_MEAN * abs(angle - here) / (t - t0)
                    assert peak <= speed_cap(joint) * (1 + 1e-3), (rhyme_id, joint, peak)
                here, t0 = angle, t


def test_losing_the_robot_pauses_within_a_second_and_the_session_goes_on_when_resumed(
    fake: FakeNaoqi, tmp_path: Path
) -> None:
    library = short_library(tmp_path)
    rhyme = library.rhyme("short")

    async def main() -> None:
        async with Game(fake, library, "short") as game:
            session = game.session
            await session.start()
            await game.until(lambda: session.line_index >= 1, 30.0)
            fake.kill()
            paused_after = await game.until(
                lambda: "robot" in session.snapshot().payload()["paused_reasons"], 5.0
            )
            assert paused_after < 1.0
            assert session.status == "paused"
            assert not session.snapshot().payload()["robot_connected"]
            line_when_lost = session.line_index
            records_when_lost = len(game.trials.list(session.session_id))

            await asyncio.to_thread(fake.restart)
            await game.until(
                lambda: session.snapshot().payload()["paused_reasons"] == ["therapist"], 20.0
            )
            assert session.snapshot().payload()["robot_connected"]
            assert session.status == "paused"  # back, but nothing plays before the therapist
            await session.resume()
            assert session.line_index == line_when_lost  # where it stopped
            await game.until(lambda: session.status == "ended", 45.0)
            records = game.trials.list(session.session_id)
            assert len(records) >= records_when_lost
            assert [r.line_index for r in records] == list(range(len(rhyme.lines)))
            assert len({r.index for r in records}) == len(records)

    asyncio.run(main())
    # The restarted robot was woken and quieted again, and saw the rest of the rhyme.
    assert fake.calls("ALMotion.wakeUp")
    said = [c["args"][0] for c in fake.calls("ALTextToSpeech.say")]
    assert any(rhyme.lines[-1].words in s for s in said)
