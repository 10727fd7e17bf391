"""The game engine end to end on virtual time: real rhymes, simulated robot, scripted child."""

from __future__ import annotations

import asyncio
from collections.abc import Awaitable, Callable
from typing import Any

import pytest

from server.devices.errors import RobotError
from server.game.session.engine import InvalidAction, SessionSettings
from server.library.gestures import Gesture
from tests.game.harness import Harness, imitate_after, never, play


async def start_and_finish(h: Harness) -> None:
    await h.session.start()
    await h.wait_for(lambda: h.session.status == "ended")


def test_a_child_who_imitates_every_line_gets_eight_independent_successes() -> None:
    h = play(start_and_finish, imitate_after(1.0))
    records = h.records()
    assert [r.outcome for r in records] == ["independent_correct"] * 8
    assert [r.pose_id for r in records] == [line.pose for line in h.session.rhyme.lines]
    assert all(r.prompt_level == 0 for r in records)
    # The pose is first seen 1 s into the window (observations every 0.1 s).
    assert all(r.latency_s is not None and 0.9 <= r.latency_s <= 1.2 for r in records)
    assert all(r.confidence == pytest.approx(0.9) for r in records)
    said = h.robot_said()
    assert said[0].startswith("Bonjour Léo")
    assert "Mains en l'air" in said and "Et on se tait" in said
    assert said[-1].startswith("C'est fini, Léo")
    praises = h.topics("praise")
    assert len(praises) == 8 and all(p["strong"] for p in praises)
    assert all("Léo" in p["text"] for p in praises)
    assert len({p["text"] for p in praises}) > 1, "praise should vary"
    assert all(p["picture_url"] == "/static/pictograms/reward.svg" for p in praises)
    phases = [p["phase"] for p in h.topics("state")]
    for phase in ("intro", "demonstrate", "respond", "praise", "between", "ended"):
        assert phase in phases
    assert h.topics("state")[-1]["status"] == "ended"
    gestures = [p for p in h.topics("robot") if p["action"] == "gesture"]
    assert len(gestures) == 8 and all(g["speed"] == 1.0 for g in gestures)


def test_the_tablet_gets_each_lines_picture_while_it_is_demonstrated() -> None:
    h = play(start_and_finish)
    shown = [p["line"]["picture_url"] for p in h.topics("state") if p["phase"] == "demonstrate"]
    assert shown[0] == "/static/pictograms/hands_up.svg"
    assert shown[-1] == "/static/pictograms/finger_on_lips.svg"


def test_no_response_climbs_the_whole_ladder_then_moves_on() -> None:
    async def scenario(h: Harness) -> None:
        await h.session.start()
        await h.wait_for(lambda: len(h.records()) == 1)
        await h.session.stop()

    h = play(scenario, never)
    (record,) = h.records()
    assert record.outcome == "no_response" and record.prompt_level == 3
    assert record.latency_s is None
    said = h.robot_said()
    assert any(s.startswith("Allez Léo, fais comme moi : Mains en l'air") for s in said)
    assert any("doucement" in s for s in said)
    assert any(s.startswith("On le fait ensemble, Léo") for s in said)
    assert any(s.startswith("Ce n'est pas grave, Léo") for s in said)
    speeds = [p["speed"] for p in h.topics("robot") if p["action"] == "gesture"]
    assert speeds == [1.0, 0.6], "rung 2 demonstrates again, slower"
    alerts = [a["kind"] for a in h.topics("alert")]
    assert "prompt_request" in alerts
    highlighted = {p["prompt_level"] for p in h.topics("state") if p["highlight"]}
    assert highlighted == {2, 3}
    # Four response windows of 8 s: independent + 3 rungs.
    windows = [p for p in h.topics("state") if p["phase"] == "respond" and p["deadline"]]
    assert sorted({p["prompt_level"] for p in windows}) == [0, 1, 2, 3]


def test_a_response_after_the_gestural_prompt_is_prompted_correct() -> None:
    def after_rung_2(state: dict[str, Any], since: float | None) -> str | None:
        if since is not None and state["prompt_level"] >= 2 and since > 0.5:
            return str(state["line"]["pose_id"])
        return "none"

    async def scenario(h: Harness) -> None:
        await h.session.start()
        await h.wait_for(lambda: len(h.records()) == 1)

    h = play(scenario, after_rung_2)
    (record,) = h.records()
    assert record.outcome == "prompted_correct" and record.prompt_level == 2
    assert h.topics("praise")[0]["strong"] is False


