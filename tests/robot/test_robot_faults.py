"""A Pepper that dies inside a blocking call (or while idle) and comes back on the same port.

The fake robot process exits a chosen time into a call (``say``, ``angleInterpolation``, an
audio stream) or while nothing runs, and is restarted after a short delay (1 s) or a long one
(5 s: ten times the 0.5 s reconnection back-off cap and over twice the 2 s heartbeat
timeout, so the worker fails several reconnections first; the issue's 30 s would only repeat
those). Robot level: the call in progress raises within a bounded time, the worker
reconnects and the next call plays. Session level (the current engine through
``SessionManager``): the session pauses, is resumed and completes with every line recorded
exactly once.
"""

from __future__ import annotations

import asyncio
import time
from collections.abc import Awaitable, Callable, Iterator
from pathlib import Path

import pytest

pytest.importorskip("qi", reason="the qi package (pip install 'comptine[naoqi]') is not installed")
# Each test talks to a fake Pepper in a process of its own (`make test-quick` leaves them out).
pytestmark = pytest.mark.qi_process

from server.library.loading import RhymeLibrary, load_library  # noqa: E402
from server.robot.worker import RobotCallError, RobotWorker  # noqa: E402
from tests.robot.fakenaoqi import FakeNaoqi, robot_for  # noqa: E402
from tests.robot.gestures import hands_up  # noqa: E402
from tests.robot.test_naoqi_session import Game, short_library  # noqa: E402

SHORT_S, LONG_S = 1.0, 5.0
HEARTBEAT_S = 2.0
# Liveness bound for a call cut by the robot's death (not a speed goal): the heartbeat
# timeout and a loaded CI machine's slack.
BOUND_S = HEARTBEAT_S + 5.0
LONG = "Une longue phrase que le robot dit lentement, mot après mot, pour les enfants."
SONG = Path("rhymes/hands-up/song.ogg")


FAKE_SPEECH_SCALE = 1.0  # the fake speaks at the real pace: speech long enough to be cut


async def until(condition: Callable[[], bool], within: float, what: str) -> None:
    end = time.monotonic() + within
    while not condition():
        if time.monotonic() > end:
            raise AssertionError(f"timed out waiting for {what}")
        await asyncio.sleep(0.02)


Arm = Callable[[], None]
Blocking = Callable[[RobotWorker, Arm], Awaitable[None]]


async def say_long(worker: RobotWorker, arm: Arm) -> None:
    arm()
    await worker.speak(LONG, "fr")


async def gesture_then_say(worker: RobotWorker, arm: Arm) -> None:
    # The case: a gesture starts (and returns at once), the line is said meanwhile.
    arm()
    await worker.perform_gesture(hands_up(), 0.5)
    await worker.speak(LONG, "fr")


async def rest(worker: RobotWorker, arm: Arm) -> None:
    await worker.perform_gesture(hands_up(), 1.0)
    await asyncio.sleep(2.0)  # arms up: the way back down blocks for its duration
    arm()
    await worker.rest()


async def stream_song(worker: RobotWorker, arm: Arm) -> None:
    arm()
    await worker.play_audio(SONG, None, None)


CASES: dict[str, tuple[str, float, Blocking]] = {
    "say": ("ALTextToSpeech.say", 0.5, say_long),
    "gesture-during-say": ("ALMotion.angleInterpolation", 0.23, gesture_then_say),
    "rest": ("ALMotion.angleInterpolation", 0.3, rest),
    "audio": ("ALAudioPlayer.playWebStream", 0.2, stream_song),
}


def run_worker(
    fake: FakeNaoqi, scenario: Callable[[RobotWorker, list[bool]], Awaitable[None]]
) -> None:
    robot = robot_for(fake, heartbeat_timeout_s=HEARTBEAT_S)

    async def main() -> None:
        worker = RobotWorker(robot, poll_s=0.1, reconnect_max_s=0.5)
        changes: list[bool] = []
        worker.add_connection_listener(changes.append)
        worker.start()
        try:
            await until(lambda: worker.is_connected, 20.0, "the first connection")
            await scenario(worker, changes)
        finally:
            await asyncio.to_thread(worker.stop, 30.0)

    asyncio.run(main())


async def comes_back(fake: FakeNaoqi, worker: RobotWorker, delay_s: float) -> None:
    """Restart the dead robot after ``delay_s``; the worker reconnects and plays again."""
    await until(lambda: not worker.is_connected, BOUND_S, "the loss to be noticed")
    await asyncio.sleep(delay_s)
    await asyncio.to_thread(fake.restart)
    await until(lambda: worker.is_connected, 30.0, "the reconnection")
    await worker.speak("Encore ?", "fr")
    assert fake.calls("ALTextToSpeech.say")[-1]["args"] == ["Encore ?"]


@pytest.mark.parametrize(
    ("case", "delay_s"),
    [(c, SHORT_S) for c in CASES] + [("say", LONG_S), ("gesture-during-say", LONG_S)],
)
def test_a_robot_dying_inside_a_blocking_call_cuts_it_and_the_worker_carries_on(
    fake: FakeNaoqi, case: str, delay_s: float
) -> None:
    method, after_s, blocking = CASES[case]

    async def scenario(worker: RobotWorker, changes: list[bool]) -> None:
        with pytest.raises(RobotCallError, match="lost the robot|not connected|failed"):
            arm = lambda: fake.vanish_during(method, after_s)  # noqa: E731
            # A bounded wait: a call stuck after the robot died fails the test.
            await asyncio.wait_for(blocking(worker, arm), BOUND_S + 5.0)
        await asyncio.to_thread(fake.wait_dead)
        await comes_back(fake, worker, delay_s)
        assert changes == [True, False, True]

    run_worker(fake, scenario)


