"""A session played from a plan (virtual time): its lines in the plan's order, a break on an
easy gesture after three failures in a row, the end after the second, the last step once the
time cap is reached."""

from __future__ import annotations

from typing import Any

import pytest
from pydantic import ValidationError

from server.game.session.plan import SessionPlan
from tests.game.harness import Harness, Policy, play

# mains-en-lair: line 0 hands_up, 1 hands_on_head, 2 hands_on_shoulders, 3 arms_forward.
EASY = 0


def only(*poses: str, after: float = 0.5) -> Policy:
    """A child who does the line's pose only for these poses, ``after`` s into a window."""

    def policy(state: dict[str, Any], since: float | None) -> str | None:
        line = state["line"]
        if since is not None and since >= after and line and line["pose_id"] in poses:
            return str(line["pose_id"])
        return "none"

    return policy


ENDED: list[dict[str, Any]] = []  # the last state of each session played to its end


async def to_the_end(h: Harness) -> None:
    await h.session.start()
    await h.wait_for(lambda: h.session.snapshot().payload()["phase"] == "ended", within=3600)
    ENDED.append(h.session.snapshot().payload())


def plan(*lines: int, **pacing: Any) -> dict[str, Any]:
    steps = [{"line": i, "purpose": "acquisition"} for i in lines[:-1]]
    steps.append({"line": lines[-1], "purpose": "last"})
    return {"steps": steps, **pacing}


FAST: dict[str, Any] = {
    "response_window_s": 3.0,
    "prompt_rungs": 0,
    "between_lines_s": 0.0,
    "praise_s": 0.0,
}


def test_the_plan_plays_its_lines_in_its_order_each_as_written() -> None:
    h = play(to_the_end, only("hands_up", "hands_on_head"), plan=plan(1, 1, 0, 1), **FAST)
    assert [r.pose_id for r in h.records()] == ["hands_on_head"] * 2 + ["hands_up", "hands_on_head"]
    assert [r.outcome for r in h.records()] == ["independent_correct"] * 4
    # The tablet and the robot show and sing each line as the rhyme writes it.
    assert h.robot_said().count("Sur la tête") == 3


def test_three_failures_in_a_row_bring_a_break_on_the_easy_gesture_and_two_end_it() -> None:
    h = play(
        to_the_end,
        only("hands_up"),
        plan=plan(1, 2, 3, 1, 2, 3, 1, 2, 1, easy_line=EASY),
        **FAST,
    )
    poses = [r.pose_id for r in h.records()]
    assert poses == ["hands_on_head", "hands_on_shoulders", "arms_forward", "hands_up"] + [
        "hands_on_head",
        "hands_on_shoulders",
        "arms_forward",
        "hands_up",
    ], "a break after each 3 failures; the session ends on the second, a success"
    assert h.records()[-1].outcome == "independent_correct"


def test_without_a_mastered_gesture_a_break_is_a_short_rest_and_the_second_ends_it() -> None:
    h = play(to_the_end, only("hands_up"), plan=plan(1, 2, 3, 1, 2, 3, 1, 0), language="en", **FAST)
    poses = [r.pose_id for r in h.records()]
    assert poses == ["hands_on_head", "hands_on_shoulders", "arms_forward"] * 2
    assert h.robot_said().count("Let's have a little rest, Léo. Breathe with me.") == 1


def test_once_the_time_is_up_the_last_step_is_played_then_the_session_ends() -> None:
    steps = [0, 1, 0, 1, 0, 1, 0, 1, 0, 1, 3]
    h = play(
        to_the_end,
        only("hands_up", "hands_on_head", "arms_forward"),
        plan=plan(*steps, cap_s=10.0),
        **FAST,
    )
    records = h.records()
    assert 2 <= len(records) < len(steps), "cut by the cap"
    assert records[-1].pose_id == "arms_forward", "the last step, the likeliest success"
    # The trial that reached the cap is the last but one: within the cap and one trial more.
    assert ENDED[-1]["timer"]["played_s"] < 10.0 + 10.0


def test_a_plan_with_a_line_the_rhyme_lacks_or_a_scheduled_break_is_refused() -> None:
    with pytest.raises(ValidationError):
        SessionPlan.model_validate({"steps": [{"line": 0, "purpose": "break"}]})
    with pytest.raises(ValidationError):
        SessionPlan.model_validate({"steps": []})
