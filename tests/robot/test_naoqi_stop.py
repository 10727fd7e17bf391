"""The NAOqi backend's stop, interrupt and motion-free reconnect, against the fake Pepper over qi."""

from __future__ import annotations

import asyncio
import time
from collections.abc import Callable
from contextlib import suppress
from pathlib import Path
from typing import Any

import pytest

pytest.importorskip("qi", reason="the qi package (pip install 'comptine[naoqi]') is not installed")
# Each test talks to a fake Pepper in a process of its own (`make test-quick` leaves them out).
pytestmark = pytest.mark.qi_process

from server.devices.errors import RobotError  # noqa: E402
from server.library.shipped import shipped_poses  # noqa: E402
from server.robot.backends.naoqi.robot import NaoqiRobot  # noqa: E402
from server.robot.backends.sim.robot import SimulatedRobot  # noqa: E402
from server.robot.worker import RobotInterrupted, RobotStopped, RobotWorker  # noqa: E402
from server.safety.stop import LATCH_FILE, StopLatch  # noqa: E402
from tests.robot.fakenaoqi import FakeNaoqi, robot_for, running_fake  # noqa: E402
from tests.robot.gestures import hands_up  # noqa: E402
from tests.robot.workers import running_worker, until  # noqa: E402

LONG = "Une longue phrase que le robot dit très lentement, mot après mot, pour les enfants."
MOVING = {
    "ALMotion.wakeUp",
    "ALMotion.rest",
    "ALMotion.setStiffnesses",
    "ALMotion.angleInterpolation",
    "ALAutonomousLife.setState",
    "ALTextToSpeech.say",
    "ALAudioPlayer.playWebStream",
    "ALAudioPlayer.playFileFromPosition",
}


FAKE_SPEECH_SCALE = 1.0  # the fake speaks at the real pace: speech long enough to be cut


def moving(calls: list[dict[str, Any]]) -> list[str]:
    names = [f"{c['service']}.{c['method']}" for c in calls]
    return [n for n in names if n in MOVING]


def test_the_backend_stop_kills_motion_and_speech_on_pepper(
    fake: FakeNaoqi, pepper: NaoqiRobot
) -> None:
    """Pepper's part of the stop (that it then holds until the release is the contract's:
    tests/robot/contract/test_backends.py)."""
    fake.clear()
    report = pepper.emergency_stop()
    assert report.acknowledged, report.message
    assert fake.calls("ALMotion.killAll") and fake.calls("ALTextToSpeech.stopAll")
    with pytest.raises(RobotError, match="emergency stop"):
        pepper.speak("Encore ?", "fr")
    assert moving(fake.calls()) == []


def test_the_stop_is_sent_when_the_heartbeat_gave_up_and_reported_unanswered(
    fake: FakeNaoqi,
) -> None:
    robot = robot_for(fake, heartbeat_timeout_s=0.5)
    robot.connect()
    try:
        fake.clear()
        fake.pause()  # Wi-Fi gone: the qi session is still open, a motion may still run
        frozen = time.monotonic()
        while robot.is_connected and time.monotonic() - frozen < 5.0:
            time.sleep(0.01)
        assert not robot.is_connected
        report = robot.emergency_stop()
        assert not report.acknowledged
        assert "stop it by hand" in report.message
        fake.unpause()  # what was sent meanwhile arrives
        fake.wait_call("ALMotion.killAll")
        fake.wait_call("ALTextToSpeech.stopAll")
        fake.wait_call("ALAudioPlayer.stopAll")
    finally:
        fake.unpause()
        robot.disconnect()


def test_a_stop_with_no_robot_at_all_is_unacknowledged() -> None:
    robot = robot_for(FakeNaoqi())  # never started, never connected
    report = robot.emergency_stop()
    assert not report.acknowledged and "stop it by hand" in report.message