@pytest.mark.parametrize("delay_s", [SHORT_S, LONG_S])
def test_a_robot_dying_while_idle_is_noticed_and_reconnected(
    fake: FakeNaoqi, delay_s: float
) -> None:
    async def scenario(worker: RobotWorker, changes: list[bool]) -> None:
        fake.vanish_in(0.1)
        await asyncio.to_thread(fake.wait_dead)
        await comes_back(fake, worker, delay_s)
        assert changes == [True, False, True]

    run_worker(fake, scenario)


def test_a_robot_gone_silent_mid_sentence_is_cut_by_the_heartbeat(fake: FakeNaoqi) -> None:
    # Wi-Fi gone: nothing closes the connection, nothing answers; later the robot reboots.
    async def scenario(worker: RobotWorker, changes: list[bool]) -> None:
        speech = asyncio.ensure_future(worker.speak(LONG, "fr"))
        await asyncio.to_thread(fake.wait_call, "ALTextToSpeech.say")
        fake.pause()
        with pytest.raises(RobotCallError, match="lost the robot"):
            await asyncio.wait_for(speech, BOUND_S + 5.0)
        fake.kill()
        await comes_back(fake, worker, SHORT_S)
        assert changes[:2] == [True, False] and changes[-1] is True

    run_worker(fake, scenario)


# ----- whole sessions, on the current engine -----

AUDIO_RHYME = """\
title: Sung
language: en
source: a test rhyme
intro: "Hello {name}!"
outro: "Bye {name}!"
lines:
  - {words: Hands up high, pose: hands_up, audio: {file: audio/one.ogg}}
  - {words: Hands on your head, pose: hands_on_head, audio: {file: audio/two.ogg}}
  - {words: Arms out in front, pose: arms_forward, audio: {file: audio/three.ogg}}
"""


def sung_library(tmp: Path) -> RhymeLibrary:
    """The short rhyme, and "sung": three lines whose audio is in a subfolder."""
    short_library(tmp)
    folder = tmp / "sung"
    (folder / "audio").mkdir(parents=True)
    (folder / "rhyme.yaml").write_text(AUDIO_RHYME, encoding="utf-8")
    for name in ("one", "two", "three"):
        (folder / "audio" / f"{name}.ogg").write_bytes(b"OggS")
    library = load_library(tmp)
    assert not library.errors, library.errors
    return library


@pytest.fixture
def quick_fake() -> Iterator[FakeNaoqi]:
    """Speech at 0.3x: the shortest line still lasts longer than the kill points below."""
    robot = FakeNaoqi(speech_scale=0.3)
    robot.start()
    try:
        yield robot
    finally:
        robot.close()


SESSION_CASES: dict[str, tuple[str, str, float]] = {
    # case: (rhyme, what the robot dies in, seconds into it); "" = while idle
    "say": ("short", "ALTextToSpeech.say", 0.1),
    "gesture-during-say": ("short", "ALMotion.angleInterpolation", 0.23),
    "audio": ("sung", "ALAudioPlayer.playWebStream", 0.2),
    "response-window": ("short", "", 0.0),
}


@pytest.mark.parametrize(
    ("case", "delay_s"),
    [(c, SHORT_S) for c in SESSION_CASES] + [("gesture-during-say", LONG_S)],
)
def test_a_session_survives_the_robot_dying_and_completes_every_line_once(
    quick_fake: FakeNaoqi, tmp_path: Path, case: str, delay_s: float
) -> None:
    fake = quick_fake
    rhyme_id, method, after_s = SESSION_CASES[case]
    library = sung_library(tmp_path)
    rhyme = library.rhyme(rhyme_id)

    async def main() -> None:
        async with Game(fake, library, rhyme_id) as game:
            session = game.session
            await session.start()
            # Armed once line 1 waits for the child: it dies in line 2's demonstration.
            await game.until(lambda: session.snapshot().payload()["phase"] == "respond", 30.0)
            if method:
                fake.vanish_during(method, after_s)
            else:
                await game.until(lambda: session.line_index >= 1, 30.0)
                await game.until(lambda: session.snapshot().payload()["phase"] == "respond", 30.0)
                fake.vanish_in(0.05)
            await asyncio.to_thread(fake.wait_dead)
            await game.until(
                lambda: "robot" in session.snapshot().payload()["paused_reasons"], BOUND_S
            )
            await asyncio.sleep(delay_s)
            await asyncio.to_thread(fake.restart)
            # Back: the session waits for the therapist, who resumes it.
            await game.until(
                lambda: session.snapshot().payload()["paused_reasons"] == ["therapist"], 30.0
            )
            await session.resume()
            await game.until(lambda: session.status == "ended", 60.0)
            records = game.trials.list(session.session_id)
            assert [r.line_index for r in records] == list(range(len(rhyme.lines)))
            assert [r.index for r in records] == list(range(len(records)))

    asyncio.run(main())
    # The restarted robot played the rest of the rhyme.
    if rhyme_id == "short":
        said = [c["args"][0] for c in fake.calls("ALTextToSpeech.say")]
        assert any(rhyme.lines[-1].words in s for s in said)
    else:
        played = [c["args"][0] for c in fake.calls("ALAudioPlayer.playWebStream")]
        assert any(p.endswith("/rhymes/sung/audio/three.ogg") for p in played)
