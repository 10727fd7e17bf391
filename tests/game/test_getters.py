"""The attention-getters on the real engine (simulated robot, virtual time), and their parts.

A scripted child leaves the picture or turns away during the response window; the robot
must climb name, wave, sound and (only when allowed) a small base turn, in that order and
bounded, each attempt recorded in the trial, alerted and in the state.
"""

from __future__ import annotations

import asyncio
import dataclasses
import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from server.game.prompting.attention import AttentionWatch
from server.game.session.getters import (
    SOUND_URL,
    GetterLadder,
    child_x,
    sound_duration_s,
    turn_toward,
)
from server.safety.envelope import MAX_TURN_RAD
from server.safety.heading import MAX_TOTAL_TURN_RAD, Heading
from server.vision.observation import PoseObservation
from server.vision.skeleton import Joint, Skeleton
from tests.game.harness import CAMERA_SIZE, Body, Harness, Policy, never, play

LEFT_X = 0.1  # where the child stands across the picture before leaving (the robot's left)


def child(x: float = 0.5, *, face: bool = True, body: bool = True) -> Skeleton:
    """A child at ``x`` across the picture: facing the robot, or (no face) turned away (the
    back of the head: the ears seen, no face point)."""
    kp = np.zeros((18, 3), np.float32)
    cx = x * CAMERA_SIZE[0]
    points = {
        Joint.NOSE: (cx, 100),
        Joint.RIGHT_EYE: (cx - 15, 90),
        Joint.LEFT_EYE: (cx + 15, 90),
    }
    if not face:
        points = {Joint.RIGHT_EAR: (cx - 25, 95), Joint.LEFT_EAR: (cx + 25, 95)}
    if body:
        points |= {
            Joint.NECK: (cx, 150),
            Joint.RIGHT_SHOULDER: (cx - 60, 150),
            Joint.LEFT_SHOULDER: (cx + 60, 150),
        }
    else:
        points |= {Joint.RIGHT_WRIST: (cx - 40, 300)}  # a hand, no shoulders: "unknown"
    for joint, (px, py) in points.items():
        kp[joint] = (px, py, 0.9)
    return Skeleton(kp)


def away_between(start: float, end: float) -> Policy:
    """Out of view from ``start`` to ``end`` s into each window, then the target pose."""

    def policy(state: dict[str, Any], since: float | None) -> str | None:
        if since is None or since < start:
            return "none"
        if since < end:
            return None
        return str(state["line"]["pose_id"])

    return policy


def facing_away_between(start: float, end: float, x: float = 0.5) -> tuple[Policy, Body]:
    """In view at ``x``, facing away from ``start`` to ``end`` s into each window, then the
    target pose (facing the robot)."""

    def policy(state: dict[str, Any], since: float | None) -> str | None:
        return str(state["line"]["pose_id"]) if since is not None and since >= end else "none"

    def look(_state: dict[str, Any], since: float | None, _label: str | None) -> Skeleton:
        return child(x, face=not (since is not None and start <= since < end))

    return policy, look


# A window long enough for the whole ladder (name, wave, sound, turn: one every 5 s) while
# the child, in view, looks away: looking away does not stop the window's clock.
LONG_WINDOW_S = 30.0


def attention_alerts(h: Harness) -> list[str]:
    return [str(a["message"]) for a in h.topics("alert") if a["kind"] == "attention"]


def turns(h: Harness) -> list[float]:
    return [float(p["angle_rad"]) for p in h.topics("robot") if p["action"] == "turn_base"]


# ----- the parts -----


def test_the_ladder_climbs_once_then_only_repeats_the_name_now_and_then() -> None:
    ladder = GetterLadder(name_repeat_s=10.0)
    got = [ladder.next(t, can_wave=True, turn=0.2) for t in (0, 5, 10, 15, 20, 25, 30)]
    assert got == ["name", "wave", "sound", "turn", None, "name", None]
    ladder.restart()
    assert ladder.next(31, can_wave=True, turn=None) == "name"
    assert ladder.next(36, can_wave=False, turn=None) == "sound", "no wave, no turn: skipped"


