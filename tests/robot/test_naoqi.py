"""The NAOqi backend against a fake Pepper speaking the real qi protocol in another process."""

from __future__ import annotations

import threading
import time
from pathlib import Path
from typing import Any

import pytest

pytest.importorskip("qi", reason="the qi package (pip install 'comptine[naoqi]') is not installed")
# Each test talks to a fake Pepper in a process of its own (`make test-quick` leaves them out).
pytestmark = pytest.mark.qi_process

from server.devices.errors import RobotError  # noqa: E402
from server.devices.pepper.net import check_naoqi_url  # noqa: E402
from server.library.gestures import Gesture, Keyframe  # noqa: E402
from server.library.loading import load_library  # noqa: E402
from server.library.poses import Pose  # noqa: E402
from server.paths import RHYMES_DIR  # noqa: E402
from server.robot.backends.base import ReachedOverNaoqi, Robot  # noqa: E402
from server.robot.backends.naoqi.robot import NaoqiRobot  # noqa: E402
from server.robot.backends.registry import make_robot  # noqa: E402
from server.robot.worker import RobotWorker  # noqa: E402
from server.safety.envelope import (  # noqa: E402
    JOINT_LIMITS,
    NEUTRAL_POSTURE,
    PEAK_TO_MEAN,
    speed_cap,
)
from tests.robot.fakenaoqi import FakeNaoqi, robot_for  # noqa: E402
from tests.robot.gestures import hands_up  # noqa: E402

TOL = 1e-4  # qi.Float is 32-bit


def names_of(calls: list[dict[str, Any]]) -> list[str]:
    return [f"{c['service']}.{c['method']}" for c in calls]


def test_connecting_quiets_autonomous_life_wakes_up_and_shows_the_tablet(fake: FakeNaoqi) -> None:
    robot = robot_for(fake)
    assert isinstance(robot, Robot)
    robot.connect()
    assert robot.is_connected
    sequence = names_of(fake.calls())
    # Pepper's own movements off first (that moves nothing), then its life disabled.
    quiet = ["ALAutonomousLife.setAutonomousAbilityEnabled"] * 4
    assert sequence[:4] == quiet
    assert {
        tuple(c["args"]) for c in fake.calls("ALAutonomousLife.setAutonomousAbilityEnabled")
    } == {
        ("BasicAwareness", False),
        ("BackgroundMovement", False),
        ("ListeningMovement", False),
        ("SpeakingMovement", False),
    }
    assert sequence[4:8] == [
        "ALAutonomousLife.getState",
        "ALAutonomousLife.setState",
        "ALMotion.wakeUp",
        "ALMotion.setStiffnesses",
    ]
    assert fake.calls("ALAutonomousLife.setState")[0]["args"] == ["disabled"]
    assert fake.calls("ALMotion.setStiffnesses")[0]["args"][0] == ["Head", "LArm", "RArm"]
    neutral = fake.calls("ALMotion.angleInterpolation")[0]["args"]
    assert dict(zip(neutral[0], (a[-1] for a in neutral[1]), strict=True)) == pytest.approx(
        NEUTRAL_POSTURE, abs=TOL
    )
    # Seen from a robot on loopback, this machine is 127.0.0.1; the page is the tablet's.
    assert fake.calls("ALTabletService.showWebview")[0]["args"] == ["http://127.0.0.1:8123/tablet"]

    fake.clear()
    robot.disconnect()
    assert not robot.is_connected
    assert names_of(fake.calls()) == [
        # The cut first, awaited: nothing fired earlier lands on the rest.
        "ALMotion.killAll",
        "ALTextToSpeech.stopAll",
        "ALAudioPlayer.stopAll",
        "ALTabletService.hideWebview",
        "ALAudioPlayer.stopAll",
        "ALMotion.rest",
    ]  # and its life left disabled: in "solitary" it would move by itself, nobody watching


