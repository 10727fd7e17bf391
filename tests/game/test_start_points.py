"""Trials that start above independent (prompts faded across sessions), on virtual time.

The robot shows the line, waits the time delay for the child to answer on their own, then
gives the start rung's prompt; with no delay the prompt comes with the line at once. Each
trial records where it started and the delay.
"""

from __future__ import annotations

from typing import Any

import pytest
from pydantic import ValidationError

from server.game.session.settings import SessionSettings
from tests.game.harness import Harness, imitate_after, play

VERBAL = "Come on Léo, do like me: Hands up!"
INVITE = "Your turn, Léo!"
WORDS = "Mains en l'air"  # the first line, sung in the rhyme's language


async def first_line(h: Harness) -> None:
    await h.start_until("between", 0)


def hands_up_from(rung: int, delay_s: float) -> dict[str, Any]:
    return {"hands_up": {"rung": rung, "delay_s": delay_s}}


def test_no_delay_gives_the_prompt_with_the_line_and_records_where_it_started() -> None:
    h = play(first_line, imitate_after(1.0), start_points=hands_up_from(1, 0.0), language="en")
    (record,) = h.records()
    assert (record.outcome, record.prompt_level) == ("prompted_correct", 1)
    assert (record.start_rung, record.delay_s) == (1, 0.0)
    said = h.robot_said()
    assert INVITE not in said, "no independent chance before the prompt: errorless"
    assert said.index(WORDS) < said.index(VERBAL), "the line shown, then the prompt at once"
    assert said.count(WORDS) == 1


def test_an_answer_within_the_delay_counts_as_independent() -> None:
    h = play(first_line, imitate_after(1.0), start_points=hands_up_from(1, 2.0), language="en")
    (record,) = h.records()
    assert (record.outcome, record.prompt_level) == ("independent_correct", 0)
    assert (record.start_rung, record.delay_s) == (1, 2.0)
    said = h.robot_said()
    assert INVITE in said
    assert VERBAL not in said, "no prompt needed"


def test_after_the_delay_the_start_rungs_prompt_comes_and_a_response_is_prompted() -> None:
    h = play(first_line, imitate_after(3.0), start_points=hands_up_from(1, 2.0), language="en")
    (record,) = h.records()
    assert (record.outcome, record.prompt_level, record.start_rung) == ("prompted_correct", 1, 1)
    said = h.robot_said()
    assert said.index(WORDS) < said.index(INVITE) < said.index(VERBAL)
    # The delay is a wait, not a failure: no coaching or "try with me" before the prompt.
    assert not any("You can do it" in s for s in said)


def test_a_gesture_not_named_starts_independent_and_a_rung_above_the_ladder_is_its_top() -> None:
    async def two_lines(h: Harness) -> None:
        await h.start_until("between", 1)

    h = play(
        two_lines,
        imitate_after(30.0),  # never in time: every rung is tried
        start_points={"hands_on_head": {"rung": 5, "delay_s": 0.0}},
        prompt_rungs=2,
        response_window_s=1.0,
        language="en",
    )
    first, second = h.records()
    assert (first.start_rung, first.prompt_level, first.outcome) == (0, 2, "no_response")
    assert (second.start_rung, second.prompt_level) == (2, 2), "the top of a 2-rung ladder"


@pytest.mark.parametrize(
    "bad",
    [{"rung": -1}, {"rung": 9}, {"delay_s": 11}, {"delay_s": -1}, {"rung": 1, "wait": 2}],
)
def test_a_start_point_out_of_range_is_refused(bad: dict[str, Any]) -> None:
    with pytest.raises(ValidationError):
        SessionSettings(child_name="Léo", rhyme_id="mains-en-lair", start_points={"hands_up": bad})
