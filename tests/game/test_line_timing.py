"""The robot's gesture timed to the line's words, as a session plays it (virtual time).

A movement reaches its first posture, then the words are sung over its cycles, which go on
at their written pace for as long as the words; a static pose's reach is slowed to end
with its words (at most twice slower), then held.
"""

from __future__ import annotations

from typing import Any

import pytest

from server.events import Publish
from server.game.session.script import MODEL_HOLD_S
from server.library.gestures import Gesture, Keyframe
from server.library.loading import load_library
from server.library.timing import MAX_SLOWER, cycle_length, speech_duration_s, timed_to_words
from server.paths import RHYMES_DIR
from server.robot.backends.sim.robot import SimulatedRobot
from tests.game.harness import Harness, play

LIBRARY = load_library(RHYMES_DIR)


def first_demonstration(rhyme_id: str) -> tuple[list[tuple[float, dict[str, Any]]], str]:
    """The robot's actions, on the session's clock, from the first line's gesture to its
    rest, and the line's words."""
    stamped: list[tuple[float, dict[str, Any]]] = []
    harness: list[Harness] = []

    def make_robot(publish: Publish) -> SimulatedRobot:
        def stamp(topic: str, payload: dict[str, Any]) -> None:
            if topic == "robot" and harness:
                stamped.append((harness[0].loop.time(), payload))
            publish(topic, payload)

        return SimulatedRobot(stamp, time_scale=0.0)

    async def scenario(h: Harness) -> None:
        harness.append(h)
        await h.start_until("respond", 0)

    play(scenario, make_robot=make_robot, rhyme_id=rhyme_id)
    start = next(i for i, (_, e) in enumerate(stamped) if e["action"] == "gesture")
    end = next(i for i, (_, e) in enumerate(stamped) if i > start and e["action"] == "rest")
    return stamped[start : end + 1], LIBRARY.rhymes[rhyme_id].lines[0].words


def last_keyframe_s(event: dict[str, Any]) -> float:
    return float(event["gesture"]["keyframes"][-1]["t"])


def test_a_clap_goes_on_at_its_own_pace_under_the_whole_line() -> None:
    actions, words = first_demonstration("pat-a-cake")  # "Pat-a-cake, pat-a-cake, ..."
    (t0, gesture), (t_said, said) = actions[0], actions[1]
    written = LIBRARY.poses["clap"].gesture
    reach = written.keyframes[0].t
    assert said["action"] == "speak" and said["text"] == words
    assert t_said - t0 == pytest.approx(reach, abs=0.05), "the words begin once the hands are up"
    words_s = speech_duration_s(words)
    assert words_s > written.duration_s - reach, "the line is longer than the clap as written"
    assert last_keyframe_s(gesture) >= reach + words_s, "the clapping lasts the whole line"
    times = [kf["t"] for kf in gesture["gesture"]["keyframes"]]
    steps = {round(b - a, 6) for a, b in zip(times, times[1:], strict=False)}
    written_times = [kf.t for kf in written.keyframes]
    assert steps == {
        round(b - a, 6) for a, b in zip(written_times, written_times[1:], strict=False)
    }
    t_rest = actions[-1][0]
    assert t_rest - t0 >= last_keyframe_s(gesture) + MODEL_HOLD_S - 0.05


def test_a_static_reach_ends_with_its_words_and_no_slower_than_twice() -> None:
    actions, words = first_demonstration("grand-old-duke")  # hands on hips, a long line
    (t0, gesture), (t_said, said) = actions[0], actions[1]
    written = LIBRARY.poses["hands_on_hips"].gesture
    assert said["action"] == "speak" and t_said == pytest.approx(t0, abs=0.05)
    expected = min(speech_duration_s(words), MAX_SLOWER * written.duration_s)
    assert expected > written.duration_s
    assert last_keyframe_s(gesture) == pytest.approx(expected)
    assert gesture["gesture"]["keyframes"][-1]["angles"] == written.keyframes[-1].angles


def test_a_short_line_leaves_the_gesture_as_written() -> None:
    clap = LIBRARY.poses["clap"].gesture
    timed = timed_to_words(clap, 0.5)
    assert timed.gesture == clap and timed.words_at_s == clap.keyframes[0].t
    bow = LIBRARY.poses["bow"].gesture  # not a cycle: played whole, never sped up
    assert timed_to_words(bow, 1.0).gesture == bow


def test_a_gesture_that_does_not_repeat_is_no_cycle() -> None:
    up = {"LShoulderPitch": 0.6}
    down = {"LShoulderPitch": 1.2}
    there_and_back = Gesture(keyframes=[Keyframe(t=1.0, angles=up), Keyframe(t=2.0, angles=down)])
    assert cycle_length(there_and_back) is None
    uneven = Gesture(  # the same postures, but the second beat slower: not one cycle
        keyframes=[
            Keyframe(t=1.0, angles=up),
            Keyframe(t=2.0, angles=down),
            Keyframe(t=3.0, angles=up),
            Keyframe(t=5.0, angles=down),
        ]
    )
    assert cycle_length(uneven) is None
    assert cycle_length(LIBRARY.poses["swim"].gesture) == 3