def test_a_turn_goes_toward_the_child_in_view_and_stays_bounded() -> None:
    left, right = turn_toward(LEFT_X, 0.0), turn_toward(0.9, 0.0)
    assert left is not None and right is not None
    assert left == MAX_TURN_RAD and right == -MAX_TURN_RAD, "far to one side: one step"
    assert turn_toward(0.5, 0.0) is None, "in the middle already"
    assert turn_toward(None, 0.0) is None, "never seen: no turn"
    assert turn_toward(LEFT_X, None) is None, "heading unknown: no turn"
    near = turn_toward(0.3, 0.0)
    assert near is not None and 0 < near < MAX_TURN_RAD  # straight to them, no further
    heading, made = 0.0, []
    while (turn := turn_toward(LEFT_X, heading)) is not None:
        made.append(turn)
        heading += turn
    assert len(made) == 3 and heading <= MAX_TOTAL_TURN_RAD + 1e-9
    assert turn_toward(0.9, heading) == -MAX_TURN_RAD, "turning back is allowed"


def test_where_the_child_stands_and_which_way_they_face_drop_attention() -> None:
    assert child_x(child(LEFT_X), CAMERA_SIZE[0]) == LEFT_X
    watch = AttentionWatch(grace_s=1.0, recall_every_s=5.0)
    assert watch.update(0.0, True, "away") == []
    assert watch.update(1.1, True, "away") == ["away", "recall"]
    assert watch.cause == "facing_away"
    assert watch.update(1.5, True, "unknown") == ["back"], "unknown never counts as away"
    assert watch.update(2.0, False) == []
    assert str(watch.cause) == "absent"  # str(): mypy kept the narrowing from above


def test_the_robot_is_clear_to_move_only_while_the_child_is_seen_with_nobody_near() -> None:
    from server.game.prompting.guided import NEAR_HOLD_S, Clearance

    clearance = Clearance()
    assert not clearance.clear(0.0), "before the camera's first sight of the child"
    clearance.observed(1.0, True, [], None)
    assert clearance.clear(1.0)
    clearance.observed(2.0, False, [], None)  # gone, and nobody else in view either
    assert not clearance.clear(2.0 + NEAR_HOLD_S - 0.1)
    clearance.observed(2.5, True, [], None)
    assert not clearance.clear(2.6), "a flicker back does not cut the hold short"
    assert clearance.clear(2.0 + NEAR_HOLD_S)


def test_the_shipped_chime_is_short() -> None:
    assert 0.3 <= sound_duration_s() <= 1.0


# ----- on the engine -----


def test_a_child_out_of_view_hears_only_the_name_and_the_clock_stands_still() -> None:
    """What is not seen cannot be kept clear of: the child may be beside an adult out of the
    picture (server/game/prompting/guided.py), so no wave, chime or turn, even when turns are allowed."""

    async def scenario(h: Harness) -> None:
        await h.session.start()
        await h.wait_for(lambda: len(h.records()) == 1)

    h = play(scenario, away_between(0.5, 18.0), allow_base_turn=True)
    record = h.records()[0]
    assert record.outcome == "independent_correct", "the clock stood still while away"
    assert record.attention == ["name", "name"]  # once, then at most every 10 s
    alerts = attention_alerts(h)
    assert [a.split(" ")[0] for a in alerts] == ["Called", "Called"]
    assert alerts[0].startswith("Called Léo's name (out of view 1 s")
    robot = h.topics("robot")
    first = next(i for i, p in enumerate(robot) if "où es-tu" in p.get("text", ""))
    praised = next(i for i, p in enumerate(robot) if p.get("text", "").startswith("Super"))
    assert [p["action"] for p in robot[first:praised]] == ["speak", "speak"]
    assert turns(h) == []
    shown = [s["attention"] for s in h.topics("state") if s["attention"]]
    assert shown[-1] == ["name", "name"]
    assert h.topics("state")[-1]["attention"] == [], "a new line starts with none"


