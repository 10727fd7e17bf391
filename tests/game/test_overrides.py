"""A therapist's verdict lands on the trial they chose, whatever the game did meanwhile, and
every change of a verdict is kept and can be undone."""

from __future__ import annotations

import pytest

from server.game.session.engine import InvalidAction
from tests.game.harness import Harness, imitate_after, never, play


def _state(h: Harness) -> dict[str, object]:
    return h.topics("state")[-1]


def test_a_verdict_chosen_on_a_trial_lands_on_it_after_the_game_moved_on() -> None:
    """The issue's race: the row opened while line 1 waited, the child succeeded, line 2
    began, then the therapist pressed "incorrect": line 1 is the one changed, and line 2 is
    neither cut short nor judged."""
    chosen: list[int] = []

    async def scenario(h: Harness) -> None:
        await h.start_until("respond", 0)
        trial = _state(h)["trial_index"]
        assert isinstance(trial, int)
        chosen.append(trial)
        # The child imitates; the game records line 1 and goes on to line 2.
        await h.until_phase("respond", 1)
        said = len(h.robot_said())
        changed = await h.session.override("incorrect", "Ana", trial=trial, reason="she pointed")
        assert (changed.index, changed.line_index, changed.outcome) == (trial, 0, "incorrect")
        after = _state(h)
        assert (after["line_index"], after["phase"], after["trial_index"]) == (1, "respond", 1)
        assert h.robot_said()[said:] == []  # no consolation for a trial long over
        await h.wait_for(lambda: len(h.records()) == 2)
        await h.session.stop()

    h = play(scenario, imitate_after(2.0))
    first, second = h.records()
    assert first.index == chosen[0]
    assert (first.outcome, first.override_from, first.overridden_by) == (
        "incorrect",
        "independent_correct",
        "Ana",
    )
    [change] = first.changes
    assert (change.by, change.from_outcome, change.to_outcome, change.reason) == (
        "Ana",
        "independent_correct",
        "incorrect",
        "she pointed",
    )
    # The next line kept its own verdict, the recogniser's.
    assert second.outcome == "independent_correct" and not second.changes


def test_an_undo_brings_the_verdict_back_and_keeps_both_changes() -> None:
    async def scenario(h: Harness) -> None:
        await h.start_until("respond", 1)
        await h.session.override("no_response", "Ana", trial=0)
        undone = await h.session.undo_override(0, "Ana")
        assert undone.outcome == "independent_correct"
        # Back to the recogniser's verdict: no override stands.
        assert (undone.override_from, undone.overridden_by) == (None, None)
        with pytest.raises(InvalidAction, match="no trial 2"):
            await h.session.undo_override(1, "Ana")  # the trial in progress has no record
        await h.wait_for(lambda: len(h.records()) == 2)
        with pytest.raises(InvalidAction, match="never changed"):
            await h.session.undo_override(1, "Ana")
        await h.session.stop()

    h = play(scenario, imitate_after(2.0))
    first = h.records()[0]
    assert [(c.from_outcome, c.to_outcome, c.reason) for c in first.changes] == [
        ("independent_correct", "no_response", None),
        ("no_response", "independent_correct", "undo"),
    ]
    assert h.topics("trial")[-1]["outcome"] == "independent_correct"


def test_a_verdict_on_the_trial_in_progress_ends_it_and_its_undo_leaves_it_unscored() -> None:
    async def scenario(h: Harness) -> None:
        await h.start_until("respond", 0)
        ended = await h.session.override("prompted_correct", "Ana", trial=0)
        assert (ended.outcome, ended.override_from) == ("prompted_correct", "pending")
        await h.until_phase("respond", 1)
        # Undone, the line cut short has no verdict: skipped, left out of the scores.
        undone = await h.session.undo_override(0, "Ana")
        assert undone.outcome == "skipped"
        await h.session.stop()

    h = play(scenario, never)
    assert [c.to_outcome for c in h.records()[0].changes] == ["prompted_correct", "skipped"]


def test_a_trial_not_played_yet_cannot_be_given_a_verdict() -> None:
    async def scenario(h: Harness) -> None:
        await h.start_until("respond", 0)
        with pytest.raises(InvalidAction, match="no trial 5"):
            await h.session.override("incorrect", "Ana", trial=4)
        assert _state(h)["phase"] == "respond"  # the game is untouched
        await h.session.stop()

    play(scenario, never)