def test_a_wrong_pose_held_counts_as_incorrect() -> None:
    def wrong(_state: dict[str, Any], since: float | None) -> str | None:
        return "arms_crossed" if since is not None and since > 1 else "none"

    async def scenario(h: Harness) -> None:
        await h.session.start()
        await h.wait_for(lambda: len(h.records()) == 1)

    h = play(scenario, wrong, prompt_rungs=1)
    (record,) = h.records()
    assert record.outcome == "incorrect" and record.prompt_level == 1
    assert record.response_pose == "arms_crossed"
    # A wrong pose ends the window early: no waiting out the 8 s.
    assert (record.ended_at - record.started_at).total_seconds() < 60


def test_the_ladder_is_bounded_by_the_sessions_setting() -> None:
    async def scenario(h: Harness) -> None:
        await h.session.start()
        await h.wait_for(lambda: len(h.records()) == 2)

    h = play(scenario, never, prompt_rungs=0)
    assert [(r.outcome, r.prompt_level) for r in h.records()] == [("no_response", 0)] * 2
    assert not any("fais comme moi" in s for s in h.robot_said())


def test_a_child_out_of_view_stops_the_clock_and_is_called_back() -> None:
    def leaves_then_returns(state: dict[str, Any], since: float | None) -> str | None:
        if since is None:
            return "none"
        if 0.5 <= since < 6.0:
            return None  # out of view
        return str(state["line"]["pose_id"]) if since >= 7.0 else "none"

    async def scenario(h: Harness) -> None:
        await h.session.start()
        await h.wait_for(lambda: len(h.records()) == 1)

    h = play(scenario, leaves_then_returns)
    record = h.records()[0]
    # 7 s of window time minus ~4.5 s away (1 s grace counts): still independent.
    assert record.outcome == "independent_correct"
    assert record.latency_s is not None and 2.0 < record.latency_s < 3.5
    assert any(s.startswith("Léo, où es-tu") for s in h.robot_said())


def test_a_long_absence_pauses_the_session_and_alerts_the_therapist() -> None:
    gone = {"flag": True}

    def away(state: dict[str, Any], since: float | None) -> str | None:
        if gone["flag"] and since is not None:
            return None
        return str(state["line"]["pose_id"]) if since is not None else "none"

    async def scenario(h: Harness) -> None:
        await h.session.start()
        await h.wait_for(lambda: h.session.status == "paused", 120)
        state = h.session.snapshot().payload()
        assert state["paused_reasons"] == ["absence"]
        assert state["alert"]["kind"] == "absence" and "Léo" in state["alert"]["message"]
        # Out of view, the name only (nothing that moves or sounds beside an adult the
        # camera may not see), at most every 10 s.
        assert state["attention"] == ["name", "name"]
        recalls = [s for s in h.robot_said() if s.startswith("Léo, où es-tu")]
        assert len(recalls) == 2, "called by name, then again 10 s later"
        assert h.records() == [], "the trial is not recorded while paused"
        gone["flag"] = False
        await h.session.resume()
        await h.wait_for(lambda: len(h.records()) == 1)

    h = play(scenario, away)
    assert h.records()[0].outcome == "independent_correct"


async def _refused(*commands: Callable[[], Awaitable[object]], match: str | None = None) -> None:
    """Each of ``commands`` in turn is refused (InvalidAction, saying ``match``)."""
    for command in commands:
        with pytest.raises(InvalidAction, match=match):
            await command()


def test_commands_that_make_no_sense_are_refused() -> None:
    async def scenario(h: Harness) -> None:
        s = h.session
        await _refused(s.skip_line, s.pause, s.resume, s.repeat_line, s.previous_line)
        await _refused(lambda: s.override("incorrect", "therapist"), match="no trial")
        await s.start()
        await _refused(s.start, s.resume)
        await _refused(s.previous_line, match="first line")
        await _refused(lambda: s.override("great", "therapist"), match="unknown outcome")
        await s.stop()
        await _refused(s.stop, s.skip_line)
        await s.emergency_stop()  # never refused

    play(scenario)


