"""Where a gesture's trials start, from its history: prompts faded across sessions."""

from __future__ import annotations

from hypothesis import given
from hypothesis import strategies as st

from server.game.prompting.fading import DELAYS_S, Attempt, StartPoint, next_start

TOP = 3


def ok(rung: int, start: int = 0) -> Attempt:
    """A correct response at ``rung`` (0: independent)."""
    outcome = "independent_correct" if rung == 0 else "prompted_correct"
    return Attempt(start_rung=start, prompt_level=rung, outcome=outcome)


def miss(rung: int = TOP, start: int = 0, cause: str | None = "no_movement") -> Attempt:
    return Attempt(start_rung=start, prompt_level=rung, outcome="no_response", cause=cause)


def test_a_gesture_never_played_starts_independent() -> None:
    assert next_start([], TOP) == StartPoint()
    skipped = Attempt(start_rung=0, prompt_level=0, outcome="skipped")
    assert next_start([[skipped]], TOP) == StartPoint(), "a skipped line is no history"


def test_it_starts_where_most_of_last_sessions_successes_came_from() -> None:
    last = [ok(2), miss(), ok(2), ok(1), miss()]
    assert next_start([[ok(0)], last], TOP) == StartPoint(rung=2, delay_s=0.0)
    # A tie goes to the less intrusive rung.
    assert next_start([[ok(2), ok(1), miss()]], TOP).rung == 1


def test_three_correct_in_a_row_fade_it_one_rung_and_two_failures_raise_it() -> None:
    assert next_start([[miss(), ok(2), ok(2), ok(2)]], TOP).rung == 1
    assert next_start([[ok(2), ok(2), miss(), miss()]], TOP).rung == 3
    assert next_start([[ok(3), miss(), miss()]], TOP).rung == TOP, "never above the top"
    assert next_start([[ok(1), ok(0), ok(0), ok(0)]], TOP).rung == 0
    assert next_start([[ok(2), miss(), miss()]], 2).rung == 2, "a shorter ladder's top"


def test_a_child_away_or_absent_gets_a_break_not_a_higher_prompt() -> None:
    away = [ok(1), ok(1), miss(cause="inattentive"), miss(cause="absent")]
    assert next_start([away], TOP).rung == 1
    # Nor does it break a run of successes.
    run = [ok(1), miss(cause="absent"), ok(1), miss(cause="inattentive"), ok(1)]
    assert next_start([run], TOP).rung == 0


def test_the_time_delay_grows_session_after_session_at_the_same_rung() -> None:
    first = [ok(1, start=1), miss(start=1), ok(1, start=1)]
    assert next_start([first], TOP) == StartPoint(rung=1, delay_s=DELAYS_S[1])
    assert next_start([first, first], TOP) == StartPoint(rung=1, delay_s=DELAYS_S[2])
    assert next_start([first, first, first], TOP).delay_s == DELAYS_S[2] == 4.0
    # A session at that rung without a success starts the delays over.
    failed = [miss(start=1), ok(2, start=1), ok(2, start=1), miss(start=1)]
    assert next_start([first, failed], TOP).rung == 2


@given(
    st.integers(0, TOP),
    st.lists(st.lists(st.integers(0, TOP), min_size=1, max_size=8), min_size=1, max_size=6),
)
def test_the_start_never_rises_while_the_child_keeps_succeeding(
    helped_at: int, levels: list[list[int]]
) -> None:
    """From a first session where the child needed rung ``helped_at``, each session's start,
    computed from the sessions before it, is never above the last one's while every trial
    succeeded at or below its own start."""
    sessions = [[ok(helped_at, start=helped_at)]]
    start = next_start(sessions, TOP)
    assert start.rung == helped_at
    for session in levels:
        sessions.append([ok(min(level, start.rung), start=start.rung) for level in session])
        following = next_start(sessions, TOP)
        assert following.rung <= start.rung, (sessions, start, following)
        start = following