def test_a_child_in_view_looking_away_gets_name_wave_sound_in_order() -> None:
    async def scenario(h: Harness) -> None:
        await h.session.start()
        await h.wait_for(lambda: len(h.records()) == 1)

    policy, look = facing_away_between(0.5, 18.0)
    h = play(scenario, policy, body=look, response_window_s=LONG_WINDOW_S)
    record = h.records()[0]
    assert record.outcome == "independent_correct"
    assert record.attention[:3] == ["name", "wave", "sound"]
    alerts = attention_alerts(h)
    assert [a.split(" ")[0] for a in alerts][:3] == ["Called", "Waved", "Played"]
    assert all("looking away" in a for a in alerts)
    robot = h.topics("robot")
    first = next(i for i, p in enumerate(robot) if "regarde-moi" in p.get("text", ""))
    acts = [p["action"] for p in robot[first:] if p["action"] != "rest"]
    assert acts[:4] == ["speak", "gesture", "speak", "audio"]
    gestures = [p for p in robot[first:] if p["action"] == "gesture"]
    assert gestures[0]["gesture"] == h.library.gestures["wave"].to_payload()
    assert gestures[0]["speed"] == 1.0
    assert [p["url"] for p in robot if p["action"] == "audio"] == [SOUND_URL]
    assert "Coucou Léo !" in h.robot_said()
    assert turns(h) == [], "no base turn unless the therapist allowed it"


def test_a_child_in_view_but_facing_away_is_called_to_look_and_the_clock_runs_on() -> None:
    def look(_state: dict[str, Any], since: float | None, _label: str | None) -> Skeleton:
        turned = since is not None and 0.5 <= since < 5.0
        return child(face=not turned)

    def policy(state: dict[str, Any], since: float | None) -> str | None:
        return str(state["line"]["pose_id"]) if since is not None and since >= 6.0 else "none"

    async def scenario(h: Harness) -> None:
        await h.session.start()
        await h.wait_for(lambda: len(h.records()) == 1)

    h = play(scenario, policy, body=look)
    record = h.records()[0]
    # Looking away does not stop the 8 s window's clock (the child is there): the response at
    # 6 s counts from the window's start, and falls inside it.
    assert record.outcome == "independent_correct"
    assert record.latency_s is not None and 6.0 <= record.latency_s < 8.0
    assert record.attention == ["name"]
    assert "Léo, regarde-moi !" in h.robot_said()
    assert not any("où es-tu" in s for s in h.robot_said())
    assert all("looking away" in a for a in attention_alerts(h))


def test_a_child_whose_facing_is_unknown_gets_no_attention_getter() -> None:
    async def scenario(h: Harness) -> None:
        await h.session.start()
        await h.wait_for(lambda: len(h.records()) == 1)

    h = play(scenario, never, body=lambda _s, _t, _l: child(body=False), prompt_rungs=0)
    assert h.records()[0].outcome == "no_response"
    assert h.records()[0].attention == [] and attention_alerts(h) == []


def _state_once_paused(policy: Policy, body: Body | None = None, **settings: Any) -> dict[str, Any]:
    """Start a session with the child ``policy`` (and ``body``) and ``settings``; its state
    once it has paused by itself (within 200 s)."""
    seen: dict[str, Any] = {}

    async def scenario(h: Harness) -> None:
        await h.session.start()
        await h.wait_for(lambda: h.session.status == "paused", 200)
        seen.update(h.session.snapshot().payload())

    play(scenario, policy, body=body, **settings)
    return seen


def test_the_ladder_is_bounded_while_the_child_stays_away() -> None:
    state = _state_once_paused(away_between(0.5, 1e9), absence_pause_s=60.0)
    assert state["paused_reasons"] == ["absence"]
    attempts = state["attention"]
    # 60 s out of view: the name alone, at most every 10 s.
    assert set(attempts) == {"name"} and 5 <= len(attempts) <= 7, attempts