def test_pause_and_resume_replay_the_current_rung() -> None:
    async def scenario(h: Harness) -> None:
        await h.start_until("respond", 0)
        await h.session.pause()
        assert h.session.snapshot().payload()["phase"] == "paused"  # at once
        await h.real_wait(lambda: h.topics("robot")[-1]["action"] == "rest")
        gestures = sum(p["action"] == "gesture" for p in h.topics("robot"))
        await h.session.resume()
        await h.wait_for(lambda: len(h.records()) == 1)
        again = sum(p["action"] == "gesture" for p in h.topics("robot"))
        assert again == gestures + 1, "the line is demonstrated again after the pause"

    h = play(scenario, imitate_after(1.0))
    assert h.records()[0].outcome == "independent_correct"


def test_skip_previous_and_repeat_move_through_the_rhyme() -> None:
    async def scenario(h: Harness) -> None:
        s = h.session
        await h.start_until("respond", 0)
        await s.skip_line()
        assert h.records()[-1].outcome == "skipped"
        await h.until_phase("respond", 1)
        await s.previous_line()
        assert s.line_index == 0
        await h.until_phase("respond", 0)
        await s.repeat_line()
        assert s.line_index == 0 and s.prompt_level == 0
        await h.until_phase("demonstrate", 0)
        await s.stop()

    h = play(scenario, never)
    assert [r.outcome for r in h.records()] == ["skipped"]
    assert h.session.status == "ended"


def test_skipping_the_last_line_ends_the_session() -> None:
    async def scenario(h: Harness) -> None:
        await h.session.start()
        for i in range(8):
            await h.until_phase("respond", i)
            await h.session.skip_line()
        await h.wait_for(lambda: h.session.status == "ended")

    h = play(scenario, never)
    assert [r.outcome for r in h.records()] == ["skipped"] * 8
    assert [r.index for r in h.records()] == list(range(8))


def test_overrides_name_who_changed_what() -> None:
    async def scenario(h: Harness) -> None:
        s = h.session
        await h.start_until("respond", 0)
        # The override answers once its trial is stored: the game may have moved on by then.
        mark = len(h.events)
        live = await s.override("prompted_correct", "Dr Martin")
        assert (live.outcome, live.overridden_by, live.override_from) == (
            "prompted_correct",
            "Dr Martin",
            "pending",
        )
        await h.until_phase("praise", since=mark)
        await h.until_phase("respond", 1)
        await h.wait_for(lambda: len(h.records()) == 2)
        after = await s.override("incorrect", "Dr Martin")
        assert after.index == 1 and after.override_from == "independent_correct"
        await s.stop()

    h = play(scenario, imitate_after(2.0))
    records = h.records()
    assert records[0].outcome == "prompted_correct" and records[0].overridden_by == "Dr Martin"
    assert records[1].outcome == "incorrect" and records[1].override_from == "independent_correct"
    assert h.topics("trial")[-1]["outcome"] == "incorrect"


def test_emergency_stop_halts_the_robot_and_pauses() -> None:
    async def scenario(h: Harness) -> None:
        await h.start_until("respond", 0)
        await h.session.emergency_stop()
        assert h.topics("robot")[-1]["action"] == "stop"
        state = h.session.snapshot().payload()
        assert state["status"] == "paused" and state["alert"]["kind"] == "emergency_stop"
        assert state["stop_latched"] is True and state["paused_reasons"] == ["emergency"]
        with pytest.raises(InvalidAction, match="latched"):
            await h.session.resume()
        await h.manager.release_stop()
        state = h.session.snapshot().payload()
        assert (state["status"], state["stop_latched"]) == ("paused", False)
        assert state["paused_reasons"] == ["therapist"], "released, not resumed"
        await h.session.resume()
        await h.wait_for(lambda: len(h.records()) == 1)

    play(scenario)


def test_a_lost_camera_pauses_the_game_until_it_is_back() -> None:
    async def scenario(h: Harness) -> None:
        await h.start_until("respond", 0)
        await h.lose_camera()
        state = h.session.snapshot().payload()
        assert state["camera_connected"] is False and state["alert"]["kind"] == "camera_lost"
        with pytest.raises(InvalidAction, match="camera"):
            await h.session.resume()
        h.manager.set_camera_connected(True)
        await h.wait_for(lambda: h.session.status == "running")
        assert h.session.snapshot().payload()["alert"] is None
        await h.wait_for(lambda: len(h.records()) == 1)

    h = play(scenario)
    assert h.records()[0].outcome == "independent_correct"