def test_interrupt_silences_a_blocking_say_and_the_worker_goes_on(fake: FakeNaoqi) -> None:
    robot = robot_for(fake)

    async def main() -> None:
        async with running_worker(robot) as worker:
            speech = asyncio.ensure_future(worker.speak(LONG, "fr"))
            queued = asyncio.ensure_future(worker.perform_gesture(hands_up(), 1.0))
            await asyncio.to_thread(fake.wait_call, "ALTextToSpeech.say")
            fake.clear()
            cut = worker.interrupt()  # the worker thread is blocked in the say meanwhile
            with pytest.raises(RobotInterrupted):
                await asyncio.wait_for(speech, 2.0)  # liveness bound, not a speed goal
            await asyncio.wrap_future(cut)  # the backend's cut, on its own thread, is over
            with pytest.raises(RobotInterrupted):
                await queued
            said = await asyncio.to_thread(fake.ends, "ALTextToSpeech.say")
            assert said and said[-1]["cut"] is True  # stopped early, not said to the end
            hush = fake.calls("ALTextToSpeech.stopAll")
            assert hush and hush[0]["t"] <= said[-1]["t"]
            assert fake.calls("ALMotion.killAll")  # a gesture in progress stops too
            assert not fake.calls("ALMotion.angleInterpolation")  # the queued one never ran
            assert not worker.stop_latched
            await worker.speak("Encore ?", "fr")
            assert fake.calls("ALTextToSpeech.say")[-1]["args"] == ["Encore ?"]

    asyncio.run(main())


def test_a_reconnect_while_stopped_moves_nothing_until_asked_after_release(
    fake: FakeNaoqi,
) -> None:
    robot = robot_for(fake)

    async def main() -> None:
        async with running_worker(robot, reconnect_max_s=0.3) as worker:
            assert worker.emergency_stop().acknowledged
            fake.kill()
            await until(lambda: not worker.is_connected)
            await asyncio.to_thread(fake.restart)
            await until(lambda: worker.is_connected)
            await asyncio.sleep(0.3)
            worker.release_stop()
            await asyncio.sleep(0.3)
            assert moving(fake.calls()) == []  # no wake-up, no life change, no neutral posture
            assert fake.calls("ALTabletService.showWebview")  # the page is shown again
            await worker.perform_gesture(hands_up(), 1.0)  # the next motion wakes it first
            await asyncio.to_thread(fake.wait_call, "ALMotion.angleInterpolation", 10.0, 2)
            sequence = moving(fake.calls())
            assert sequence[:3] == [
                "ALAutonomousLife.setState",
                "ALMotion.wakeUp",
                "ALMotion.setStiffnesses",
            ]
            neutral, gesture = fake.calls("ALMotion.angleInterpolation")[:2]
            assert len(neutral["args"][0]) > len(gesture["args"][0])

    asyncio.run(main())


def test_a_robot_whose_own_life_registers_late_has_it_quieted_before_it_moves() -> None:
    """Connected while NAOqi is still starting (ALAutonomousLife not there yet): the first
    motion looks for it again and disables it before waking, instead of leaving Pepper's
    own movements on for the whole connection."""
    with running_fake(life_after_s=1.5) as fake:
        robot = robot_for(fake)

        async def main() -> None:
            async with running_worker(robot, reconnect_max_s=0.3) as worker:
                assert not fake.calls("ALAutonomousLife.setAutonomousAbilityEnabled")
                await asyncio.sleep(2.0)  # now it is there
                await worker.perform_gesture(hands_up(), 1.0)
                await asyncio.to_thread(fake.wait_call, "ALMotion.angleInterpolation", 10.0, 2)
                sequence = moving(fake.calls())
                assert sequence[:2] == ["ALAutonomousLife.setState", "ALMotion.wakeUp"], sequence
                assert fake.calls("ALAutonomousLife.setAutonomousAbilityEnabled")

        asyncio.run(main())