def test_the_setting_gives_pepper_its_own_life_back_on_disconnect(fake: FakeNaoqi) -> None:
    robot = robot_for(fake, restore_life=True)
    robot.connect()
    fake.clear()
    robot.disconnect()
    names = names_of(fake.calls())
    rest = names.index("ALMotion.rest")
    assert names[rest + 1 :] == [
        *["ALAutonomousLife.setAutonomousAbilityEnabled"] * 4,
        "ALAutonomousLife.setState",
    ], "at rest first, then its own life back"
    back = fake.calls("ALAutonomousLife.setAutonomousAbilityEnabled")
    assert all(c["args"][1] for c in back) and len(back) == 4
    assert fake.calls("ALAutonomousLife.setState")[-1]["args"] == ["solitary"]  # as it was


def test_a_gesture_starts_at_once_within_limits_and_slower_when_asked(
    fake: FakeNaoqi, pepper: NaoqiRobot
) -> None:
    fake.clear()
    started = time.monotonic()
    pepper.perform_gesture(hands_up(), 0.5)
    # It returns long before the motion (3.2 s) ends; the bound leaves a loaded machine slack.
    assert time.monotonic() - started < 1.6
    call = fake.wait_call("ALMotion.angleInterpolation")[0]
    names, angles, times, absolute = call["args"]
    assert names == hands_up().names and absolute is True
    assert times[0] == pytest.approx([2 * 1.6], abs=TOL)  # speed 0.5: twice as long
    for joint, keys in zip(names, angles, strict=True):
        low, high = JOINT_LIMITS[joint]
        assert all(low - TOL <= a <= high + TOL for a in keys)
    assert angles[names.index("LShoulderPitch")] == pytest.approx([-1.5], abs=TOL)


MOVEMENTS = [p for p in load_library(RHYMES_DIR).poses.values() if p.kind == "movement"]


@pytest.mark.parametrize("pose", MOVEMENTS, ids=[p.id for p in MOVEMENTS])
def test_every_movement_reaches_pepper_within_its_limits_and_speed_cap(
    fake: FakeNaoqi, pepper: NaoqiRobot, pose: Pose
) -> None:
    fake.clear()
    pepper.perform_gesture(pose.gesture, 1.0)
    names, angles, times, _ = fake.wait_call("ALMotion.angleInterpolation")[0]["args"]
    assert len(times[0]) == len(pose.gesture.keyframes), "every keyframe sent"
    for joint, keys, stamps in zip(names, angles, times, strict=True):
        low, high = JOINT_LIMITS[joint]
        assert all(low - TOL <= a <= high + TOL for a in keys), f"{pose.id}: {joint}"
        here, t0 = NEUTRAL_POSTURE[joint], 0.0
        for angle, t in zip(keys, stamps, strict=True):
            peak = PEAK_TO_MEAN * abs(angle - here) / (t - t0)
            assert peak <= speed_cap(joint) * (1 + 1e-3), f"{pose.id}: {joint} at {peak:.2f}/s"
            here, t0 = angle, t


def test_an_out_of_limits_or_too_fast_gesture_is_clamped_and_stretched(
    fake: FakeNaoqi, pepper: NaoqiRobot
) -> None:
    wild = Gesture.model_construct(
        keyframes=[Keyframe.model_construct(t=0.2, angles={"LShoulderPitch": -3.0, "LHand": 1.4})]
    )
    fake.clear()
    pepper.perform_gesture(wild, 1.0)
    names, angles, times, _ = fake.wait_call("ALMotion.angleInterpolation")[0]["args"]
    assert [a[0] for a in angles] == pytest.approx([-2.0857, 1.0], abs=TOL)
    swing = 1.55 + 2.0857  # from the neutral posture; the eased peak is 1.5x the mean
    assert times[0][0] == pytest.approx(1.5 * swing / speed_cap("LShoulderPitch"), abs=1e-3)