async def _waits_for_the_therapist_then_plays(h: Harness, mark: int) -> None:
    """The session is paused for the therapist, with an alert that says to Resume, and the
    robot did nothing since the ``mark``-th event; resumed, it plays the line (a trial)."""
    state = h.session.snapshot().payload()
    assert (state["status"], state["paused_reasons"]) == ("paused", ["therapist"])
    assert "Resume" in state["alert"]["message"]
    assert [p for t, p in h.events[mark:] if t == "robot"] == []
    await h.session.resume()
    await h.wait_for(lambda: len(h.records()) == 1)


def test_a_lost_robot_pauses_the_game_and_when_it_is_back_waits_for_the_therapist() -> None:
    async def scenario(h: Harness) -> None:
        await h.start_until("respond", 0)
        h.robot.set_reachable(False)
        await h.real_wait(lambda: h.session.status == "paused")
        assert h.session.snapshot().payload()["robot_connected"] is False
        assert h.session.snapshot().payload()["paused_reasons"] == ["robot"]
        h.robot.set_reachable(True)
        await h.real_wait(lambda: h.session.snapshot().payload()["robot_connected"] is True)
        mark = len(h.events)
        await asyncio.sleep(30)
        # Back, perhaps restarted or moved by someone: nothing plays before the therapist.
        await _waits_for_the_therapist_then_plays(h, mark)

    play(scenario)


def test_a_camera_lost_for_long_waits_for_the_therapist_a_flicker_does_not() -> None:
    async def scenario(h: Harness) -> None:
        await h.start_until("respond", 0)
        await h.lose_camera()
        await asyncio.sleep(1.0)
        h.manager.set_camera_connected(True)  # a flicker: the game goes on
        await h.wait_for(lambda: h.session.status == "running")
        await h.lose_camera()
        await asyncio.sleep(10.0)
        h.manager.set_camera_connected(True)  # a long loss: the therapist looks first
        await asyncio.sleep(5.0)
        state = h.session.snapshot().payload()
        assert (state["status"], state["paused_reasons"]) == ("paused", ["therapist"])
        await h.session.resume()
        await h.wait_for(lambda: len(h.records()) == 1)

    play(scenario)


def test_a_session_started_without_a_camera_waits_for_it() -> None:
    async def scenario(h: Harness) -> None:
        h.manager.set_camera_connected(False)
        await h.session.start()
        assert h.session.snapshot().payload()["paused_reasons"] == ["camera"]
        h.manager.set_camera_connected(True)
        await h.wait_for(lambda: len(h.records()) == 1)

    play(scenario)


def test_a_camera_missing_since_long_before_the_start_waits_for_the_therapist() -> None:
    """Lost ten minutes before the Start, back ten minutes after it: not a flicker. The game
    stays paused, says nothing and moves nothing, until the therapist resumes."""

    async def scenario(h: Harness) -> None:
        h.manager.set_camera_connected(False)
        await asyncio.sleep(600)
        await h.session.start()
        await asyncio.sleep(600)
        mark = len(h.events)
        h.manager.set_camera_connected(True)
        await asyncio.sleep(10)
        await _waits_for_the_therapist_then_plays(h, mark)

    play(scenario)


def test_a_failing_robot_call_pauses_the_session_and_resume_plays_the_line_again() -> None:
    async def scenario(h: Harness) -> None:
        working = h.robot.perform_gesture

        def broken(gesture: Gesture, speed: float) -> None:
            del gesture, speed
            raise RobotError("arm motor overheated")

        h.robot.perform_gesture = broken  # type: ignore[method-assign]
        await h.session.start()
        await h.real_wait(lambda: h.session.status == "paused")
        state = h.session.snapshot().payload()
        assert state["paused_reasons"] == ["robot_error"], "never a running session stuck"
        assert "arm motor overheated" in state["alert"]["message"]
        h.robot.perform_gesture = working  # type: ignore[method-assign]
        await h.session.resume()
        await h.wait_for(lambda: len(h.records()) == 1)

    h = play(scenario)
    assert [(r.line_index, r.outcome) for r in h.records()] == [(0, "independent_correct")]