def test_a_robot_lost_after_a_pause_reconnects(fake: FakeNaoqi) -> None:
    robot = robot_for(fake)

    async def main() -> None:
        async with running_worker(robot, reconnect_max_s=0.3) as worker:
            speech = asyncio.ensure_future(worker.speak(LONG, "fr"))
            await asyncio.to_thread(fake.wait_call, "ALTextToSpeech.say")
            cut = worker.interrupt()  # the pause; nothing is asked of the robot afterwards
            with pytest.raises(RobotInterrupted):
                await speech
            await asyncio.wrap_future(cut)
            fake.kill()
            await until(lambda: not worker.is_connected)
            await asyncio.to_thread(fake.restart)
            await until(lambda: worker.is_connected)
            await asyncio.sleep(0.3)
            # Back, perhaps restarted: reached, not woken (nothing moves by itself) ...
            assert not fake.calls("ALMotion.wakeUp")
            await worker.speak("Encore ?", "fr")
            # ... and the next motion wakes it: the old interrupt does not cut the wake-up.
            await worker.rest()
            assert fake.calls("ALMotion.wakeUp")

    asyncio.run(main())


def rhyme_with_audio_in_a_subfolder(tmp: Path) -> Path:
    folder = tmp / "my-rhyme"
    (folder / "audio").mkdir(parents=True)
    (folder / "rhyme.yaml").write_text("title: Mine\n", encoding="utf-8")
    sound = folder / "audio" / "line 1.ogg"
    sound.write_bytes(b"OggS")
    return sound


def test_line_audio_in_a_subfolder_keeps_its_path_on_pepper(
    fake: FakeNaoqi, pepper: NaoqiRobot, tmp_path: Path
) -> None:
    sound = rhyme_with_audio_in_a_subfolder(tmp_path)
    pepper.play_audio(sound, None, 0.2)
    url = fake.calls("ALAudioPlayer.playWebStream")[0]["args"][0]
    assert url == "http://127.0.0.1:8123/rhymes/my-rhyme/audio/line%201.ogg"
    copy = robot_for(fake, robot_audio_dir="/home/nao/comptine")
    copy.connect()
    try:
        copy.play_audio(sound, 1.0, 1.2)
        where = fake.calls("ALAudioPlayer.playFileFromPosition")[0]["args"][0]
        assert where == "/home/nao/comptine/my-rhyme/audio/line 1.ogg"
    finally:
        copy.disconnect()


def test_the_simulated_robot_serves_subfolder_audio_from_its_rhyme(tmp_path: Path) -> None:
    events: list[dict[str, Any]] = []
    robot = SimulatedRobot(lambda _topic, payload: events.append(payload), time_scale=0.0)
    robot.connect()
    robot.play_audio(rhyme_with_audio_in_a_subfolder(tmp_path), None, 1.0)
    assert events[-1]["url"] == "/rhymes/my-rhyme/audio/line%201.ogg"


def test_a_stopped_worker_refuses_at_once_over_qi(fake: FakeNaoqi) -> None:
    robot = robot_for(fake)

    async def main() -> None:
        async with running_worker(robot) as worker:
            worker.emergency_stop()
            fake.clear()
            with pytest.raises(RobotStopped):
                await worker.speak("Bonjour", "fr")
            with pytest.raises(RobotStopped):
                await worker.rest()
            assert moving(fake.calls()) == []

    asyncio.run(main())


def test_a_server_restarted_while_stopped_comes_back_stopped_and_moves_nothing(
    fake: FakeNaoqi, tmp_path: Path
) -> None:
    latch_file = tmp_path / LATCH_FILE

    async def serve_once(check: Callable[[RobotWorker], Any]) -> None:
        """One server's life: a worker on the latch file, connected to the same Pepper."""
        worker = RobotWorker(
            robot_for(fake), latch=StopLatch(latch_file), poll_s=0.1, reconnect_max_s=0.3
        )
        worker.start()
        try:
            await until(lambda: worker.is_connected)
            await check(worker)
        finally:
            await asyncio.to_thread(worker.stop, 30.0)

    async def first(worker: RobotWorker) -> None:
        await worker.rest()  # awake and standing, as a session leaves it
        assert (await asyncio.wrap_future(worker.stop_now())).acknowledged

    async def second(worker: RobotWorker) -> None:
        mark = len(fake.calls())
        assert worker.stop_latched  # read back before the robot was reached
        await asyncio.sleep(0.5)
        assert fake.calls("ALMotion.killAll")[-1:]  # the stop sent again on connecting
        assert moving(fake.calls()[mark:]) == []  # no wake-up, no posture, no word
        with pytest.raises(RobotStopped):
            await worker.speak("Bonjour !", "fr")
        worker.release_stop()
        await asyncio.sleep(0.5)
        assert moving(fake.calls()[mark:]) == []  # a release alone moves nothing
        await worker.speak("Bonjour !", "fr")  # a session's next call: obeyed again
        assert "ALTextToSpeech.say" in moving(fake.calls()[mark:])

    asyncio.run(serve_once(first))
    assert StopLatch(latch_file).latched
    asyncio.run(serve_once(second))
    assert not StopLatch(latch_file).latched