def test_base_turns_only_when_allowed_toward_the_child_and_bounded_in_total() -> None:
    async def scenario(h: Harness) -> None:
        await h.session.start()
        await h.wait_for(lambda: len(h.records()) == 4, 600)

    policy, look = facing_away_between(0.5, 18.0, LEFT_X)
    window: dict[str, Any] = {"response_window_s": LONG_WINDOW_S}
    allowed = play(scenario, policy, body=look, allow_base_turn=True, **window)
    made = turns(allowed)
    # 20° on each of the first two lines, the 5° left to reach 45°, then no more.
    assert [round(math.degrees(t)) for t in made] == [20, 20, 5]
    assert all(0 < t <= MAX_TURN_RAD + 1e-4 for t in made), "toward the child's side, bounded"
    assert sum(made) <= MAX_TOTAL_TURN_RAD + 1e-3  # published to 4 decimals
    assert [r.attention.count("turn") for r in allowed.records()] == [1, 1, 1, 0]
    assert allowed.records()[0].attention[:4] == ["name", "wave", "sound", "turn"]
    speeds = [p["speed_rad_s"] for p in allowed.topics("robot") if p["action"] == "turn_base"]
    assert max(speeds) <= math.radians(30)
    assert any(a.startswith("Turned 20° left toward Léo") for a in attention_alerts(allowed))

    refused = play(scenario, policy, body=look, **window)
    assert turns(refused) == []
    assert all("turn" not in r.attention for r in refused.records())


def test_the_bound_is_the_robots_and_each_session_ends_facing_where_the_robot_was_set_down(
    tmp_path: Path,
) -> None:
    """Three sessions in a row once turned the robot 45°, 90°, 135° away: now each turns it
    back at its end, and what one session turned counts for the next (the same robot)."""

    policy, look = facing_away_between(0.5, 18.0, LEFT_X)
    turning: dict[str, Any] = {"allow_base_turn": True, "response_window_s": LONG_WINDOW_S}

    async def to_the_end(h: Harness) -> None:
        await h.session.start()
        await h.wait_for(lambda: h.session.status == "ended", 900)
        await h.session.robot_settled()
        await h.wait_for(lambda: abs(h.worker.heading_rad or 0.0) < 1e-6, 30)

    kept = tmp_path / "robot-heading.json"
    Heading(kept, first_use=True)  # the robot set down facing its place
    first = play(to_the_end, policy, body=look, heading=kept, **turning)
    made = [round(math.degrees(t)) for t in turns(first)]
    assert made == [20, 20, 5, -20, -20, -5], "out to the bound, then home at the end"
    # The next session (a server restarted on the same data) starts from the robot's place.
    again = play(to_the_end, policy, body=look, heading=kept, **turning)
    assert [round(math.degrees(t)) for t in turns(again)] == made

    # A session cut short (the server stopping) leaves the heading on disk: the next one
    # knows the robot stands turned and gets only what is left of the bound.
    kept.write_text(json.dumps({"heading_rad": math.radians(40)}), encoding="utf-8")

    async def four_lines(h: Harness) -> None:
        await h.session.start()
        await h.wait_for(lambda: len(h.records()) == 4, 400)

    turned = play(four_lines, policy, body=look, heading=kept, **turning)
    assert [round(math.degrees(t)) for t in turns(turned)] == [5]


def test_a_child_who_keeps_looking_away_pauses_the_session_and_the_alert_says_why() -> None:
    state = _state_once_paused(
        never, body=lambda _s, t, _l: child(face=t is None), absence_pause_s=15.0
    )
    assert state["paused_reasons"] == ["absence"]
    assert "Léo has been looking away for over 15 s" in state["alert"]["message"]