def test_speech_uses_the_rhyme_language_and_blocks_while_speaking(
    fake: FakeNaoqi, pepper: NaoqiRobot
) -> None:
    fake.clear()
    pepper.speak("Bonjour Léo !", "fr")
    pepper.speak("Encore ?", "fr")
    pepper.speak("Hello!", "en")
    assert names_of(fake.calls()) == [
        "ALTextToSpeech.setLanguage",
        "ALTextToSpeech.say",
        "ALTextToSpeech.say",
        "ALTextToSpeech.setLanguage",
        "ALTextToSpeech.say",
    ]
    assert [c["args"][0] for c in fake.calls("ALTextToSpeech.setLanguage")] == ["French", "English"]
    assert fake.calls("ALTextToSpeech.say")[0]["args"] == ["Bonjour Léo !"]


def test_line_audio_streams_from_the_server_and_stops_at_the_span_end(
    fake: FakeNaoqi, pepper: NaoqiRobot
) -> None:
    fake.clear()
    started = time.monotonic()
    pepper.play_audio(Path("rhymes/mains-en-lair/chanson 1.ogg"), None, 0.2)
    assert time.monotonic() - started < 0.45  # cut at 0.2 s; the fake stream lasts 0.5 s
    assert fake.calls("ALAudioPlayer.playWebStream")[0]["args"] == pytest.approx(
        ["http://127.0.0.1:8123/rhymes/mains-en-lair/chanson%201.ogg", 1.0, 0.0]
    )
    assert fake.calls("ALAudioPlayer.stopAll")
    with pytest.raises(RobotError, match="cannot start mid-song"):
        pepper.play_audio(Path("rhymes/mains-en-lair/song.ogg"), 3.0, 5.0)


def test_line_audio_plays_from_the_robot_copy_when_there_is_one(fake: FakeNaoqi) -> None:
    robot = robot_for(fake, robot_audio_dir="/home/nao/comptine/")
    robot.connect()
    try:
        robot.play_audio(Path("rhymes/mains-en-lair/song.ogg"), 3.0, None)
        assert fake.calls("ALAudioPlayer.playFileFromPosition")[0]["args"] == pytest.approx(
            ["/home/nao/comptine/mains-en-lair/song.ogg", 3.0, 1.0, 0.0]
        )
    finally:
        robot.disconnect()


def test_a_robot_answering_with_errors_raises_a_sentence_and_stays_connected(
    fake: FakeNaoqi, pepper: NaoqiRobot
) -> None:
    fake.fail("ALMotion.angleInterpolation", "motion refused: the robot is charging")
    with pytest.raises(RobotError, match="angleInterpolation failed: .*the robot is charging"):
        pepper.perform_gesture(hands_up(), 1.0)
    with pytest.raises(RobotError, match="German is not installed"):
        pepper.speak("Hallo", "de")
    fake.fail("ALTabletService.showWebview", "no tablet")
    with pytest.raises(RobotError, match="no tablet"):
        pepper.show_on_tablet("http://x/tablet")
    assert pepper.is_connected
    fake.fail("ALMotion.angleInterpolation", "")
    pepper.perform_gesture(hands_up(), 1.0)


def test_emergency_stop_reaches_the_robot_at_once_even_during_speech() -> None:
    slow = FakeNaoqi(speech_scale=1.0)
    slow.start()
    robot = robot_for(slow)
    worker = RobotWorker(robot)
    try:
        robot.connect()
        robot.perform_gesture(hands_up(), 0.5)
        errors: list[Exception] = []

        def talk() -> None:
            try:
                robot.speak("Une longue phrase que le robot dit très lentement." * 3, "fr")
            except RobotError as exc:
                errors.append(exc)

        speaker = threading.Thread(target=talk)
        speaker.start()
        slow.wait_call("ALTextToSpeech.say")
        sent = time.time()
        worker.emergency_stop()  # the worker is not even running: stop never queues
        kill = slow.wait_call("ALMotion.killAll")[0]["t"]
        hush = slow.wait_call("ALTextToSpeech.stopAll")[0]["t"]
        speaker.join(5.0)
        assert not speaker.is_alive()
        assert kill - sent < 0.2 and hush - sent < 0.2
        assert slow.calls("ALAudioPlayer.stopAll")
        assert robot.is_connected
    finally:
        robot.disconnect()
        slow.close()