ABILITIES = ("BasicAwareness", "BackgroundMovement", "ListeningMovement", "SpeakingMovement")


def moves_by_itself(calls: list[dict[str, Any]]) -> list[str]:
    """What the fake Pepper would move by itself after these calls: a Pepper boots in
    "solitary" with its autonomous abilities on (NAOqi's own life), and each stays on until
    switched off."""
    state, on = "solitary", dict.fromkeys(ABILITIES, True)
    for call in calls:
        what = f"{call['service']}.{call['method']}"
        if what == "ALAutonomousLife.setState":
            state = call["args"][0]
        elif what == "ALAutonomousLife.setAutonomousAbilityEnabled":
            on[call["args"][0]] = bool(call["args"][1])
    if state not in ("solitary", "interactive"):
        return []
    return sorted(a for a, enabled in on.items() if enabled)


def test_pepper_s_own_life_is_quiet_from_the_connect_under_the_stop_and_after_the_server(
    fake: FakeNaoqi,
) -> None:
    """A connect that moves nothing still switches Pepper's own movements off; the stop does
    it again; shutting down (stopped or not) never hands the robot back to "solitary"."""
    robot = robot_for(fake)

    async def main() -> None:
        async with running_worker(robot, reconnect_max_s=0.3) as worker:
            assert moves_by_itself(fake.calls()) == []
            assert moving(fake.calls()) == []  # quieting moved nothing
            mark = len(fake.calls())
            assert worker.emergency_stop().acknowledged
            await asyncio.to_thread(
                fake.wait_call, "ALAutonomousLife.setAutonomousAbilityEnabled", 5.0, 8
            )
            switched = fake.calls("ALAutonomousLife.setAutonomousAbilityEnabled")
            assert {c["args"][0] for c in switched if not c["args"][1]} == set(ABILITIES)
            assert len(fake.calls()[mark:]) >= 4  # sent again by the stop
            assert worker.release_stop() == ""
            await worker.perform_gesture(hands_up(), 1.0)  # awake: life disabled by the game

    asyncio.run(main())
    calls = fake.calls()
    assert moves_by_itself(calls) == [], "left to move by itself after the server let it go"
    assert fake.calls("ALMotion.rest"), "at rest once the server let it go"
    assert ["solitary"] not in [c["args"] for c in fake.calls("ALAutonomousLife.setState")]


def test_the_stop_cuts_every_movement_mid_way_on_pepper(fake: FakeNaoqi) -> None:
    """Each movement's gesture, begun on Pepper over qi, is cut where it is by the stop;
    nothing moves after it until the release."""
    robot = robot_for(fake)
    movements = [p for p in shipped_poses().values() if p.kind == "movement"]

    def cut_motion() -> bool:
        ended = fake.ends("ALMotion.angleInterpolation")
        return bool(ended) and ended[-1]["cut"] is True

    async def main() -> None:
        async with running_worker(robot) as worker:
            for pose in movements:
                fake.clear()
                gesture = asyncio.ensure_future(worker.perform_gesture(pose.gesture, 1.0))
                await asyncio.to_thread(fake.wait_call, "ALMotion.angleInterpolation")
                worker.emergency_stop()
                await until(cut_motion, what=f"{pose.id}: the motion cut by the stop")
                with suppress(RobotStopped, RobotInterrupted):
                    await gesture
                fake.clear()
                with pytest.raises(RobotStopped):
                    await worker.perform_gesture(pose.gesture, 1.0)
                assert moving(fake.calls()) == [], pose.id
                # The therapist's own release, before the next movement.
                assert await asyncio.wrap_future(worker.release_now()) == ""

    asyncio.run(main())