def test_a_session_can_be_stopped_before_it_starts_or_while_paused() -> None:
    async def scenario(h: Harness) -> None:
        other = await h.manager.create(SessionSettings(child_name="Sam", rhyme_id="hands-up"))
        await other.stop()
        assert other.status == "ended"
        with pytest.raises(InvalidAction):
            await other.start()
        await h.start_until("respond", 0)
        await h.session.pause()
        await h.session.skip_line()  # moves while paused, plays nothing
        assert h.session.status == "paused" and h.session.line_index == 1
        await h.session.stop()
        assert h.session.snapshot().payload()["phase"] == "ended"

    h = play(scenario, never)
    assert [r.outcome for r in h.records()] == ["skipped"]


def test_the_english_rhyme_speaks_english() -> None:
    h = play(start_and_finish, imitate_after(1.0), rhyme_id="hands-up", child_name="Sam")
    said = h.robot_said()
    assert said[0].startswith("Hello Sam!") and "Hands up high" in said
    assert any(s == "Your turn, Sam!" for s in said)
    assert all(p["language"] == "en" for p in h.topics("robot") if p["action"] == "speak")
    assert [r.outcome for r in h.records()] == ["independent_correct"] * 8


def test_skipping_while_paused_shows_the_next_line_at_once() -> None:
    async def scenario(h: Harness) -> None:
        s = h.session
        lines = s.rhyme.lines
        await h.start_until("respond", 0)
        await s.pause()
        for expected in (1, 2):
            await s.skip_line()
            shown = h.topics("state")[-1]
            assert shown == s.snapshot().payload(), "the dashboard is told at once"
            assert (shown["status"], shown["phase"]) == ("paused", "paused")
            assert shown["line_index"] == expected
            assert shown["line"]["pose_id"] == lines[expected].pose
            assert shown["line"]["words"] == lines[expected].words
        await s.previous_line()
        shown = h.topics("state")[-1]
        assert (shown["status"], shown["line_index"]) == ("paused", 1)
        assert shown["line"]["pose_id"] == lines[1].pose
        start = len(h.events)
        await s.resume()
        await h.until_phase("respond", 1)
        played = {p["line_index"] for t, p in h.events[start:] if t == "state"}
        assert played == {1}, "resuming plays the line shown, nothing before it"
        await s.stop()

    h = play(scenario, never)
    assert [(r.line_index, r.outcome) for r in h.records()] == [(0, "skipped"), (1, "skipped")]


def test_skipping_the_last_line_while_paused_stays_on_it_and_resuming_ends() -> None:
    async def scenario(h: Harness) -> None:
        s = h.session
        await h.start_until("respond", 0)
        await s.pause()
        for _ in range(8):
            await s.skip_line()
        shown = s.snapshot().payload()
        assert (shown["status"], shown["line_index"]) == ("paused", 7)
        assert shown["line"]["pose_id"] == s.rhyme.lines[7].pose
        await s.resume()
        await h.wait_for(lambda: s.status == "ended")

    h = play(scenario, never)
    assert [r.outcome for r in h.records()] == ["skipped"] * 8
    assert h.robot_said()[-1].startswith("C'est fini pour aujourd'hui, Léo")  # none right: thanks


@pytest.mark.parametrize("after_rung", [0, 1])
def test_the_praise_lasts_praise_s_after_a_short_bravo_prompted_or_not(after_rung: int) -> None:
    """The robot's "Bravo" takes no time here: the praise phase is held all the same, so the
    tablet shows it long enough (a prompted success used to flash by in half a second)."""

    def succeed(state: dict[str, Any], since: float | None) -> str | None:
        if since is not None and state["prompt_level"] >= after_rung and since > 0.3:
            return str(state["line"]["pose_id"])
        return "none"

    times: dict[str, float] = {}

    async def scenario(h: Harness) -> None:
        await h.start_until("praise", 0)
        times["praise"] = h.loop.time()
        await h.until_phase("between", 0)
        times["between"] = h.loop.time()

    h = play(scenario, succeed, praise_s=3.5, between_lines_s=0.0)
    assert h.topics("praise")[0]["strong"] is (after_rung == 0)
    assert times["between"] - times["praise"] >= 3.4