def test_a_touch_on_the_head_is_reported(fake: FakeNaoqi, pepper: NaoqiRobot) -> None:
    touched: list[str] = []
    pepper.add_touch_listener(touched.append)
    fake.set_data("MiddleTactilTouched", 1.0)
    end = time.monotonic() + 5.0
    while not touched and time.monotonic() < end:
        time.sleep(0.02)
    assert touched == ["MiddleTactilTouched"]
    time.sleep(0.3)
    assert touched == ["MiddleTactilTouched"]  # held: one touch, not one per poll
    fake.set_data("MiddleTactilTouched", 0.0)


def test_a_vanished_robot_is_noticed_within_a_second_and_reconnects(fake: FakeNaoqi) -> None:
    robot = robot_for(fake)
    robot.connect()
    try:
        fake.kill()
        lost = time.monotonic()
        while robot.is_connected and time.monotonic() - lost < 5.0:
            time.sleep(0.01)
        assert time.monotonic() - lost < 1.0
        with pytest.raises(RobotError, match="not connected"):
            robot.speak("Allô ?", "fr")
        with pytest.raises(RobotError):
            robot.connect()  # nobody there yet
        fake.restart()
        robot.connect()
        assert robot.is_connected
        # After a NAOqi restart, life is the robot's default again: quieted again.
        assert fake.calls("ALAutonomousLife.setState")[0]["args"] == ["disabled"]
    finally:
        robot.disconnect()


def test_a_silent_robot_is_lost_by_the_heartbeat(fake: FakeNaoqi) -> None:
    robot = robot_for(fake, heartbeat_timeout_s=0.5)
    robot.connect()
    try:
        fake.pause()  # Wi-Fi gone: the connection stays open, nothing answers
        frozen = time.monotonic()
        while robot.is_connected and time.monotonic() - frozen < 5.0:
            time.sleep(0.01)
        assert time.monotonic() - frozen < 2.0
    finally:
        fake.unpause()
        robot.disconnect()


def test_the_factory_builds_the_naoqi_backend_without_connecting(fake: FakeNaoqi) -> None:
    from pydantic import SecretStr

    from server.events import null_publish
    from server.robot.backends.naoqi.config import NaoqiRobotConfig

    config = NaoqiRobotConfig(url=fake.url, user="nao", password=SecretStr("secret"))
    robot = make_robot(config, null_publish, server_port=8000)
    assert isinstance(robot, NaoqiRobot) and not robot.is_connected
    # What the services hand to the robot's camera: the capability, checked once at wiring.
    assert isinstance(robot, ReachedOverNaoqi)
    target = robot.target
    assert target.url == fake.url and target.user == "nao"
    assert "secret" not in repr(target)
    assert not isinstance(make_robot("sim", null_publish), ReachedOverNaoqi)
    assert fake.calls() == []
    with pytest.raises(ValueError, match="not a NAOqi address"):
        make_robot(NaoqiRobotConfig(url="http://pepper.local"), null_publish)


def test_naoqi_urls_get_their_usual_port() -> None:
    assert check_naoqi_url("192.168.1.10") == "tcp://192.168.1.10:9559"
    assert check_naoqi_url("tcps://192.168.1.10") == "tcps://192.168.1.10:9503"
    assert check_naoqi_url("tcp://10.0.0.7:9559") == "tcp://10.0.0.7:9559"
    with pytest.raises(ValueError, match="tcps://IP:9503"):
        check_naoqi_url("tcp://10.0.0.7:port")


def test_the_tablet_opens_the_page_paired(fake: FakeNaoqi) -> None:
    robot = robot_for(fake, tablet_token="s3cret-token")
    robot.connect()
    try:
        shown = fake.calls("ALTabletService.showWebview")[0]["args"]
        assert shown == ["http://127.0.0.1:8123/tablet?pair=s3cret-token"]
    finally:
        robot.disconnect()