def test_on_the_therapist_s_rung_the_robot_only_calls_the_name() -> None:
    def hidden_while_guided(state: dict[str, Any], since: float | None) -> str | None:
        # The therapist kneels between the robot and the child to guide their arms.
        if since is not None and state["prompt_level"] == 3 and 0.5 <= since < 16.0:
            return None  # hidden long enough for the ladder's every rung
        return "none"

    async def scenario(h: Harness) -> None:
        await h.session.start()
        # The trial is stored on the writer's thread: it may land before the line is given
        # up aloud, so wait for both.
        await h.wait_for(
            lambda: len(h.records()) == 1 and any("pas grave" in t for t in h.robot_said())
        )

    h = play(scenario, hidden_while_guided, allow_base_turn=True)
    record = h.records()[0]
    assert record.prompt_level == 3 and record.attention, "the ladder was tried"
    assert set(record.attention) == {"name"}, record.attention
    robot = h.topics("robot")
    asked = next(i for i, p in enumerate(robot) if p.get("text", "").startswith("On le fait"))
    done = next(i for i, p in enumerate(robot) if "pas grave" in p.get("text", ""))
    during = robot[asked:done]  # the therapist's rung, until the line is given up
    moves = [p["action"] for p in during if p["action"] in ("gesture", "audio", "turn_base")]
    assert moves == [], "no wave, chime or turn beside the adult helping"


def test_someone_within_reach_of_the_child_keeps_the_robot_still() -> None:
    from server.vision.child.lock import someone_near
    from server.vision.observation import Person

    kid = Person(1, child(0.5), (290.0, 90.0, 350.0, 160.0))
    beside = Person(2, child(0.5), (330.0, 60.0, 420.0, 200.0))
    across = Person(3, child(0.5), (10.0, 60.0, 100.0, 200.0))
    assert someone_near([kid, beside], 1) and not someone_near([kid, across], 1)
    assert not someone_near([beside, across], 1), "no child in view: nothing to keep"


def test_a_child_hidden_behind_the_adult_beside_them_gets_words_only() -> None:
    """Child and adult side by side, then the child hidden behind the adult from 0.5 s to 18 s
    into each window: no demonstration gesture, wave or base turn, the turn home included (it used
    to wave 17 s after the child was hidden, once the adult's 2 s hold ran out)."""
    from server.vision.observation import Person

    kid = Person(1, child(0.5), (290.0, 90.0, 350.0, 160.0))
    adult = Person(2, child(0.5), (330.0, 60.0, 420.0, 200.0))

    async def scenario(h: Harness) -> None:
        observe = h.manager.observe

        def with_the_adult(obs: PoseObservation) -> None:
            people = (kid, adult) if obs.person_visible else (adult,)
            observe(dataclasses.replace(obs, people=people, child_id=1))

        h.manager.observe = with_the_adult  # type: ignore[method-assign]
        await asyncio.sleep(0.5)  # the camera runs before the therapist's Start
        await h.session.start()
        await h.wait_for(lambda: len(h.records()) == 2, 400)

    h = play(scenario, away_between(0.5, 18.0), allow_base_turn=True)
    actions = [p["action"] for p in h.topics("robot")]
    assert "gesture" not in actions and "turn_base" not in actions, actions
    assert all(r.attention and "wave" not in r.attention for r in h.records())
    assert any("où es-tu" in s for s in h.robot_said()), "the name is still called"


def test_a_heading_not_known_turns_nothing_and_the_therapist_is_told_at_start(
    tmp_path: Path,
) -> None:
    kept = tmp_path / "robot-heading.json"
    kept.write_text("{not json", encoding="utf-8")  # a damaged record: where it faces, unknown

    async def four_lines(h: Harness) -> None:
        await h.session.start()
        await h.wait_for(lambda: len(h.records()) == 4, 600)

    policy, look = facing_away_between(0.5, 18.0, LEFT_X)
    turning: dict[str, Any] = {"allow_base_turn": True, "response_window_s": LONG_WINDOW_S}
    h = play(four_lines, policy, body=look, heading=kept, **turning)
    assert turns(h) == []
    told = [a for a in h.topics("alert") if a["kind"] == "heading_unknown"]
    assert len(told) == 1 and "set-down" in told[0]["message"], told
